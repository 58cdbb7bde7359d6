// The lumped L2 projection onto a continuous Q1 field, shared by the VOF (surface tension,
// bubble statistics) and the coupling (alpha_s, the exchange, the filtered fields): the
// lumped mass, and the end of a projection. Include in .cc files (deal.II vector headers).
#pragma once

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

namespace dealii
{
  template <int dim, int spacedim>
  class DoFHandler;
  template <int dim, int spacedim>
  class Mapping;
} // namespace dealii

namespace vofdem
{
  /**
   * The lumped mass of the (scalar, continuous) field of `dof_handler`: at each node the
   * integral of its constrained shape function (2-point Gauss rule), summed over the ranks;
   * 0 at the constrained nodes. `lumped_mass` must be set up with the field's partitioning.
   */
  template <int dim>
  void
  compute_lumped_mass(const dealii::DoFHandler<dim, dim>                 &dof_handler,
                      const dealii::Mapping<dim, dim>                    &mapping,
                      const dealii::AffineConstraints<double>            &constraints,
                      dealii::LinearAlgebra::distributed::Vector<double> &lumped_mass);

  /**
   * `v` holds, at each node, the integral of the field against the node's shape function
   * (assembled with `constraints` on each rank). Sum it over the ranks, divide by the
   * lumped mass, fill the hanging nodes and the ghosts.
   */
  void
  finish_lumped_projection(dealii::LinearAlgebra::distributed::Vector<double>       &v,
                           const dealii::LinearAlgebra::distributed::Vector<double> &lumped_mass,
                           const dealii::AffineConstraints<double>                  &constraints);
} // namespace vofdem
