// DEMSolver<dim>: the neighbour search (bins, the Verlet half-lists of grain pairs and wall
// contacts, their rebuild with the contact histories) and the contacts per cell.

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/particles/grain_geometry.h>
#include <vofdem/particles/particle_system.h>

#include <boost/archive/text_iarchive.hpp>
#include <boost/serialization/unordered_map.hpp>

#include "dem_solver_tools.h"
#include <algorithm>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

namespace vofdem
{
  using namespace dealii;
  using namespace DEM::internal;
  using DEM::Vector3;

  template <int dim>
  void
  DEMSolver<dim>::rebuild()
  {
    SectionTimer::Scope scope(context.timer, "dem: neighbour lists");
    auto               &handler = particles.handler();
    cancel_ghost_exchange(); // (the ghosts come from the ParticleHandler now)

    // Keep the tangential histories by grain ids across the rebuild.
    // (The ids were stored at the last rebuild: after a mesh change the old
    // particle iterators are no longer valid.)
    Histories old;
    if (!restored_state.empty())
      {
        std::istringstream            in(restored_state);
        boost::archive::text_iarchive archive(in);
        archive >> old;
        restored_state.clear();
      }
    {
      SectionTimer::Scope scope(context.timer, "dem: lists: histories");
      collect_histories(pairs, wall_contacts, old);
    }

    particles.sort_and_account("DEM motion");
    {
      SectionTimer::Scope scope(context.timer, "dem: lists: ghost grains");
      handler.exchange_ghost_particles(true);
    }

    grains.clear();
    for (auto it = handler.begin(); it != handler.end(); ++it)
      grains.push_back(it);
    n_local = grains.size();

    // Grains that moved to another rank take their contact histories along:
    // send the histories of every grain that left to the neighbouring ranks.
    if (Utilities::MPI::n_mpi_processes(context.mpi_communicator) > 1)
      {
        SectionTimer::Scope                scope(context.timer, "dem: lists: hand-over");
        std::vector<types::particle_index> now(n_local);
        for (unsigned int k = 0; k < n_local; ++k)
          now[k] = grains[k]->get_id();
        std::sort(now.begin(), now.end());
        // the grains that were local at the last rebuild and are not now (few: those
        // that crossed a partition boundary)
        std::vector<types::particle_index> gone;
        std::set_difference(local_ids.begin(),
                            local_ids.end(),
                            now.begin(),
                            now.end(),
                            std::back_inserter(gone));
        const auto left = [&](const types::particle_index id) {
          return std::binary_search(gone.begin(), gone.end(), id);
        };
        Histories leaving;
        if (!gone.empty())
          {
            for (const auto &[key, h] : old.grains)
              if (left(key & 0xffffffffu) || left(key >> 32))
                leaving.grains.emplace(key, h);
            for (const auto &[key, h] : old.walls)
              if (left(key / 64))
                leaving.walls.emplace(key, h);
          }
        // After a step only neighbours can receive grains; after a repartition
        // any rank can.
        std::map<unsigned int, Histories> outgoing;
        const unsigned int me = Utilities::MPI::this_mpi_process(context.mpi_communicator);
        if (hand_over_to_all)
          {
            for (unsigned int rank = 0;
                 rank < Utilities::MPI::n_mpi_processes(context.mpi_communicator);
                 ++rank)
              if (rank != me)
                outgoing[rank] = leaving;
          }
        else
          for (const auto rank : context.triangulation.ghost_owners())
            outgoing[rank] = leaving;
        hand_over_to_all = false;
        for (const auto &[rank, received] :
             Utilities::MPI::some_to_some(context.mpi_communicator, outgoing))
          {
            // A pair seen by both ranks keeps this rank's own copy.
            old.grains.insert(received.grains.begin(), received.grains.end());
            old.walls.insert(received.walls.begin(), received.walls.end());
          }
        local_ids = std::move(now);
      }
    for (auto it = handler.begin_ghost(); it != handler.end_ghost(); ++it)
      grains.push_back(it);
    // Where each grain's properties and location are in deal.II's property pool,
    // valid until the pool next changes (particles added, removed or sorted, which
    // happens only in a rebuild or a mesh change, both of which come back here):
    // the loops of a step then do not walk the particle iterators.
    properties_of.resize(grains.size());
    location_of.resize(grains.size());
    for (unsigned int k = 0; k < grains.size(); ++k)
      {
        properties_of[k] = grains[k]->get_properties().data();
        // (ParticleAccessor::set_location() of deal.II 9.4 writes this same Point)
        location_of[k] = const_cast<Point<dim> *>(&grains[k]->get_location());
      }

    // Radius, mass and material of every grain the rank sees: constant until the next rebuild.
    double d_max = 0;
    {
      const double rho = material.density;
      r_.resize(grains.size());
      m_.resize(grains.size());
      mat_.resize(grains.size());
      for (unsigned int k = 0; k < grains.size(); ++k)
        {
          const double *props = properties_of[k];
          r_[k]               = 0.5 * props[diameter];
          m_[k]               = grain::sphere_mass(rho, 2 * r_[k]);
          mat_[k]             = static_cast<unsigned int>(props[material_slot]);
          d_max               = std::max(d_max, props[diameter]);
        }
    }
    d_max = Utilities::MPI::max(d_max, context.mpi_communicator);

    position_at_rebuild.resize(n_local);
    for (unsigned int k = 0; k < n_local; ++k)
      position_at_rebuild[k] = to3<dim>(*location_of[k]);

    // Bins of d_max + skin over the grains this rank sees.
    const double bin = d_max + skin;
    Vector3      lo, hi;
    for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = std::numeric_limits<double>::max();
        hi[d] = -lo[d];
      }
    std::vector<Vector3>               x(grains.size());
    std::vector<types::particle_index> id(grains.size());
    for (unsigned int k = 0; k < grains.size(); ++k)
      {
        id[k] = grains[k]->get_id();
        x[k]  = to3<dim>(*location_of[k]);
        for (unsigned int d = 0; d < 3; ++d)
          {
            lo[d] = std::min(lo[d], x[k][d]);
            hi[d] = std::max(hi[d], x[k][d]);
          }
      }
    std::array<unsigned int, 3> n_bins{{1, 1, 1}};
    if (!grains.empty())
      for (unsigned int d = 0; d < 3; ++d)
        n_bins[d] = 1 + static_cast<unsigned int>((hi[d] - lo[d]) / bin);
    // Periodic axes (`Particles = periodic`): the bins span the period exactly, at least
    // three of them (each at least `bin` wide), and the neighbours of the first and the last
    // bin are across the period, with j at its image x_j -/+ the period.
    std::array<bool, 3> periodic{{false, false, false}};
    for (auto &shift : periodic_shift)
      shift = Vector3();
    for (const auto &pair : context.boundaries.periodic)
      if (particles.boundary_conditions().at(pair.first) == ParticleBoundary::periodic)
        {
          const unsigned int a      = pair.direction;
          const double       length = pair.upper - pair.lower;
          check_input(length >= 3 * bin,
                      "The period along axis " + std::to_string(a) + " (" + std::to_string(length) +
                        " m) is shorter than three times the largest "
                        "grain plus the `Skin` of `subsection DEM`: make the periodic box longer.");
          periodic[a] = true;
          lo[a]       = pair.lower;
          hi[a]       = pair.upper;
          n_bins[a]   = static_cast<unsigned int>(length / bin);
          for (unsigned int image = 0; image < 27; ++image)
            {
              const int k = static_cast<int>(a == 0 ? image % 3 :
                                             a == 1 ? (image / 3) % 3 :
                                                      image / 9) -
                            1;
              periodic_shift[image][a] = k * length;
            }
        }
    const auto bin_of = [&](const Vector3 &p, const unsigned int d) {
      return std::min(n_bins[d] - 1, static_cast<unsigned int>((p[d] - lo[d]) / bin));
    };
    const std::size_t         n_total_bins = std::size_t(n_bins[0]) * n_bins[1] * n_bins[2];
    std::vector<unsigned int> start(n_total_bins + 1, 0), members(grains.size());
    std::vector<unsigned int> bin_index(grains.size());
    for (unsigned int k = 0; k < grains.size(); ++k)
      {
        bin_index[k] =
          (bin_of(x[k], 2) * n_bins[1] + bin_of(x[k], 1)) * n_bins[0] + bin_of(x[k], 0);
        ++start[bin_index[k] + 1];
      }
    for (std::size_t b = 0; b < n_total_bins; ++b)
      start[b + 1] += start[b];
    {
      std::vector<unsigned int> fill(start.begin(), start.end() - 1);
      for (unsigned int k = 0; k < grains.size(); ++k)
        members[fill[bin_index[k]]++] = k;
    }

    {
      // (a block: the ghost setup below is timed on its own)
      SectionTimer::Scope scope(context.timer, "dem: lists: pair search");
      pairs.clear();
      // The neighbour bins of a bin along each axis, with the image of their grains (-1, 0,
      // +1 periods); across a periodic axis's ends they wrap.
      struct Neighbour
      {
        unsigned int bin, image;
      };
      std::array<std::array<Neighbour, 3>, 3> around;
      std::array<unsigned int, 3>             n_around;
      const auto                              neighbours = [&](const unsigned int d, const int b) {
        n_around[d] = 0;
        for (int k = b - 1; k <= b + 1; ++k)
          {
            const int n = static_cast<int>(n_bins[d]);
            if (k >= 0 && k < n)
              around[d][n_around[d]++] = {static_cast<unsigned int>(k), 1};
            else if (periodic[d])
              around[d][n_around[d]++] = {static_cast<unsigned int>((k + n) % n), k < 0 ? 0u : 2u};
          }
      };
      // The grains of bin b (image `image` of them) that may touch grain i: pairs.
      // (x_i: grain i moved by minus the shift of the image, or x[i] itself)
      const auto scan = [&](const unsigned int i,
                            const Vector3     &x_i,
                            const std::size_t  b,
                            const unsigned int image) __attribute__((always_inline))
      {
        const double r_i = r_[i];
        for (unsigned int m = start[b]; m < start[b + 1]; ++m)
          {
            const unsigned int j     = members[m];
            const bool         local = j < n_local;
            if (j == i || (local && j < i))
              continue;
            const double reach = r_i + r_[j] + skin;
            if ((x[j] - x_i).norm_square() > reach * reach)
              continue;
            const auto a = id[i], c = id[j];
            Pair       p{i, j, a, c, local, static_cast<std::uint8_t>(image), Vector3()};
            const auto h = old.grains.find(pair_key(a, c));
            if (h != old.grains.end())
              p.history = a < c ? as_vector(h->second) : -as_vector(h->second);
            pairs.push_back(p);
          }
      };
      if (!periodic[0] && !periodic[1] && !periodic[2])
        for (unsigned int i = 0; i < n_local; ++i)
          {
            const int bx = bin_of(x[i], 0), by = bin_of(x[i], 1), bz = bin_of(x[i], 2);
            for (int kz = std::max(0, bz - 1); kz <= std::min<int>(n_bins[2] - 1, bz + 1); ++kz)
              for (int ky = std::max(0, by - 1); ky <= std::min<int>(n_bins[1] - 1, by + 1); ++ky)
                for (int kx = std::max(0, bx - 1); kx <= std::min<int>(n_bins[0] - 1, bx + 1); ++kx)
                  scan(i, x[i], (std::size_t(kz) * n_bins[1] + ky) * n_bins[0] + kx, 13);
          }
      else
        for (unsigned int i = 0; i < n_local; ++i)
          {
            for (unsigned int d = 0; d < 3; ++d)
              neighbours(d, bin_of(x[i], d));
            for (unsigned int nz = 0; nz < n_around[2]; ++nz)
              for (unsigned int ny = 0; ny < n_around[1]; ++ny)
                for (unsigned int nx = 0; nx < n_around[0]; ++nx)
                  {
                    const Neighbour   &kx = around[0][nx], &ky = around[1][ny], &kz = around[2][nz];
                    const unsigned int image = 9 * kz.image + 3 * ky.image + kx.image;
                    scan(i,
                         image == 13 ? x[i] : Vector3(x[i] - periodic_shift[image]),
                         (std::size_t(kz.bin) * n_bins[1] + ky.bin) * n_bins[0] + kx.bin,
                         image);
                  }
          }

      periodic_pairs = std::any_of(pairs.begin(), pairs.end(), [](const Pair &p) {
        return p.image != 13;
      });
      wall_contacts.clear();
      for (unsigned int i = 0; i < n_local; ++i)
        {
          const double r_i = r_[i];
          for (unsigned int w = 0; w < walls.size(); ++w)
            if (walls[w].reach(x[i]) < r_i + skin)
              {
                WallContact c{i, w, id[i], Vector3()};
                const auto  h = old.walls.find(std::uint64_t(c.id) * 64 + w);
                if (h != old.walls.end())
                  c.history = as_vector(h->second);
                wall_contacts.push_back(c);
              }
        }
      // The pairs of two local grains first (in their order): their forces are computed
      // while the ghosts' state of the step is in transit.
      n_local_pairs = std::stable_partition(pairs.begin(),
                                            pairs.end(),
                                            [](const Pair &p) {
                                              return p.j_local;
                                            }) -
                      pairs.begin();
    }
    // (after the pair list: only the ghosts in a pair need their state each step)
    SectionTimer::Scope ghost_scope(context.timer, "dem: lists: ghost setup");
    setup_ghost_exchange();
    needs_rebuild = false;
    ++n_rebuilds;
  }



  template <int dim>
  void
  DEMSolver<dim>::count_contacts_per_cell(std::vector<unsigned int> &work) const
  {
    // The work of a grain grows with its contacts (a grain of a bed has about six,
    // a falling one none): at the present positions, each contact this rank computes
    // counts 2, split between its grains: a pair of two local grains 1 to each, a
    // pair with a ghost (computed on both ranks) and a wall contact 2 to the local
    // grain. Nothing if the lists are not of the present grains.
    work.assign(context.triangulation.n_active_cells(), 0);
    if (needs_rebuild)
      return;
    std::vector<unsigned int> cell_of(n_local);
    for (unsigned int k = 0; k < n_local; ++k)
      cell_of[k] = grains[k]->get_surrounding_cell()->active_cell_index();
    // positions of now: the pool's for the local grains, the last ghost update's for
    // the ghosts (every ghost in a pair has one)
    const auto position = [this](const unsigned int k) {
      if (k < n_local)
        return to3<dim>(*location_of[k]);
      const double *g = &ghost_state[ghost_values * (k - n_local)];
      return Vector3({g[0], g[1], g[2]});
    };
    for (const auto &p : pairs)
      {
        const double reach = r_[p.i] + r_[p.j];
        if ((position(p.j) - position(p.i)).norm_square() >= reach * reach)
          continue;
        ++work[cell_of[p.i]];
        ++work[p.j_local ? cell_of[p.j] : cell_of[p.i]];
      }
    DEM::Vector3 inward;
    for (const auto &c : wall_contacts)
      if (walls[c.wall].distance(position(c.grain), inward) < r_[c.grain])
        work[cell_of[c.grain]] += 2;
  }



  template void
  DEMSolver<2>::rebuild();
  template void
  DEMSolver<3>::rebuild();
  template void
  DEMSolver<2>::count_contacts_per_cell(std::vector<unsigned int> &) const;
  template void
  DEMSolver<3>::count_contacts_per_cell(std::vector<unsigned int> &) const;
} // namespace vofdem
