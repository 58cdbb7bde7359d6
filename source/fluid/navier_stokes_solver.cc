// NavierStokes<dim>: the nonlinear solve of a step (Newton or Picard, with Jacobian reuse
// and step halving) and the linear solves inside it (direct, or GMRES with ILU/AMG).

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <deal.II/numerics/vector_tools.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/section_timer.h>

#include "direct_factorization.h"
#include "navier_stokes.h"
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  unsigned int
  NavierStokes<dim>::solve_linear(VectorType &update, const double residual)
  {
    SectionTimer::Scope scope(context.timer, "fluid linear solve");
    update = 0;
    if (linear_method == "direct")
      {
        direct->solve(update, system_rhs);
        return 1;
      }

    if (!preconditioner_object)
      {
        SectionTimer::Scope inner(context.timer, "fluid preconditioner");
        if (preconditioner == "ilu")
          {
            auto ilu = std::make_unique<TrilinosWrappers::PreconditionILU>();
            ilu->initialize(
              system_matrix,
              TrilinosWrappers::PreconditionILU::AdditionalData(static_cast<unsigned int>(ilu_fill),
                                                                1e-12,
                                                                1.0,
                                                                0));
            preconditioner_object = std::move(ilu);
          }
        else
          {
            auto amg = std::make_unique<TrilinosWrappers::PreconditionAMG>();
            TrilinosWrappers::PreconditionAMG::AdditionalData data;
            data.elliptic              = false;
            data.higher_order_elements = velocity_degree > 1;
            data.n_cycles              = 1;
            data.w_cycle               = false;
            data.aggregation_threshold = 1e-14;
            data.smoother_sweeps       = 2;
            data.smoother_type         = "ILU";
            data.coarse_type           = "Amesos-KLU";
            DoFTools::extract_constant_modes(dof_handler,
                                             ComponentMask(dim + 1, true),
                                             data.constant_modes);
            amg->initialize(system_matrix, data);
            preconditioner_object = std::move(amg);
          }
      }
    SolverControl control(linear_max, std::max(linear_tolerance * residual, 1e-15), false, false);
    SolverGMRES<VectorType> solver(control, SolverGMRES<VectorType>::AdditionalData(200, true));
    try
      {
        solver.solve(system_matrix, update, system_rhs, *preconditioner_object);
      }
    catch (const SolverControl::NoConvergence &e)
      {
        std::ostringstream message;
        message << "The fluid's GMRES did not converge at step " << context.time.step
                << " (t = " << context.time.time << " s): residual " << e.last_residual << " after "
                << e.last_step << " iterations (target " << control.tolerance()
                << "). Raise `Maximum iterations` or use `Preconditioner = "
                   "amg` in `subsection Fluid / subsection Linear solver`, or reduce `Time step`.";
        throw RunError(message.str());
      }
    if (!reuse_preconditioner || control.last_step() > 100)
      preconditioner_object.reset();
    return control.last_step();
  }



  template <int dim>
  std::string
  NavierStokes<dim>::locate_non_finite() const
  {
    std::vector<types::global_dof_index> dofs(fe->n_dofs_per_cell());
    Point<dim>                           where;
    int                                  found = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && !found)
        {
          cell->get_dof_indices(dofs);
          for (const auto i : dofs)
            if (!std::isfinite(present[i]) ||
                (system_rhs.in_local_range(i) && !std::isfinite(system_rhs[i])))
              {
                where = cell->center();
                found = 1;
                break;
              }
        }
    const int rank =
      dealii::Utilities::MPI::min(found ? static_cast<int>(
                                            dealii::Utilities::MPI::this_mpi_process(comm)) :
                                          std::numeric_limits<int>::max(),
                                  comm);
    if (rank == std::numeric_limits<int>::max())
      return "somewhere in the residual";
    where = dealii::Utilities::MPI::broadcast(comm, where, rank);
    std::ostringstream s;
    s << "first in the cell at (" << where << ") (solution or residual)";
    return s.str();
  }



  template <int dim>
  void
  NavierStokes<dim>::newton_solve()
  {
    make_constraints(context.time.time, false, true);
    // Initial guess: the last solution, extrapolated linearly in time when there is
    // a history (halves the Newton iterations of smooth transients), with this
    // step's boundary values.
    VectorType guess(owned, comm);
    guess = present;
    if (!context.time.steady && steps_done > 0 && context.time.dt_old > 0)
      {
        VectorType older(owned, comm);
        older          = older_solution;
        const double w = context.time.dt / context.time.dt_old;
        guess.sadd(1 + w, -w, older);
      }
    nonzero_constraints.distribute(guess);
    present = guess;

    VectorType update(owned, comm);
    residual_history.clear();
    last_linear_iterations = 0;
    last_jacobian_updates  = 0;
    if (!jacobian_reuse)
      {
        preconditioner_object.reset();
        direct.reset();
      }
    // The factorization of a new Jacobian at `present` (the residual too).
    const auto refresh_jacobian = [&]() {
      assemble(true);
      ++last_jacobian_updates;
      if (linear_method == "direct")
        {
          SectionTimer::Scope scope(context.timer, "fluid factorization");
          // The same pattern as the last factorization's (`direct` is reset with the
          // mesh): its analysis is kept, only the numeric phase is repeated.
          if (!direct)
            direct = std::make_unique<DirectFactorization>();
          if (direct_solver == "mumps")
            {
              // The workspace grows on INFOG(1) = -9 (DirectFactorization); if
              // MUMPS still fails, KLU for the rest of the run.
              if (!direct->refactorize(system_matrix, "Amesos_Mumps", comm, mumps_workspace))
                {
                  direct_solver = "klu";
                  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
                    std::cerr << "vofdem: MUMPS could not factorize the fluid's Jacobian "
                                 "at step "
                              << context.time.step << "; continuing with `Direct solver = klu`."
                              << std::endl;
                }
            }
          if (direct_solver == "klu")
            AssertThrow(direct->refactorize(system_matrix, "Amesos_Klu", comm, mumps_workspace),
                        ExcMessage("KLU could not factorize the fluid's Jacobian at "
                                   "step " +
                                   std::to_string(context.time.step) + "."));
        }
    };

    double     first    = 0;
    double     residual = assemble(false);
    double     trial    = 0;
    VectorType base(owned, comm);
    for (unsigned int it = 0;; ++it)
      {
        residual_history.push_back(residual);
        if (it == 0)
          first = residual;
        if (!std::isfinite(residual))
          {
            std::ostringstream message;
            message << "The fluid solution is not finite at step " << context.time.step
                    << " (t = " << context.time.time << " s), " << locate_non_finite()
                    << ". Reduce `Time step` in `subsection Simulation control` or set `Maximum "
                       "CFL` in `subsection Fluid`; the last good checkpoint is kept.";
            throw RunError(message.str());
          }
        if (residual <= std::max(newton_tolerance, newton_relative * first))
          {
            last_newton_iterations = it;
            last_residual          = residual;
            break;
          }
        if (it == newton_max)
          {
            std::ostringstream message;
            message << "The fluid's " << (newton ? "Newton" : "Picard")
                    << " iteration did not converge at step " << context.time.step
                    << " (t = " << context.time.time << " s) in " << newton_max
                    << " iterations; residuals:";
            for (const double r : residual_history)
              message << ' ' << std::setprecision(3) << r;
            message << " (tolerance " << newton_tolerance
                    << "). Reduce `Time step`, or raise `Maximum iterations` in `subsection "
                       "Fluid / subsection Nonlinear solver`; the last good checkpoint is kept.";
            throw RunError(message.str());
          }
        // A direct solver keeps its factorization while it contracts the residual
        // by `Reuse contraction` per iteration (also into the next step);
        // otherwise the Jacobian is assembled (and factorized) anew.
        const bool contracting =
          it == 0 || residual <= reuse_contraction * residual_history[residual_history.size() - 2];
        const bool reuse = linear_method == "direct" && jacobian_reuse && direct && contracting;
        if (!reuse)
          refresh_jacobian();
        last_linear_iterations += solve_linear(update, residual);
        zero_constraints.distribute(update);

        // Globalisation: the step is kept if it lowers the residual. If not, and the
        // Jacobian was an old one, the step is computed again with the Jacobian of
        // this iterate; then the step is halved (down to 1/64, which is kept whatever
        // its residual, for the iteration limit to decide).
        base         = present;
        bool   stale = reuse;
        double step  = 1;
        for (;;)
          {
            guess = base;
            guess.add(step, update);
            present = guess;
            trial   = assemble(false);
            if (std::isfinite(trial) &&
                (trial < residual || trial <= std::max(newton_tolerance, newton_relative * first)))
              break;
            if (stale)
              {
                present = base;
                refresh_jacobian();
                last_linear_iterations += solve_linear(update, residual);
                zero_constraints.distribute(update);
                stale = false;
                continue;
              }
            if (step <= 1. / 64)
              break;
            step /= 2;
          }
        residual = trial;
      }
    normalize_pressure();
  }



  template <int dim>
  void
  NavierStokes<dim>::normalize_pressure()
  {
    if (!pin_pressure)
      return;
    const double mean = VectorTools::compute_mean_value(context.mapping,
                                                        dof_handler,
                                                        QGauss<dim>(velocity_degree + 1),
                                                        present,
                                                        dim);
    VectorType   owned_vector(owned, comm);
    owned_vector = present;
    for (const auto i : pressure_dofs)
      owned_vector[i] -= mean;
    owned_vector.compress(VectorOperation::insert);
    present = owned_vector;
  }



  template unsigned int
  NavierStokes<2>::solve_linear(TrilinosWrappers::MPI::Vector &, const double);
  template std::string
  NavierStokes<2>::locate_non_finite() const;
  template void
  NavierStokes<2>::newton_solve();
  template void
  NavierStokes<2>::normalize_pressure();
  template unsigned int
  NavierStokes<3>::solve_linear(TrilinosWrappers::MPI::Vector &, const double);
  template std::string
  NavierStokes<3>::locate_non_finite() const;
  template void
  NavierStokes<3>::newton_solve();
  template void
  NavierStokes<3>::normalize_pressure();
} // namespace vofdem
