// VoidFraction<dim>: the fluid's forces on the grains, the loop over the force models of
// `Forces` (source/coupling/forces/) on batches of grains.

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/lac/trilinos_vector.h>

#include <vofdem/core/section_timer.h>
#include <vofdem/dem/dem_solver.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/particles/grain_geometry.h>
#include <vofdem/particles/particle_system.h>

#include "void_fraction_data.h"
#include <algorithm>
#include <cmath>

namespace vofdem
{
  using namespace dealii;
  using namespace Coupling::internal;

  template <int dim>
  void
  VoidFraction<dim>::compute_forces()
  {
    auto &d = *data;
    if (d.fluid == nullptr)
      return;
    SectionTimer::Scope              scope(context.timer, "coupling: forces");
    const auto                      &fluid_dofs = d.fluid->get_dof_handler();
    const auto                      &solution   = d.fluid->get_solution();
    const auto                      &fe         = fluid_dofs.get_fe();
    const FEValuesExtractors::Vector velocities(0);
    const FEValuesExtractors::Scalar pressure(dim);
    auto                            &handler  = particles->handler();
    const unsigned int               diameter = particles->diameter_slot();
    const unsigned int               velocity = particles->velocity_slot();
    const unsigned int               n_dofs   = d.fe.n_dofs_per_cell();
    const QGauss<dim>                cell_quadrature(fe.degree + 1);

    // The fluid velocity projected onto the Q1 field with the lumped mass,
    // u~_i = int phi_i u / m_i, and div tau in the weak form, -int tau . grad phi_i
    // + int_boundary phi_i tau n, over m_i.
    FEValues<dim> fc(context.mapping,
                     fe,
                     cell_quadrature,
                     update_values | update_gradients | update_JxW_values |
                       update_quadrature_points);
    FEValues<dim> fq(context.mapping, d.fe, cell_quadrature, update_values | update_gradients);
    std::vector<Tensor<1, dim>>          u_cell(cell_quadrature.size());
    std::vector<Tensor<2, dim>>          grad_u(cell_quadrature.size());
    const QGauss<dim - 1>                face_quadrature(fe.degree + 1);
    std::vector<Tensor<2, dim>>          grad_u_face(face_quadrature.size());
    FEFaceValues<dim>                    ff(context.mapping,
                         fe,
                         face_quadrature,
                         update_gradients | update_normal_vectors | update_JxW_values);
    FEFaceValues<dim>                    ffq(context.mapping, d.fe, face_quadrature, update_values);
    std::vector<types::global_dof_index> cell_dofs(n_dofs);
    // The mixture of a cell (alpha_1 of the VOF, as the fluid sees it), or the constant fluid.
    const std::vector<double> *alpha_1 = d.mixture ? &d.mixture->cell_phase_fraction() : nullptr;
    const auto                 water   = [&](const unsigned int active_cell_index) {
      return std::clamp((*alpha_1)[active_cell_index], 0., 1.);
    };
    const auto mixture_viscosity = [&](const unsigned int active_cell_index) {
      if (alpha_1 == nullptr)
        return d.mu;
      const double a = water(active_cell_index);
      return a * d.phases.mu_water + (1 - a) * d.phases.mu_air;
    };
    if (d.filtered || d.needs.stress_divergence)
      {
        std::array<Vector<double>, dim> local, local_tau;
        for (unsigned int c = 0; c < dim; ++c)
          {
            local[c].reinit(n_dofs);
            local_tau[c].reinit(n_dofs);
            d.projected[c]         = 0;
            d.stress_divergence[c] = 0;
          }
        for (const auto &cell : fluid_dofs.active_cell_iterators())
          {
            if (!cell->is_locally_owned())
              continue;
            const typename DoFHandler<dim>::active_cell_iterator vf_cell(&context.triangulation,
                                                                         cell->level(),
                                                                         cell->index(),
                                                                         &d.dof_handler);
            fc.reinit(cell);
            fq.reinit(vf_cell);
            fc[velocities].get_function_values(solution, u_cell);
            fc[velocities].get_function_gradients(solution, grad_u);
            for (unsigned int c = 0; c < dim; ++c)
              local[c] = local_tau[c] = 0;
            // mu of the cell: the constant fluid's, or the VOF's mixture there
            const double mu = mixture_viscosity(cell->active_cell_index());
            // u~: int phi_i u; div tau: -int tau . grad phi_i (+ the boundary traction below)
            for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
              {
                const Tensor<2, dim> tau = mu * (grad_u[q] + transpose(grad_u[q]));
                for (unsigned int i = 0; i < n_dofs; ++i)
                  {
                    const double         phi = fq.shape_value(i, q) * fc.JxW(q);
                    const Tensor<1, dim> tg  = tau * fq.shape_grad(i, q) * fc.JxW(q);
                    for (unsigned int c = 0; c < dim; ++c)
                      {
                        local[c][i] += phi * u_cell[q][c];
                        local_tau[c][i] -= tg[c];
                      }
                  }
              }
            if (d.needs.stress_divergence && cell->at_boundary())
              for (const auto f : cell->face_indices())
                if (cell->face(f)->at_boundary())
                  {
                    ff.reinit(cell, f);
                    ffq.reinit(vf_cell, f);
                    ff[velocities].get_function_gradients(solution, grad_u_face);
                    for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                      {
                        const Tensor<1, dim> traction =
                          mu * (grad_u_face[q] + transpose(grad_u_face[q])) * ff.normal_vector(q) *
                          ff.JxW(q);
                        for (unsigned int i = 0; i < n_dofs; ++i)
                          for (unsigned int c = 0; c < dim; ++c)
                            local_tau[c][i] += ffq.shape_value(i, q) * traction[c];
                      }
                  }
            vf_cell->get_dof_indices(cell_dofs);
            for (unsigned int c = 0; c < dim; ++c)
              {
                d.constraints.distribute_local_to_global(local[c], cell_dofs, d.projected[c]);
                d.constraints.distribute_local_to_global(local_tau[c],
                                                         cell_dofs,
                                                         d.stress_divergence[c]);
              }
          }
        for (unsigned int c = 0; c < dim; ++c)
          {
            d.finish_projection(d.projected[c]);
            d.finish_projection(d.stress_divergence[c]);
          }
      }

    // Drag, -V_p grad p and the kernel-spread exchange K_pf, K_pf u_p.
    std::vector<Point<dim>>     unit;
    std::vector<Tensor<1, dim>> u, grad_p, grad_alpha;
    std::vector<Tensor<2, dim>> grad_u_at;
    std::vector<double>         alpha;
    d.exchange_sum = Tensor<1, dim>();
    d.force_sums.assign(d.forces.size(), Tensor<1, dim>());
    d.fluid_constants.time = context.time.time;
    d.fluid_constants.step = context.time.step;
    const bool   bed       = d.needs.bed_turbulence || d.needs.fluid_fraction_gradient;
    const bool   fluctuate = d.turbulence.fluctuates_drag();
    unsigned int g         = 0; // grain, in the order of compute()
    for (const auto &cell : fluid_dofs.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        const auto n = handler.n_particles_in_cell(cell);
        if (n == 0)
          continue; // no coupling work where there are no grains
        const auto grains = handler.particles_in_cell(cell);
        unit.clear();
        for (const auto &particle : grains)
          unit.push_back(particle.get_reference_location());
        const Quadrature<dim> at_grains(unit);
        FEValues<dim>         fv(context.mapping, fe, at_grains, update_values | update_gradients);
        fv.reinit(cell);
        u.resize(n);
        grad_p.resize(n);
        alpha.resize(n);
        if (!d.filtered)
          fv[velocities].get_function_values(solution, u);
        fv[pressure].get_function_gradients(solution, grad_p);
        if (d.needs.velocity_gradient)
          {
            grad_u_at.resize(n);
            fv[velocities].get_function_gradients(solution, grad_u_at);
          }
        const typename DoFHandler<dim>::active_cell_iterator vf_cell(&context.triangulation,
                                                                     cell->level(),
                                                                     cell->index(),
                                                                     &d.dof_handler);
        FEValues<dim>                                        fa(context.mapping,
                         d.fe,
                         at_grains,
                         d.needs.fluid_fraction_gradient ? update_values | update_gradients :
                                                                                                  update_values);
        fa.reinit(vf_cell);
        fa.get_function_values(d.fluid_fraction, alpha);
        if (d.needs.fluid_fraction_gradient)
          {
            grad_alpha.resize(n);
            fa.get_function_gradients(d.fluid_fraction, grad_alpha);
          }
        // The fluid at the cell's grains, as arrays for the force models.
        auto &b = d.batch;
        b.resize(n);
        if (alpha_1 != nullptr)
          {
            // the mixture at the grains: alpha_1 of the cell, as the fluid's coefficients
            const double a   = water(cell->active_cell_index());
            const double rho = a * d.phases.rho_water + (1 - a) * d.phases.rho_air;
            const double mu  = a * d.phases.mu_water + (1 - a) * d.phases.mu_air;
            std::fill(b.density.begin(), b.density.begin() + n, rho);
            std::fill(b.viscosity.begin(), b.viscosity.begin() + n, mu);
          }
        unsigned int k = 0;
        for (auto &particle : grains)
          {
            AssertIndexRange(g + k + 1, d.grain_offset.size());
            auto         props = particle.get_properties();
            const double dp    = props[diameter];
            b.diameter[k]      = dp;
            b.volume[k]        = grain::coupled_volume<dim>(dp);
            for (unsigned int c = 0; c < dim; ++c)
              b.velocity[k][c] = props[velocity + c];
            b.properties[k] = props.data();
            // u_f = sum over the kernel's cells and dofs of b_i u~_i, and div tau likewise
            Tensor<1, dim> uf, div_tau;
            if (d.filtered || d.needs.stress_divergence)
              for (unsigned int e = d.grain_offset[g + k]; e < d.grain_offset[g + k + 1]; ++e)
                {
                  const unsigned int             c = d.grain_cell[e];
                  const double                  *w = &d.grain_weight[e * n_dofs];
                  const types::global_dof_index *i = &d.dofs[c * n_dofs];
                  for (unsigned int j = 0; j < n_dofs; ++j)
                    for (unsigned int m = 0; m < dim; ++m)
                      {
                        uf[m] += w[j] * d.projected[m](i[j]);
                        div_tau[m] += w[j] * d.stress_divergence[m](i[j]);
                      }
                }
            b.fluid_velocity[k]    = d.filtered ? uf : u[k];
            b.stress_divergence[k] = div_tau;
            b.pressure_gradient[k] = grad_p[k];
            b.void_fraction[k]     = std::max(alpha[k], d.alpha_min);
            b.total[k]             = Tensor<1, dim>();
            if (d.reaction)
              b.reaction[k] = Tensor<1, dim>();
            if (d.needs.fluid_fraction_gradient)
              b.fluid_fraction_gradient[k] = grad_alpha[k];
            if (d.needs.velocity_gradient)
              b.velocity_gradient[k] = grad_u_at[k];
            if (bed)
              {
                // the grains of the bed surface (doc/models.md): all, or those whose alpha_f
                // lies in the band of `subsection Bed surface` and grows upwards (the top of a
                // bed, not its underside at a plate); there the seed's alpha_f of the mean drag
                // if `Drag void fraction` > 0
                // (in a three-phase scene only grains in water: alpha_1 of the cell >= 1/2)
                const bool surface =
                  (!d.bed_band || (alpha[k] >= d.bed_alpha_range[0] &&
                                   alpha[k] <= d.bed_alpha_range[1] && grad_alpha[k] * d.up > 0)) &&
                  (alpha_1 == nullptr || water(cell->active_cell_index()) >= 0.5);
                b.bed_surface[k] = surface ? 1. : 0.;
                if (surface && d.bed_drag_alpha > 0)
                  b.void_fraction[k] = std::max(d.bed_drag_alpha, d.alpha_min);
              }
            if (d.needs.bed_turbulence)
              b.id[k] = particle.get_id();
            ++k;
          }
        // Zanke's n and u'_rms/u* of the grains (seed eqs. 8-10), for the drag fluctuation
        // and the `zanke` lift.
        if (d.needs.bed_turbulence)
          d.turbulence.fill(d.fluid_constants,
                            n,
                            b.id.data(),
                            b.diameter.data(),
                            b.velocity.data(),
                            b.fluid_velocity.data(),
                            alpha_1 != nullptr ? b.density.data() : nullptr,
                            alpha_1 != nullptr ? b.viscosity.data() : nullptr,
                            b.bed_surface.data(),
                            b.random_normal.data(),
                            b.rms_ratio.data(),
                            b.intensity.data());

        // Each model's force, summed in the models' fixed order: the drag first (its gamma
        // is known to the others), then `Lift model`, then the list `Forces`.
        const GrainBatch<dim> batch = b.view();
        for (unsigned int m = 0; m < d.forces.size(); ++m)
          {
            d.forces[m]->compute(d.fluid_constants, batch);
            if (m == 0 && fluctuate) // eq. 8 on the drag, before the lift reads |F_D|
              d.turbulence.fluctuate(n,
                                     b.random_normal.data(),
                                     b.intensity.data(),
                                     b.bed_surface.data(),
                                     b.drag_coefficient.data(),
                                     b.force.data());
            for (unsigned int j = 0; j < n; ++j)
              {
                b.total[j] += b.force[j];
                d.force_sums[m] += b.force[j];
              }
            if (d.reaction && d.reacts[m])
              for (unsigned int j = 0; j < n; ++j)
                b.reaction[j] += b.force[j];
          }

        for (unsigned int j = 0; j < n; ++j, ++g)
          {
            double *const         props = b.properties[j];
            const Tensor<1, dim> &up    = b.velocity[j];
            const Tensor<1, dim> &f     = b.total[j];
            const double          gamma = b.drag_coefficient[j];
            const Tensor<1, dim>  slip  = b.fluid_velocity[j] - up;
            // `updated`: the DEM adds gamma (u_f - u_p) itself in every sub-step. The DEM's
            // total force, with which its next sub-step starts (the first half kick of
            // velocity Verlet), takes the new fluid force in place of the old one.
            for (unsigned int c = 0; c < dim; ++c)
              {
                const double old_total =
                  props[d.fluid_force + c] +
                  props[d.drag_coefficient_slot] * (props[d.drag_velocity_slot + c] - up[c]);
                props[d.fluid_force + c]        = d.updated ? f[c] - gamma * slip[c] : f[c];
                props[d.drag_velocity_slot + c] = b.fluid_velocity[j][c];
                if (d.dem_force != numbers::invalid_unsigned_int)
                  props[d.dem_force + c] += f[c] - old_total;
              }
            props[d.drag_coefficient_slot]     = d.updated ? gamma : 0.;
            props[d.exchange_coefficient_slot] = gamma;
            if (bed)
              props[d.bed_surface_slot] = b.bed_surface[j];
            // The exchange at this solution, for the momentum balance.
            d.accumulate_exchange(g, gamma, up);
            if (d.reaction)
              {
                for (unsigned int c = 0; c < dim; ++c)
                  props[d.reaction_slot + c] = b.reaction[j][c];
                d.accumulate_reaction(g, b.reaction[j]);
              }
          }
      }
    AssertDimension(g + 1, d.grain_offset.size());

    d.assemble_exchange();

    // What the fluid feels at the same solution, int K (u_f - <u_p>) dV, from the Q1 fields
    // K and K u_p that CouplingCoefficients::fill() hands to the fluid's assembly, here at
    // the same quadrature points (without fill()'s point inversion: this runs every step).
    if (d.two_way)
      {
        std::vector<double>                  k_dofs(n_dofs), k_q(cell_quadrature.size());
        std::array<std::vector<double>, dim> ku_q;
        for (auto &v : ku_q)
          v.resize(cell_quadrature.size());
        for (const auto &cell : fluid_dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const typename DoFHandler<dim>::active_cell_iterator vf_cell(&context.triangulation,
                                                                           cell->level(),
                                                                           cell->index(),
                                                                           &d.dof_handler);
              vf_cell->get_dof_values(d.exchange, k_dofs.begin(), k_dofs.end());
              if (*std::max_element(k_dofs.begin(), k_dofs.end()) <= 0)
                continue;
              fc.reinit(cell);
              fq.reinit(vf_cell);
              fc[velocities].get_function_values(solution, u_cell);
              fq.get_function_values(d.exchange, k_q);
              for (unsigned int m = 0; m < dim; ++m)
                fq.get_function_values(d.exchange_velocity[m], ku_q[m]);
              for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
                for (unsigned int m = 0; m < dim; ++m)
                  d.exchange_sum[m] += (k_q[q] * u_cell[q][m] - ku_q[m][q]) * fc.JxW(q);
            }
        // The explicit part, the lift models' forces spread (the fluid feels minus it).
        if (d.reaction)
          for (const auto &cell : fluid_dofs.active_cell_iterators())
            if (cell->is_locally_owned())
              {
                const typename DoFHandler<dim>::active_cell_iterator vf_cell(&context.triangulation,
                                                                             cell->level(),
                                                                             cell->index(),
                                                                             &d.dof_handler);
                bool                                                 any = false;
                for (unsigned int m = 0; m < dim && !any; ++m)
                  {
                    vf_cell->get_dof_values(d.exchange_force[m], k_dofs.begin(), k_dofs.end());
                    for (const double v : k_dofs)
                      any = any || v != 0;
                  }
                if (!any)
                  continue;
                fc.reinit(cell);
                fq.reinit(vf_cell);
                for (unsigned int m = 0; m < dim; ++m)
                  {
                    fq.get_function_values(d.exchange_force[m], k_q);
                    for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
                      d.exchange_sum[m] += k_q[q] * fc.JxW(q);
                  }
              }
      }
  }



  template void
  VoidFraction<2>::compute_forces();
  template void
  VoidFraction<3>::compute_forces();
} // namespace vofdem
