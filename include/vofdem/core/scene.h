// Reading a scene file: the dimension first, then every parameter, with one-line errors.
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <vector>

namespace vofdem
{
  struct Scene
  {
    unsigned int                              dim = 2;
    std::unique_ptr<dealii::ParameterHandler> prm;
  };

  /**
   * Declare every parameter of a `dim`-dimensional scene whose mesh has the
   * boundaries `boundary_names` (each gets a subsection in `Boundary conditions`).
   */
  void
  declare_scene_parameters(dealii::ParameterHandler       &prm,
                           const unsigned int              dim,
                           const std::vector<std::string> &boundary_names);

  /**
   * Read `filename` in three passes: the first learns the dimension, the
   * second the boundary names of the mesh (both skip what they do not know),
   * the third declares everything for them and reads strictly, so a misspelled or unknown entry,
   * a value out of range or a missing file throws InputError with the file,
   * the line and the entry.
   */
  Scene
  read_scene(const std::string &filename);

  /** Turn a deal.II exception text into one line. */
  std::string
  one_line(const std::string &text);
} // namespace vofdem
