// DEMSolver<dim>: the contact forces and torques of the listed grain pairs and wall
// contacts, for the contact law of `subsection DEM`.

#include <vofdem/core/section_timer.h>
#include <vofdem/particles/particle_system.h>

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
  DEMSolver<dim>::compute_forces()
  {
    SectionTimer::Scope scope(context.timer, "dem: forces");
    if (law == "hertz")
      periodic_pairs ? compute_forces_with<DEM::HertzMindlin, true>() :
                       compute_forces_with<DEM::HertzMindlin, false>();
    else
      periodic_pairs ? compute_forces_with<DEM::LinearSpringDashpot, true>() :
                       compute_forces_with<DEM::LinearSpringDashpot, false>();
  }



  template <int dim>
  template <typename Law, bool periodic>
  void
  DEMSolver<dim>::compute_forces_with()
  {
    const double       dt = dt_step;
    const unsigned int n  = grains.size();
    n_contacts            = 0;
    max_overlap           = 0;

    // Gather the state into contiguous arrays once (the pair loop below then
    // touches no particle iterator, map or virtual function).
    // (radius, mass and material: constant between rebuilds, set by rebuild())
    x_.resize(n);
    v_.resize(n);
    w_.resize(n);
    f_.resize(n_local);
    t_.resize(n_local);
    asleep_.resize(n);
    wake_.resize(n_local);
    for (unsigned int k = 0; k < n_local; ++k)
      {
        const double *props = properties_of[k];
        x_[k]               = to3<dim>(*location_of[k]);
        v_[k]               = slot(props, velocity);
        w_[k]               = slot(props, omega);
        asleep_[k]          = sleeping && props[quiet] >= sleep_time;
        // gravity, and the force of the fluid when the coupling set one
        f_[k] = m_[k] * gravity;
        if (fluid_force != numbers::invalid_unsigned_int)
          f_[k] += slot(props, fluid_force);
        // `Fluid forces in sub-steps = updated`: the drag at the velocity of now
        // (gamma is 0 with `held`, whose drag is in fluid_force).
        if (drag_coefficient != numbers::invalid_unsigned_int && props[drag_coefficient] > 0)
          f_[k] += props[drag_coefficient] * (slot(props, drag_velocity) - v_[k]);
        // `Settle damping`: a drag towards rest, in the settle stage only
        if (settle_damping > 0)
          f_[k] -= (m_[k] * settle_damping) * v_[k];
        t_[k] = Vector3();
      }
    // the ghosts in a pair (no other ghost is read below): their state of this
    // step from the ghost exchange
    const auto gather_ghosts = [&]() {
      for (const auto &slots : receive_slots)
        for (const unsigned int k : slots)
          {
            const double *g = &ghost_state[ghost_values * (k - n_local)];
            x_[k]           = Vector3({g[0], g[1], g[2]});
            v_[k]           = Vector3({g[3], g[4], g[5]});
            w_[k]           = Vector3({g[6], g[7], g[8]});
            asleep_[k]      = sleeping && g[9] >= sleep_time;
          }
    };
    std::fill(wake_.begin(), wake_.end(), 0);

    // Laws whose coefficients depend on R* and m* only are evaluated once per
    // distinct pair of sizes (once in all for one grain size), not per contact.
    double                   cached_r = -1, cached_m = -1;
    const DEM::MaterialPair *cached_pair = nullptr;
    DEM::Coefficients        cached;
    const auto               coefficients = [&](const DEM::MaterialPair &mp,
                                  const double             r_eff,
                                  const double             m_eff,
                                  const double             overlap) {
      if constexpr (Law::constant_coefficients)
        {
          if (r_eff != cached_r || m_eff != cached_m || &mp != cached_pair)
            {
              cached      = Law::coefficients(mp, r_eff, m_eff, overlap);
              cached_r    = r_eff;
              cached_m    = m_eff;
              cached_pair = &mp;
            }
          return cached;
        }
      else
        return Law::coefficients(mp, r_eff, m_eff, overlap);
    };

    // The pairs of two local grains while the ghosts' state travels, then the rest.
    for (unsigned int phase = 0; phase < 2; ++phase)
      {
        if (phase == 1)
          {
            SectionTimer::Scope scope(context.timer, "dem: ghost update");
            end_ghost_exchange();
            gather_ghosts();
          }
        const std::size_t first = phase == 0 ? 0 : n_local_pairs;
        const std::size_t last  = phase == 0 ? n_local_pairs : pairs.size();
        for (std::size_t q = first; q < last; ++q)
          {
            Pair              &p = pairs[q];
            const unsigned int i = p.i, j = p.j;
            if (asleep_[i] & asleep_[j])
              {
                // Two sleeping grains: the contact stays as it was (history kept),
                // and still counts.
                const double reach = r_[i] + r_[j];
                if constexpr (periodic)
                  {
                    if ((x_[j] + periodic_shift[p.image] - x_[i]).norm_square() < reach * reach &&
                        (p.j_local || p.id_i < p.id_j))
                      ++n_contacts;
                  }
                else if ((x_[j] - x_[i]).norm_square() < reach * reach &&
                         (p.j_local || p.id_i < p.id_j))
                  ++n_contacts;
                continue;
              }
            // (j at its periodic image if the lists have pairs across a periodic boundary:
            // a run-time or `?:` choice, or a helper function, between the two here made
            // GCC 12 spill x_i and reload it as one 16-byte vector, a store-forwarding stall
            // per pair, dem: forces 15-30 % slower on dem-settle; `if constexpr` keeps the
            // plain loop as it was)
            Vector3 d = x_[j] - x_[i];
            if constexpr (periodic)
              d += periodic_shift[p.image];
            const double reach = r_[i] + r_[j];
            const double d2    = d.norm_square();
            if (d2 >= reach * reach)
              {
                // Not touching (most list entries): no square root, and the
                // history only written when there is one to clear.
                if (p.history[0] != 0 || p.history[1] != 0 || p.history[2] != 0)
                  p.history = Vector3();
                continue;
              }
            const double  distance = std::sqrt(d2);
            const double  overlap  = reach - distance;
            const Vector3 n        = d / distance;
            const double  arm_i = r_[i] - 0.5 * overlap, arm_j = r_[j] - 0.5 * overlap;
            const Vector3 u = v_[i] - v_[j] + cross_product_3d(arm_i * w_[i] + arm_j * w_[j], n);
            const double  r_eff         = r_[i] * r_[j] / (r_[i] + r_[j]);
            const double  m_eff         = m_[i] * m_[j] / (m_[i] + m_[j]);
            const DEM::MaterialPair &mp = pairs_table[mat_[i] * n_materials + mat_[j]];
            const DEM::ContactForce  c = DEM::contact_force(coefficients(mp, r_eff, m_eff, overlap),
                                                           mp,
                                                           r_eff,
                                                           n,
                                                           overlap,
                                                           u,
                                                           w_[i] - w_[j],
                                                           p.history,
                                                           dt,
                                                           arm_i,
                                                           arm_j);
            f_[i] += c.force_on_i;
            t_[i] += c.torque_on_i;
            if (p.j_local)
              {
                f_[j] -= c.force_on_i;
                t_[j] += c.torque_on_j;
              }
            // An awake grain that moves wakes the sleeping grain it touches (on
            // the sleeper's rank, which computes the same pair).
            if (asleep_[i] && !asleep_[j] && v_[j].norm_square() > sleep_velocity * sleep_velocity)
              wake_[i] = 1;
            if (asleep_[j] && p.j_local && !asleep_[i] &&
                v_[i].norm_square() > sleep_velocity * sleep_velocity)
              wake_[j] = 1;
            // A pair across ranks is computed on both: count it on one.
            if (p.j_local || p.id_i < p.id_j)
              ++n_contacts;
            max_overlap = std::max(max_overlap, overlap);
          }
      }

    // An edge of a bounded plane (the rim of a pit) touches a grain once: not when the
    // grain touches a face of the same boundary (the face is nearer), nor a second time
    // from the patch on its other side (both give the same nearest point). The contacts
    // of a grain are consecutive.
    const auto edge_is_shadowed = [&](const std::size_t k, const Vector3 &nearest) {
      const WallContact &c     = wall_contacts[k];
      std::size_t        first = k;
      while (first > 0 && wall_contacts[first - 1].grain == c.grain)
        --first;
      for (std::size_t l = first; l < wall_contacts.size() && wall_contacts[l].grain == c.grain;
           ++l)
        if (const Wall &w = walls[wall_contacts[l].wall];
            l != k && w.bounded && w.boundary == walls[c.wall].boundary)
          {
            Vector3      n;
            bool         edge;
            const double dist = w.distance(x_[c.grain], n, edge);
            // a face of the boundary, or the same edge seen from an earlier rectangle
            if (dist < r_[c.grain] &&
                (!edge ||
                 (l < k && (x_[c.grain] - dist * n - nearest).norm() < 1e-9 * r_[c.grain])))
              return true;
          }
      return false;
    };
    for (std::size_t k = 0; k < wall_contacts.size(); ++k)
      {
        WallContact       &c = wall_contacts[k];
        const unsigned int i = c.grain;
        if (asleep_[i])
          continue;
        const Wall  &wall = walls[c.wall];
        Vector3      inward;
        bool         edge;
        const double distance = wall.distance(x_[i], inward, edge);
        const double overlap  = r_[i] - distance;
        if (overlap <= 0 || (edge && edge_is_shadowed(k, x_[i] - distance * inward)))
          {
            c.history = Vector3();
            continue;
          }
        const Vector3            n   = -inward; // from the grain to the wall
        const double             arm = r_[i] - overlap;
        const Vector3            u   = v_[i] + cross_product_3d(arm * w_[i], n);
        const DEM::MaterialPair &wp = wall.friction ? wall_pairs[mat_[i]] : symmetry_pairs[mat_[i]];
        const DEM::ContactForce  f  = DEM::contact_force(coefficients(wp, r_[i], m_[i], overlap),
                                                       wp,
                                                       r_[i],
                                                       n,
                                                       overlap,
                                                       u,
                                                       w_[i],
                                                       c.history,
                                                       dt,
                                                       arm,
                                                       0.);
        f_[i] += f.force_on_i;
        t_[i] += f.torque_on_i;
        ++n_contacts;
        max_overlap = std::max(max_overlap, overlap);
      }

    for (unsigned int k = 0; k < n_local; ++k)
      {
        double *props = properties_of[k];
        for (unsigned int c = 0; c < 3; ++c)
          {
            props[force + c]  = f_[k][c];
            props[torque + c] = t_[k][c];
          }
      }
  }



  template void
  DEMSolver<2>::compute_forces();
  template void
  DEMSolver<3>::compute_forces();
} // namespace vofdem
