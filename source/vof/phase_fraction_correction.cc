// The step of the phase fraction: the face fluxes made discretely conservative by the
// continuity correction (a graph Laplacian solved with CG-AMG), then the sub-cycled update.

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/section_timer.h>

#include "phase_fraction_data.h"
#include <algorithm>
#include <cmath>

namespace vofdem
{
  using namespace dealii;

  /** Fill the graph Laplacian of the continuity correction and its AMG preconditioner. */
  template <typename Data>
  void
  build_correction(Data &d, const MPI_Comm comm)
  {
    TrilinosWrappers::SparsityPattern pattern(d.owned, d.owned, d.relevant, comm);
    const types::global_dof_index     pinned = 0;
    const bool pin = d.singular && d.owned.n_elements() > 0 && d.owned.is_element(pinned);
    const auto add = [&](const types::global_dof_index i, const types::global_dof_index j) {
      if (d.owned.is_element(i))
        pattern.add(i, j);
    };
    for (const auto &face : d.faces)
      {
        const auto i = d.dof[face.K];
        add(i, i);
        if (face.L != none)
          {
            const auto j = d.dof[face.L];
            add(i, j);
            add(j, i);
            add(j, j);
          }
      }
    if (pin)
      pattern.add(pinned, pinned);
    pattern.compress();
    d.laplacian.reinit(pattern);
    const auto skip = [&](const types::global_dof_index i, const types::global_dof_index j) {
      return d.singular && (i == pinned || j == pinned);
    };
    const auto enter =
      [&](const types::global_dof_index i, const types::global_dof_index j, const double v) {
        if (d.owned.is_element(i) && !skip(i, j))
          d.laplacian.add(i, j, v);
      };
    for (const auto &face : d.faces)
      {
        const double c = face.coefficient;
        const auto   i = d.dof[face.K];
        if (face.L == none)
          {
            if (face.kind == FaceKind::open)
              enter(i, i, c);
          }
        else
          {
            const auto j = d.dof[face.L];
            enter(i, i, c);
            enter(i, j, -c);
            enter(j, j, c);
            enter(j, i, -c);
          }
      }
    if (pin)
      d.laplacian.add(pinned, pinned, 1.);
    d.laplacian.compress(VectorOperation::add);
    TrilinosWrappers::PreconditionAMG::AdditionalData amg;
    amg.elliptic              = true;
    amg.higher_order_elements = false;
    amg.smoother_sweeps       = 2;
    d.amg.initialize(d.laplacian, amg);
    d.rhs.reinit(d.owned, comm);
    d.solution.reinit(d.owned, comm);
    d.matrix_ready = true;
  }



  template <int dim>
  void
  PhaseFraction<dim>::advance(const Stage)
  {
    auto               &d = *data;
    SectionTimer::Scope scope(context.timer, "vof");
    const MPI_Comm      comm  = context.mpi_communicator;
    const double        dt    = context.time.dt;
    const double        t_new = context.time.time;
    if (!d.matrix_ready)
      build_correction(d, comm);

    // Fluxes at the start of the step (the fluid's u^n) or at mid-step (a function).
    compute_fluxes<dim>(d, context, d.use_fluid ? t_new - dt : t_new - 0.5 * dt);

    // The fluid volume each cell must hold at t_new: int_K alpha_f(t_new).
    // With the coupling: its alpha_f of the grains now, which the fluid's step uses too.
    std::vector<double> target(d.cell_volume.size(), 0.);
    if (d.coupled != nullptr)
      coupled_cell_integrals<dim>(d, context.mapping, QGauss<dim>(3), target);
    else if (d.constant_void_fraction)
      for (const unsigned int k : d.owned_cells)
        target[k] = d.void_fraction_value * d.cell_volume[k];
    else
      {
        d.void_fraction->set_time(t_new);
        cell_integrals<dim>(d, context.mapping, *d.void_fraction, QGauss<dim>(4), target);
      }

    // Continuity correction: F~ = F + c (phi_K - phi_L) with sum_faces F~ = -(target - W)/dt.
    {
      SectionTimer::Scope inner(context.timer, "vof: continuity correction");
      std::vector<double> residual(d.cell_volume.size(), 0.);
      for (const unsigned int k : d.owned_cells)
        residual[k] = (target[k] - d.fluid_volume[k]) / dt;
      for (unsigned int r = 0; r < d.faces.size(); ++r)
        {
          const auto &face = d.faces[r];
          if (face.K_owned)
            residual[face.K] += d.flux[r];
          if (face.L_owned)
            residual[face.L] -= d.flux[r];
        }
      for (const unsigned int k : d.owned_cells)
        d.rhs[d.dof[k]] = -residual[k];
      if (d.singular && d.owned.is_element(0))
        d.rhs[0] = 0;
      d.rhs.compress(VectorOperation::insert);
      const double norm       = d.rhs.l2_norm();
      d.solution              = 0;
      d.correction_iterations = 0;
      if (norm > 0)
        {
          SolverControl                           control(2000, d.tolerance * norm);
          SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
          cg.solve(d.laplacian, d.solution, d.rhs, d.amg);
          d.correction_iterations = control.last_step();
        }
      for (const unsigned int k : d.owned_cells)
        d.phi[k] = d.solution[d.dof[k]];
      d.exchange(d.phi);
      for (unsigned int r = 0; r < d.faces.size(); ++r)
        {
          const auto &face = d.faces[r];
          if (face.L != none)
            d.corrected[r] = d.flux[r] + face.coefficient * (d.phi[face.K] - d.phi[face.L]);
          else
            d.corrected[r] =
              d.flux[r] + (face.kind == FaceKind::open ? face.coefficient * d.phi[face.K] : 0.);
        }
    }

    // Sub-steps: the largest Courant number dt sum(outflux) / W over the step.
    std::vector<double> out(d.cell_volume.size(), 0.), net(d.cell_volume.size(), 0.);
    for (unsigned int r = 0; r < d.faces.size(); ++r)
      {
        const auto  &face = d.faces[r];
        const double F    = d.corrected[r];
        if (face.K_owned)
          {
            out[face.K] += std::max(F, 0.);
            net[face.K] += F;
          }
        if (face.L_owned)
          {
            out[face.L] += std::max(-F, 0.);
            net[face.L] -= F;
          }
      }
    double courant = 0, continuity = 0;
    for (const unsigned int k : d.owned_cells)
      {
        const double W_new = d.fluid_volume[k] - dt * net[k];
        courant            = std::max(courant, dt * out[k] / std::min(d.fluid_volume[k], W_new));
        continuity         = std::max(continuity, std::abs(W_new - target[k]) / d.cell_volume[k]);
      }
    courant            = Utilities::MPI::max(courant, comm);
    d.continuity_error = Utilities::MPI::max(continuity, comm);
    if (!(std::isfinite(courant) && courant / d.max_courant < 1e5))
      throw RunError("The phase fraction's Courant number is " + std::to_string(courant) +
                     " at step " + std::to_string(context.time.step) +
                     " (t = " + std::to_string(t_new) +
                     " s): the velocity is not finite or a cell empties its fluid volume. "
                     "Reduce `Time step` in `subsection Simulation control`; the last good "
                     "checkpoint is kept.");
    const unsigned int n_sub =
      std::max(1u, static_cast<unsigned int>(std::ceil(courant / d.max_courant - 1e-12)));
    d.subcycles = n_sub;
    std::vector<ExactSum> outflow(1);
    for (unsigned int s = 0; s < n_sub; ++s)
      outflow[0] += substep<dim>(d, dt / n_sub);
    ExactSum::reduce(outflow, comm);
    d.boundary_outflow += outflow[0].value();
    compute_capillary_force<dim>(d, context.mapping);
  }



  template void
  build_correction(PhaseFraction<2>::Data &, const MPI_Comm);
  template void
  PhaseFraction<2>::advance(const Stage);
  template void
  build_correction(PhaseFraction<3>::Data &, const MPI_Comm);
  template void
  PhaseFraction<3>::advance(const Stage);
} // namespace vofdem
