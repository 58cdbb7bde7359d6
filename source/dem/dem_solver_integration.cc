// DEMSolver<dim>: one DEM step, velocity Verlet (the half kicks, the drift, the forces),
// and the end of the settle stage.

#include <deal.II/base/mpi.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/section_timer.h>
#include <vofdem/particles/grain_geometry.h>
#include <vofdem/particles/particle_system.h>

#include "dem_solver_inline.h"
#include "dem_solver_tools.h"
#include <algorithm>
#include <cmath>

namespace vofdem
{
  using namespace dealii;
  using namespace DEM::internal;
  using DEM::Vector3;

  template <int dim>
  void
  DEMSolver<dim>::step(const double dt)
  {
    dt_step = dt;
    // Half a step of velocity Verlet for the velocities of one grain.
    // (m_ and r_ from the last rebuild: m_ has the same bits as rho pi d^3 / 6)
    const auto kick = [&](const unsigned int k, double *props) {
      const double h = half_kick(k, props, dt), h_rot = half_spin_kick(k, dt);
      for (unsigned int c = 0; c < 3; ++c)
        {
          props[velocity + c] += h * props[force + c];
          props[omega + c] += h_rot * props[torque + c];
        }
    };

    double max_move = 0;
    {
      SectionTimer::Scope scope(context.timer, "dem: integration");
      for (unsigned int k = 0; k < n_local; ++k)
        {
          double *props = properties_of[k];
          if (sleeping && props[quiet] >= sleep_time)
            continue; // asleep: it stays where it is
          kick(k, props);
          Point<dim> &location = *location_of[k];
          Vector3     x        = to3<dim>(location);
          for (unsigned int c = 0; c < 3; ++c)
            x[c] += dt * props[velocity + c];
          location = from3<dim>(x);
          max_move = std::max(max_move, (x - position_at_rebuild[k]).norm_square());
        }
    }
    // The largest move over all ranks: known from the last statistics if they
    // predicted this step (the same operations as above, so the same bits).
    // With it the largest overlap of the last forces, for the `Overlap limit` (one more
    // number in the same reduction).
    if (predicted_move >= 0 && predicted_dt == dt)
      {
        max_move = std::sqrt(predicted_move);
        check_overlap(predicted_overlap);
      }
    else
      {
        double local[2] = {max_move, max_overlap}, global[2];
        Utilities::MPI::max(ArrayView<const double>(local, 2),
                            context.mpi_communicator,
                            ArrayView<double>(global, 2));
        max_move = std::sqrt(global[0]);
        check_overlap(global[1]);
      }
    predicted_move = -1;
    if (particles.pour() > 0)
      needs_rebuild = true; // (the particle iterators are invalid now)
    if (needs_rebuild || max_move > 0.5 * skin)
      rebuild();
    else
      {
        SectionTimer::Scope scope(context.timer, "dem: ghost update");
        // Sent at the end of the last step for a step of another length: not this state.
        if (ghost_exchange_pending && early_ghost_dt != dt)
          cancel_ghost_exchange();
        else if (ghost_exchange_pending && context.time.step % 64 == 0)
          check_early_ghost_state();
        if (!ghost_exchange_pending)
          begin_ghost_exchange();
      }

    compute_forces();

    SectionTimer::Scope scope(context.timer, "dem: integration");
    if (!sleeping)
      for (unsigned int k = 0; k < n_local; ++k)
        kick(k, properties_of[k]);
    else
      {
        const double g = gravity.norm();
        n_asleep       = 0;
        for (unsigned int k = 0; k < n_local; ++k)
          {
            double *props = properties_of[k];
            if (props[quiet] >= sleep_time)
              {
                if (!wake_[k])
                  {
                    ++n_asleep;
                    continue;
                  }
                // Woken: it moves from the next step on, with the forces of the
                // next step (this step skipped its contacts with sleeping grains).
                props[quiet] = 0;
                for (unsigned int c = 0; c < 3; ++c)
                  props[force + c] = props[torque + c] = 0;
                continue;
              }
            kick(k, props);
            // Quiet long enough? Then it falls asleep at rest.
            const double  r = r_[k], m = m_[k];
            const Vector3 v = slot(props, velocity), w = slot(props, omega);
            const Vector3 f  = slot(props, force);
            const double  v2 = sleep_velocity * sleep_velocity;
            if (v * v < v2 && r * r * (w * w) < v2 && f.norm() < sleep_force * m * g)
              props[quiet] += dt;
            else
              props[quiet] = 0;
            if (props[quiet] >= sleep_time)
              {
                for (unsigned int c = 0; c < 3; ++c)
                  props[velocity + c] = props[omega + c] = 0;
                ++n_asleep;
              }
          }
      }

    if (settle_energy > 0 && context.time.time >= settle_time * (1 - 1e-12) && !particles.pouring())
      {
        // `Settle energy = translational` leaves out the spin: a packed bed holds rattlers,
        // grains caged by their neighbours without a contact, which keep the spin of their
        // last collision forever in a DEM without fluid (the weir's bed of 23 000 grains:
        // 1e-6 J of rotation, a few grains at 20-45 rad/s, constant for seconds while the
        // translation fell below 1e-7 J).
        const double spin   = settle_translational ? 0. : 1.;
        double       energy = 0;
        for (unsigned int k = 0; k < n_local; ++k)
          {
            // (m_ has the bits of rho pi d^3 / 6, and d = 2 r_ exactly)
            const double *props = properties_of[k];
            const double  d = 2 * r_[k], m = m_[k];
            const Vector3 v = slot(props, velocity), w = slot(props, omega);
            energy += 0.5 * m * (v * v) + spin * 0.05 * m * d * d * (w * w);
          }
        energy = Utilities::MPI::sum(energy, context.mpi_communicator);
        if (energy < settle_energy && particles.handler().n_global_particles() > 0)
          {
            settled = true;
            write_bed_file();
          }
      }
  }



  template void
  DEMSolver<2>::step(const double);
  template void
  DEMSolver<3>::step(const double);
} // namespace vofdem
