// DEMSolver<dim>: the statistics of the grains (kinetic energy, contacts, neighbour lists)
// summed over the ranks and written to statistics.csv.

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/statistics.h>
#include <vofdem/particles/grain_geometry.h>
#include <vofdem/particles/particle_system.h>

#include "dem_solver_inline.h"
#include "dem_solver_tools.h"
#include <algorithm>

namespace vofdem
{
  using namespace dealii;
  using namespace DEM::internal;
  using DEM::Vector3;

  template <int dim>
  void
  DEMSolver<dim>::add_statistics(Statistics &)
  {
    // The columns come with the particle system's (fill_statistics, report_statistics).
  }



  template <int dim>
  void
  DEMSolver<dim>::fill_statistics(GridSums &sums)
  {
    AssertThrow(n_local == particles.handler().n_locally_owned_particles(),
                ExcMessage("The DEM's arrays of the grains are out of date at the statistics."));
    // The particle system's sets: kinetic energy and location, with its formula (the same
    // bits as its loop over the handler).
    const double rho_p = particles.particle_density();
    double      *set[1 + 3 + n_statistic_sets];
    for (unsigned int s = 0; s < 1 + dim + n_statistic_sets; ++s)
      {
        const bool one_term = s >= 1 + dim + 4; // contacts, sleeping, max_overlap, move
        sums.terms(s).resize(one_term ? 1 : n_local);
        set[s] = sums.terms(s).data();
      }
    // Then this solver's: rotational energy, the velocity components; one term each for
    // the contacts, the sleeping grains and the largest overlap (its `largest()`).
    const double rho   = material.density;
    double      *e_rot = set[1 + dim];
    for (unsigned int k = 0; k < n_local; ++k)
      {
        const double *props = properties_of[k];
        const double  d     = props[diameter];
        double        v2    = 0;
        for (unsigned int c = 0; c < dim; ++c)
          v2 += props[velocity + c] * props[velocity + c];
        const double mass   = grain::sphere_mass(rho_p, d);
        set[0][k]           = 0.5 * mass * v2;
        const Point<dim> &x = *location_of[k];
        for (unsigned int c = 0; c < dim; ++c)
          set[1 + c][k] = x[c];
        const Vector3 w = slot(props, omega);
        const double  I = grain::sphere_moment_of_inertia(grain::sphere_mass(rho, d), d);
        e_rot[k]        = 0.5 * I * (w * w);
        for (unsigned int c = 0; c < 3; ++c)
          set[1 + dim + 1 + c][k] = props[velocity + c];
      }
    set[1 + dim + 4][0] = static_cast<double>(n_contacts);
    set[1 + dim + 5][0] = static_cast<double>(n_asleep);
    set[1 + dim + 6][0] = max_overlap;
    // The next step's largest move on this rank (its drift as step() computes it), for
    // the next step's rebuild decision; 0 when it cannot be predicted.
    double move = 0;
    if (can_predict_move())
      for (unsigned int k = 0; k < n_local; ++k)
        {
          const double *props = properties_of[k];
          if (sleeping && props[quiet] >= sleep_time)
            continue;
          Vector3 v;
          move =
            std::max(move, (next_location(k, props, v) - position_at_rebuild[k]).norm_square());
        }
    set[1 + dim + 7][0] = move;

    // The ghosts' state of the next step, sent now: it travels while the statistics
    // are reduced, and the step then has one point where the ranks wait for each
    // other (this reduction) instead of two (it and the ghost exchange).
    if (can_predict_move() && !ghost_exchange_pending)
      begin_ghost_exchange(true);
  }



  template <int dim>
  void
  DEMSolver<dim>::report_statistics(Statistics &statistics, const GridSums &sums)
  {
    const unsigned int first    = 1 + dim;
    const auto         n_grains = particles.handler().n_global_particles();
    for (unsigned int c = 0; c < 3; ++c)
      statistics.add(std::string("mean_particle_velocity_") + "xyz"[c],
                     n_grains > 0 ? sums.value(first + 1 + c) / n_grains : 0.);
    // (integer sums below 2^53: the grid sum of one term per rank is exact)
    statistics.add_integer("contacts", static_cast<unsigned long long>(sums.value(first + 4)));
    statistics.add("particle_rotational_energy", sums.value(first));
    statistics.add("max_overlap", sums.largest(first + 6));
    statistics.add_integer("dem_list_rebuilds", n_rebuilds);
    statistics.add_integer("sleeping", static_cast<unsigned long long>(sums.value(first + 5)));
    // (every rank takes the same decision: the same global value, or none)
    if (can_predict_move())
      {
        predicted_move    = sums.largest(first + 7);
        predicted_overlap = sums.largest(first + 6);
        predicted_dt      = dt_step;
      }
    else
      predicted_move = -1;
  }



  template void
  DEMSolver<2>::add_statistics(Statistics &);
  template void
  DEMSolver<3>::add_statistics(Statistics &);
  template void
  DEMSolver<2>::fill_statistics(GridSums &);
  template void
  DEMSolver<3>::fill_statistics(GridSums &);
  template void
  DEMSolver<2>::report_statistics(Statistics &, const GridSums &);
  template void
  DEMSolver<3>::report_statistics(Statistics &, const GridSums &);
} // namespace vofdem
