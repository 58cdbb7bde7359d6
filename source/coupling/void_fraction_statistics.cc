// VoidFraction<dim>: the coupling's statistics (the void fraction's conservation and the
// forces on the grains) and the bed column that the `bed statistics` postprocessor measures.

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/lac/trilinos_vector.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/statistics.h>
#include <vofdem/dem/dem_solver.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/particles/grain_geometry.h>
#include <vofdem/particles/particle_system.h>

#include "void_fraction_data.h"
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

namespace vofdem
{
  using namespace dealii;
  using namespace Coupling::internal;

  template <int dim>
  void
  VoidFraction<dim>::add_statistics(Statistics &statistics)
  {
    auto             &d = *data;
    const QGauss<dim> quadrature(2);
    FEValues<dim> fe_values(context.mapping, d.fe, quadrature, update_values | update_JxW_values);
    std::vector<double>   values(quadrature.size());
    std::vector<ExactSum> sums(3); // solid volume, grain volume, volume clipped
    double                minimum = 1;
    for (const auto &cell : d.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(d.fluid_fraction, values);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              sums[0] += (1 - values[q]) * fe_values.JxW(q);
              sums[2] += std::max(d.alpha_min - values[q], 0.) * fe_values.JxW(q);
              minimum = std::min(minimum, values[q]);
            }
        }
    for (const auto &particle : particles->handler())
      {
        const double dp = particle.get_properties()[particles->diameter_slot()];
        sums[1] += grain::coupled_volume<dim>(dp);
      }
    ExactSum::reduce(sums, context.mpi_communicator);
    const double solid = sums[0].value(), grains = sums[1].value();
    if (d.bed_surface_slot != numbers::invalid_unsigned_int)
      {
        // the grains that felt the bed's turbulence and lift in the last force computation
        unsigned long long surface = 0;
        for (const auto &particle : particles->handler())
          surface += particle.get_properties()[d.bed_surface_slot] > 0;
        statistics.add_integer("bed_surface_grains",
                               Utilities::MPI::sum(surface, context.mpi_communicator));
      }
    statistics.add("grain_volume", grains);
    statistics.add("solid_volume", solid);
    statistics.add("void_fraction_conservation_error",
                   grains > 0 ? std::abs(solid - grains) / grains : std::abs(solid));
    statistics.add("void_fraction_min", Utilities::MPI::min(minimum, context.mpi_communicator));
    statistics.add("void_fraction_clipped_volume", sums[2].value());
    if (d.fluid != nullptr)
      {
        // The sums of the models by their columns (drag, exchange, pressure, viscous,
        // lift: the first four always, for scripts; lift with a lift model).
        const auto column_of = [&](const std::string &column) -> int {
          if (column == "total_drag_force")
            return 0;
          if (column == "total_pressure_force")
            return 2;
          if (column == "total_viscous_force")
            return 3;
          if (column == "total_lift_force")
            return 4;
          if (column == "total_shear_lift_force")
            return 5;
          return -1;
        };
        // 6: the sum of the forces whose reaction the fluid feels (drag, lift: seed eq. 6)
        std::vector<ExactSum> forces(7 * dim);
        bool                  has_lift = false, has_shear_lift = false;
        for (unsigned int c = 0; c < dim; ++c)
          forces[dim + c] += d.exchange_sum[c];
        for (unsigned int m = 0; m < d.forces.size(); ++m)
          {
            const int column = column_of(d.forces[m]->statistics_column());
            has_lift         = has_lift || column == 4;
            has_shear_lift   = has_shear_lift || column == 5;
            if (column >= 0)
              for (unsigned int c = 0; c < dim; ++c)
                forces[column * dim + c] += d.force_sums[m][c];
            if (m == 0 || (d.reaction && d.reacts[m]))
              for (unsigned int c = 0; c < dim; ++c)
                forces[6 * dim + c] += d.force_sums[m][c];
          }
        ExactSum::reduce(forces, context.mpi_communicator);
        Tensor<1, dim> drag, exchange, coupled;
        for (unsigned int c = 0; c < dim; ++c)
          {
            drag[c]     = forces[c].value();
            exchange[c] = forces[dim + c].value();
            coupled[c]  = forces[6 * dim + c].value();
          }
        // Newton's third law: the drag on the grains and the exchange's reaction on the
        // fluid (R_pf = K (<u_p> - u), at the solution the forces used) cancel to round-off
        // with the filtered u_f, up to the difference of the two velocities otherwise.
        statistics.add("total_drag_force", drag.norm());
        Tensor<1, dim> pressure_force, viscous_force;
        for (unsigned int c = 0; c < dim; ++c)
          {
            pressure_force[c] = forces[2 * dim + c].value();
            viscous_force[c]  = forces[3 * dim + c].value();
          }
        statistics.add("total_pressure_force", pressure_force.norm());
        statistics.add("total_viscous_force", viscous_force.norm());
        if (has_lift)
          {
            Tensor<1, dim> lift_force;
            for (unsigned int c = 0; c < dim; ++c)
              lift_force[c] = forces[4 * dim + c].value();
            statistics.add("total_lift_force", lift_force.norm());
          }
        if (has_shear_lift)
          {
            Tensor<1, dim> lift_force;
            for (unsigned int c = 0; c < dim; ++c)
              lift_force[c] = forces[5 * dim + c].value();
            statistics.add("total_shear_lift_force", lift_force.norm());
          }
        // V_p (-grad p + div tau) summed: the force of the fluid's stress without the drag
        // (zero in steady parallel flow, where the two balance).
        statistics.add("total_stress_force", (pressure_force + viscous_force).norm());
        // With a lift model the fluid feels the lift too (seed eq. 6): the balance is that
        // of drag + lift (`coupled`) against the exchange.
        statistics.add("momentum_balance_error",
                       coupled.norm() > 0 ? (coupled - exchange).norm() / coupled.norm() : 0.);
      }
  }



  template <int dim>
  typename VoidFraction<dim>::BedColumn
  VoidFraction<dim>::bed_column() const
  {
    BedColumn column;
    column.up            = data->up;
    column.bottom        = data->bed_bottom;
    column.cross_section = data->cross_section;
    return column;
  }



  template void
  VoidFraction<2>::add_statistics(Statistics &);
  template VoidFraction<2>::BedColumn
  VoidFraction<2>::bed_column() const;
  template VoidFraction<3>::BedColumn
  VoidFraction<3>::bed_column() const;
  template void
  VoidFraction<3>::add_statistics(Statistics &);
} // namespace vofdem
