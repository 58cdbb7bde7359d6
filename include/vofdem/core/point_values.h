// A finite-element field at points, on the rank whose locally owned cell holds each point
// (the postprocessors' probes and lines: `jet`, `velocity profile`, the fluid's pressure_at).
#pragma once

#include <deal.II/base/point.h>

#include <vector>

namespace dealii
{
  template <int, int>
  class Mapping;
  template <int, int>
  class DoFHandler;
  namespace TrilinosWrappers
  {
    namespace MPI
    {
      class Vector;
    }
  } // namespace TrilinosWrappers
} // namespace dealii

namespace vofdem
{
  /**
   * The field `solution` on `dofs` at each point held by a locally owned cell of this rank:
   * cells[i] is that cell's active index (numbers::invalid_unsigned_int where no owned cell
   * holds point i), values the field's components, n_components per point (0 where not
   * held). The cells are found through an rtree of the owned cells' bounding boxes (the
   * mapping's, widened by 5 % for curved cells) and the inverse mapping in those cells only,
   * so that points on other ranks cost a tree query; the value is the cell's dof values times
   * the element's shape functions at the unit point (no FEValues per point). Not
   * collective.
   */
  template <int dim>
  void
  owned_point_values(const dealii::Mapping<dim, dim>             &mapping,
                     const dealii::DoFHandler<dim, dim>          &dofs,
                     const dealii::TrilinosWrappers::MPI::Vector &solution,
                     const std::vector<dealii::Point<dim>>       &points,
                     std::vector<unsigned int>                   &cells,
                     std::vector<double>                         &values);
} // namespace vofdem
