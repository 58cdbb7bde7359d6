// Scene files: reading in three passes, declarations of every module.
#include <deal.II/base/exceptions.h>

#include <vofdem/adaptivity/adaptivity.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/scene.h>
#include <vofdem/core/simulation.h>
#include <vofdem/particles/particle_system.h>
#include <vofdem/physics/scalar_field.h>

#include <fstream>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    template <int dim>
    void
    declare_for_dim(ParameterHandler &prm, const std::vector<std::string> &boundary_names)
    {
      prm.declare_entry("Dimension",
                        "2",
                        Patterns::Integer(2, 3),
                        "Space dimension of the scene: 2 or 3 (one binary runs both).");
      SimulationControlParameters::declare_parameters(prm);
      MeshParameters::declare_parameters(prm, dim);
      OutputParameters::declare_parameters(prm);
      CheckpointParameters::declare_parameters(prm);
      Simulation<dim>::declare_parameters(prm);
      Adaptivity<dim>::declare_parameters(prm);
      ParticleSystem<dim>::declare_parameters(prm);
      ScalarField<dim>::declare_parameters(prm);

      prm.enter_subsection("Boundary conditions");
      for (const auto &name : boundary_names)
        {
          prm.enter_subsection(name);
          ParticleSystem<dim>::declare_boundary_parameters(prm);
          prm.leave_subsection();
        }
      prm.leave_subsection();
    }

    /** Parse with deal.II and turn its exceptions into a one-line InputError. */
    void
    parse(ParameterHandler &prm, const std::string &filename, const bool skip_undefined)
    {
      try
        {
          prm.parse_input(filename, "", skip_undefined, false);
        }
      catch (const ExceptionBase &e)
        {
          std::ostringstream info;
          e.print_info(info);
          throw InputError(one_line(info.str()) +
                           " (`vofdem --print-parameters` lists every entry.)");
        }
    }
  } // namespace



  std::string
  one_line(const std::string &text)
  {
    std::string result;
    bool        space = false;
    for (const char c : text)
      {
        if (std::isspace(static_cast<unsigned char>(c)))
          space = !result.empty();
        else
          {
            if (space)
              result += ' ';
            result += c;
            space = false;
          }
      }
    return result;
  }



  void
  declare_scene_parameters(ParameterHandler               &prm,
                           const unsigned int              dim,
                           const std::vector<std::string> &boundary_names)
  {
    if (dim == 2)
      declare_for_dim<2>(prm, boundary_names);
    else
      declare_for_dim<3>(prm, boundary_names);
  }



  Scene
  read_scene(const std::string &filename)
  {
    {
      std::ifstream file(filename);
      check_input(static_cast<bool>(file), "Cannot open the scene file '" + filename + "'.");
    }

    // Pass 0: the dimension, which the defaults of later entries depend on.
    ParameterHandler dimension_only;
    dimension_only.declare_entry("Dimension", "2", Patterns::Integer(2, 3), "");
    parse(dimension_only, filename, true);
    const unsigned int dim = dimension_only.get_integer("Dimension");

    // Pass 1: the mesh, to know the boundary names.
    ParameterHandler first;
    declare_scene_parameters(first, dim, {});
    parse(first, filename, true);
    MeshParameters mesh;
    mesh.parse_parameters(first, dim);
    const BoundaryInfo boundaries = mesh.boundary_info(dim);

    // Pass 2: everything, strictly.
    Scene scene;
    scene.dim = dim;
    scene.prm = std::make_unique<ParameterHandler>();
    declare_scene_parameters(*scene.prm, dim, boundaries.all_names());
    parse(*scene.prm, filename, false);
    return scene;
  }
} // namespace vofdem
