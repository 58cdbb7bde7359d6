// project_lumped(): the lumped L2 projection onto the continuous Q1 space of the phase
// fraction's Data, for the surface tension and the bubble statistics.
#pragma once

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/vector.h>

#include <vofdem/core/lumped_projection.h>

#include <vector>

namespace vofdem
{
  /**
   * Lumped L2 projection onto Q1 of a field that `fill(cell, fe_values, values)` gives at
   * the quadrature points of each owned cell; hanging nodes constrained; with ghosts.
   */
  template <int dim, typename Data, typename Fill>
  void
  project_lumped(Data                       &d,
                 const dealii::Mapping<dim> &mapping,
                 const Fill                 &fill,
                 typename Data::Vector      &result,
                 const dealii::UpdateFlags   flags)
  {
    const dealii::QGauss<dim>                    quadrature(2);
    dealii::FEValues<dim>                        fe_values(mapping,
                                    d.fe_smooth,
                                    quadrature,
                                    flags | dealii::update_values | dealii::update_JxW_values);
    std::vector<dealii::types::global_dof_index> indices(d.fe_smooth.n_dofs_per_cell());
    dealii::Vector<double>                       local(d.fe_smooth.n_dofs_per_cell());
    std::vector<double>                          at_q(quadrature.size());
    result.zero_out_ghost_values();
    result = 0;
    for (const auto &cell : d.smooth_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fill(cell, fe_values, at_q);
          local = 0;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            for (unsigned int i = 0; i < local.size(); ++i)
              local[i] += at_q[q] * fe_values.shape_value(i, q) * fe_values.JxW(q);
          cell->get_dof_indices(indices);
          d.smooth_constraints.distribute_local_to_global(local, indices, result);
        }
    finish_lumped_projection(result, d.lumped_mass, d.smooth_constraints);
  }
} // namespace vofdem
