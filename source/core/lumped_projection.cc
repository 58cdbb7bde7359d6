// The lumped mass and the end of a lumped L2 projection onto Q1 (lumped_projection.h).
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/lac/vector.h>

#include <vofdem/core/lumped_projection.h>

#include <vector>

namespace vofdem
{
  template <int dim>
  void
  compute_lumped_mass(const dealii::DoFHandler<dim, dim>                 &dof_handler,
                      const dealii::Mapping<dim, dim>                    &mapping,
                      const dealii::AffineConstraints<double>            &constraints,
                      dealii::LinearAlgebra::distributed::Vector<double> &lumped_mass)
  {
    const auto                                  &fe = dof_handler.get_fe();
    const dealii::QGauss<dim>                    quadrature(2);
    dealii::FEValues<dim>                        values(mapping,
                                 fe,
                                 quadrature,
                                 dealii::update_values | dealii::update_JxW_values);
    std::vector<dealii::types::global_dof_index> indices(fe.n_dofs_per_cell());
    dealii::Vector<double>                       local(fe.n_dofs_per_cell());
    lumped_mass = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          values.reinit(cell);
          local = 0;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            for (unsigned int i = 0; i < local.size(); ++i)
              local[i] += values.shape_value(i, q) * values.JxW(q);
          cell->get_dof_indices(indices);
          constraints.distribute_local_to_global(local, indices, lumped_mass);
        }
    lumped_mass.compress(dealii::VectorOperation::add);
  }



  void
  finish_lumped_projection(dealii::LinearAlgebra::distributed::Vector<double>       &v,
                           const dealii::LinearAlgebra::distributed::Vector<double> &lumped_mass,
                           const dealii::AffineConstraints<double>                  &constraints)
  {
    v.compress(dealii::VectorOperation::add);
    for (unsigned int i = 0; i < v.locally_owned_size(); ++i)
      if (lumped_mass.local_element(i) > 0)
        v.local_element(i) /= lumped_mass.local_element(i);
    v.update_ghost_values();
    constraints.distribute(v);
    v.update_ghost_values();
  }



  template void
  compute_lumped_mass<2>(const dealii::DoFHandler<2, 2> &,
                         const dealii::Mapping<2, 2> &,
                         const dealii::AffineConstraints<double> &,
                         dealii::LinearAlgebra::distributed::Vector<double> &);
  template void
  compute_lumped_mass<3>(const dealii::DoFHandler<3, 3> &,
                         const dealii::Mapping<3, 3> &,
                         const dealii::AffineConstraints<double> &,
                         dealii::LinearAlgebra::distributed::Vector<double> &);
} // namespace vofdem
