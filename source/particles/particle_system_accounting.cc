// ParticleSystem<dim>: the loss accounting (grains leaving through a boundary, removed or
// reinserted, the global count checked) and the grains' statistics.

#include <deal.II/base/mpi.h>

#include <vofdem/core/fault_injection.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>
#include <vofdem/particles/grain_geometry.h>
#include <vofdem/particles/particle_system.h>

#include <limits>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    /** Outward normal of a boundary face, unnormalised, from its vertices. */
    template <int dim>
    Tensor<1, dim>
    face_normal(const typename Triangulation<dim>::face_iterator &face,
                const Point<dim>                                 &cell_center)
    {
      Tensor<1, dim> n;
      if constexpr (dim == 2)
        {
          const Tensor<1, dim> t = face->vertex(1) - face->vertex(0);
          n[0]                   = t[1];
          n[1]                   = -t[0];
        }
      else
        n = cross_product_3d(face->vertex(3) - face->vertex(0), face->vertex(2) - face->vertex(1));
      if ((face->center() - cell_center) * n < 0)
        n *= -1;
      return n / n.norm();
    }
  } // namespace



  template <int dim>
  void
  ParticleSystem<dim>::on_particle_lost(
    const typename Particles::ParticleIterator<dim>         &particle,
    const typename Triangulation<dim>::active_cell_iterator &cell)
  {
    // Outside which boundary face is it? Look at the last cell and, for
    // particles that left near a corner, the cells sharing a vertex with it.
    const Point<dim>   x        = particle->get_location();
    double             distance = 0;
    types::boundary_id crossed  = numbers::invalid_boundary_id;
    const auto         check    = [&](const typename Triangulation<dim>::active_cell_iterator &c) {
      for (const auto &face : c->face_iterators())
        if (face->at_boundary())
          {
            const double s = (x - face->center()) * face_normal<dim>(face, c->center());
            if (s > distance)
              {
                distance = s;
                crossed  = face->boundary_id();
              }
          }
    };
    check(cell);
    if (crossed == numbers::invalid_boundary_id)
      {
        const auto &vertex_to_cells = cache.get_vertex_to_cell_map();
        for (const unsigned int v : cell->vertex_indices())
          for (const auto &neighbor : vertex_to_cells[cell->vertex_index(v)])
            check(neighbor);
      }

    if (crossed != numbers::invalid_boundary_id)
      {
        if (boundary_types.at(crossed) == ParticleBoundary::outflow)
          {
            ++n_removed_now;
            return;
          }
        std::ostringstream message;
        message << "particle " << particle->get_id() << " at (" << x << ") crossed the "
                << (boundary_types.at(crossed) == ParticleBoundary::wall ? "wall" : "symmetry")
                << " boundary '" << context.boundaries.names.at(crossed) << "'";
        leaks.push_back(message.str());
        return;
      }

    // Inside the domain: deal.II lost it. Keep it for re-insertion.
    stray_positions.push_back(x);
    stray_ids.push_back(particle->get_id());
    const auto props = particle->get_properties();
    stray_properties.emplace_back(props.begin(), props.end());
  }



  template <int dim>
  void
  ParticleSystem<dim>::sort_and_account(const std::string &what)
  {
    SectionTimer::Scope      scope(context.timer, "particles: sort and account");
    const unsigned long long n_before = expected_count;

    // A non-finite position means the motion diverged; say so before deal.II
    // would silently lose the particle.
    types::particle_index first_bad = numbers::invalid_unsigned_int;
    unsigned int          n_bad     = 0;
    // Grains past a periodic side (`Particles = periodic`) come back at its partner: moved
    // here, before deal.II sorts them into cells (it would lose them outside the mesh).
    std::vector<const PeriodicPair *> wrap;
    for (const auto &pair : context.boundaries.periodic)
      if (boundary_types.at(pair.first) == ParticleBoundary::periodic)
        wrap.push_back(&pair);
    for (auto &particle : particle_handler)
      {
        if (!wrap.empty())
          {
            Point<dim> x     = particle.get_location();
            bool       moved = false;
            for (const PeriodicPair *pair : wrap)
              {
                const unsigned int a      = pair->direction;
                const double       length = pair->upper - pair->lower;
                if (x[a] >= pair->upper)
                  x[a] -= length * std::floor((x[a] - pair->lower) / length);
                else if (x[a] < pair->lower)
                  x[a] += length * std::ceil((pair->lower - x[a]) / length);
                else
                  continue;
                moved = true;
              }
            if (moved)
              particle.set_location(x);
          }
        // (tests of the run-time checks: VOFDEM_INJECT_NAN=particles:<step>)
        if (particle.get_id() == 0 && NanInjection::get().at("particles", context.time.step))
          {
            Point<dim> nan;
            nan[0] = std::numeric_limits<double>::quiet_NaN();
            particle.set_location(nan);
          }
        const Point<dim> &x      = particle.get_location();
        bool              finite = true;
        for (unsigned int d = 0; d < dim; ++d)
          finite = finite && std::isfinite(x[d]);
        if (!finite)
          {
            first_bad = std::min(first_bad, particle.get_id());
            ++n_bad;
          }
      }
    n_bad = Utilities::MPI::sum(n_bad, context.mpi_communicator);
    if (n_bad > 0)
      {
        first_bad = Utilities::MPI::min(first_bad, context.mpi_communicator);
        std::ostringstream message;
        message << "The run diverged at step " << context.time.step << " (t = " << context.time.time
                << " s): " << n_bad << " particle(s) have a non-finite position after " << what
                << " (first: particle " << first_bad << "). The last good checkpoint, if any, is "
                << "kept in '" << context.output_directory << "'.";
        throw RunError(message.str());
      }

    particle_handler.sort_particles_into_subdomains_and_cells();
    check_count(what, n_before);
  }



  template <int dim>
  void
  ParticleSystem<dim>::check_count(const std::string &what, const unsigned long long n_before)
  {
    const MPI_Comm comm = context.mpi_communicator;

    const unsigned int n_leaks = Utilities::MPI::sum<unsigned int>(leaks.size(), comm);
    if (n_leaks > 0)
      {
        std::ostringstream message;
        message << "At step " << context.time.step << " (t = " << context.time.time << " s), "
                << n_leaks << " particle(s) left the domain through boundaries that do not "
                << "remove particles during " << what
                << (leaks.empty() ? "" : "; first: " + leaks[0])
                << ". Set `Particles = outflow` on that boundary, or fix the motion.";
        throw RunError(message.str());
      }

    const unsigned long long n_stray =
      Utilities::MPI::sum<unsigned long long>(stray_positions.size(), comm);
    if (n_stray > 0)
      {
        // Rare: gather the strays on rank 0 and insert them from there with
        // their ids and properties.
        auto gather = [comm](const auto &local) {
          auto all    = Utilities::MPI::gather(comm, local, 0);
          auto joined = local;
          joined.clear();
          for (const auto &part : all)
            joined.insert(joined.end(), part.begin(), part.end());
          return Utilities::MPI::broadcast(comm, joined, 0);
        };
        auto       positions = gather(stray_positions);
        const auto ids       = gather(stray_ids);
        const auto props     = gather(stray_properties);
        if (Utilities::MPI::this_mpi_process(comm) != 0)
          positions.clear();
        insert_from_root(positions,
                         [&](Particles::ParticleAccessor<dim> &particle, const unsigned int k) {
                           particle.set_id(ids[k]);
                           particle.set_properties(props[k]);
                         });
        n_reinserted += n_stray;
        stray_positions.clear();
        stray_properties.clear();
        stray_ids.clear();
      }

    const unsigned long long removed = Utilities::MPI::sum(n_removed_now, comm);
    n_removed_total += removed;
    n_removed_now                  = 0;
    expected_count                 = n_before - removed;
    const unsigned long long n_now = particle_handler.n_global_particles();
    if (n_now != expected_count)
      {
        std::ostringstream message;
        message << "At step " << context.time.step << " (t = " << context.time.time << " s), "
                << (expected_count > n_now ? expected_count - n_now : n_now - expected_count)
                << " particle(s) were " << (expected_count > n_now ? "lost" : "created")
                << " during " << what << " (expected " << expected_count << ", found " << n_now
                << "); none left through an outflow boundary. This is a bug: please report "
                   "the scene.";
        throw RunError(message.str());
      }
  }



  template <int dim>
  void
  ParticleSystem<dim>::add_statistics(Statistics &statistics)
  {
    const MPI_Comm       comm   = context.mpi_communicator;
    std::vector<double> &energy = statistic_sums.terms(0);
    std::vector<double> *centre[3];
    for (unsigned int c = 0; c < dim; ++c)
      centre[c] = &statistic_sums.terms(1 + c);
    if (statistics_fill)
      statistics_fill(statistic_sums); // (it sizes the sets: no zeros written first)
    else
      {
        energy.clear(); // (keeps the memory: no allocation from step to step)
        for (unsigned int c = 0; c < dim; ++c)
          centre[c]->clear();
        for (const auto &particle : particle_handler)
          {
            const auto   props = particle.get_properties();
            const double d     = props[diameter_index];
            double       v2    = 0;
            for (unsigned int c = 0; c < dim; ++c)
              v2 += props[velocity_index + c] * props[velocity_index + c];
            const double mass = grain::sphere_mass(density, d);
            energy.push_back(0.5 * mass * v2);
            const Point<dim> &x = particle.get_location();
            for (unsigned int c = 0; c < dim; ++c)
              centre[c]->push_back(x[c]);
          }
      }
    statistic_sums.reduce(comm);
    const unsigned long long n = particle_handler.n_global_particles();
    statistics.add_integer("particles", n);
    statistics.add_integer("particles_removed", n_removed_total);
    statistics.add_integer("particles_reinserted", n_reinserted);
    statistics.add("particle_kinetic_energy", statistic_sums.value(0));
    const char *axis = "xyz";
    for (unsigned int c = 0; c < dim; ++c)
      statistics.add(std::string("particle_centroid_") + axis[c],
                     n > 0 ? statistic_sums.value(1 + c) / n : 0.);
    if (statistics_report)
      statistics_report(statistics, statistic_sums);
  }



  template void
  ParticleSystem<2>::on_particle_lost(const Particles::ParticleIterator<2> &,
                                      const Triangulation<2>::active_cell_iterator &);
  template void
  ParticleSystem<3>::on_particle_lost(const Particles::ParticleIterator<3> &,
                                      const Triangulation<3>::active_cell_iterator &);
  template void
  ParticleSystem<2>::sort_and_account(const std::string &);
  template void
  ParticleSystem<3>::sort_and_account(const std::string &);
  template void
  ParticleSystem<2>::check_count(const std::string &, const unsigned long long);
  template void
  ParticleSystem<3>::check_count(const std::string &, const unsigned long long);
  template void
  ParticleSystem<2>::add_statistics(Statistics &);
  template void
  ParticleSystem<3>::add_statistics(Statistics &);
} // namespace vofdem
