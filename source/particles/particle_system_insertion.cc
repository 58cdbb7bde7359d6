// ParticleSystem<dim>: the insertion of grains (from a list, a file, a lattice, a region
// filled at random or poured), their diameters and initial properties.

#include <deal.II/base/mpi.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/particles/grain_geometry.h>
#include <vofdem/particles/particle_system.h>

#include "particle_system_section.h"
#include <random>
#include <sstream>

namespace vofdem
{
  using namespace dealii;
  using namespace ParticleSystemInternal;

  template <int dim>
  void
  ParticleSystem<dim>::insert_from_root(
    const std::vector<Point<dim>>                                                     &points,
    const std::function<void(Particles::ParticleAccessor<dim> &, const unsigned int)> &init)
  {
    // deal.II 9.4.1 hangs in insert_global_particles() when only some ranks
    // pass properties or ids, so only positions go through it (from rank 0,
    // which numbers them next_free + index) and each rank fills in the rest.
    const types::particle_index first = particle_handler.get_next_free_particle_index();
    particle_handler.insert_global_particles(points, global_bounding_boxes);
    for (auto &particle : particle_handler)
      if (particle.get_id() >= first)
        init(particle, particle.get_id() - first);
  }



  template <int dim>
  void
  ParticleSystem<dim>::initialize_inserted(Particles::ParticleAccessor<dim> &particle,
                                           const unsigned int                k)
  {
    auto props = particle.get_properties();
    // Every slot starts at 0 (deal.II does not initialise the property pool).
    std::fill(props.begin(), props.end(), 0.);
    // The velocity of a data file, else the prescribed velocity or the initial
    // one of grains that a physics (the DEM) moves.
    for (unsigned int d = 0; d < dim; ++d)
      props[velocity_index + d] = insertion_velocities.empty() ?
                                    velocity_function->value(particle.get_location(), d) :
                                    insertion_velocities[k * dim + d];
    props[diameter_index] = insertion_diameters.empty() ? diameter : insertion_diameters[k];
    if (material_index != numbers::invalid_unsigned_int)
      props[material_index] =
        insertion_materials.empty() ? insertion_material : insertion_materials[k];
  }



  template <int dim>
  double
  ParticleSystem<dim>::draw_diameter()
  {
    const double d = diameter, s = diameter_spread;
    if (diameter_distribution == "constant")
      return d;
    if (diameter_distribution == "uniform")
      return std::uniform_real_distribution<double>(d - s, d + s)(rng);
    // normal or lognormal with mean d and standard deviation s, truncated
    const double                        sigma2 = std::log(1 + s * s / (d * d));
    std::normal_distribution<double>    normal(d, s);
    std::lognormal_distribution<double> lognormal(std::log(d) - 0.5 * sigma2, std::sqrt(sigma2));
    for (;;)
      {
        const double x = diameter_distribution == "normal" ? normal(rng) : lognormal(rng);
        if (x >= d_smallest && x <= d_largest)
          return x;
      }
  }



  template <int dim>
  bool
  ParticleSystem<dim>::sphere_in_domain(const Point<dim> &p, const double r) const
  {
    for (unsigned int d = 0; d < dim; ++d)
      if (p[d] - r < domain_lower[d] || p[d] + r > domain_upper[d])
        return false;
    // The generators' cylinders are solid (the domain lies outside them).
    for (const auto &[id, c] : context.boundaries.cylinders)
      {
        Tensor<1, 3> q;
        for (unsigned int d = 0; d < dim; ++d)
          q[d] = p[d] - c.point_on_axis[d];
        const Tensor<1, 3> axis({c.axis[0], c.axis[1], c.axis[2]});
        q -= (q * axis) * axis;
        if (q.norm() < c.radius + r)
          return false;
      }
    return true;
  }



  template <int dim>
  unsigned long long
  ParticleSystem<dim>::fill_region(const unsigned long long                  n_wanted,
                                   const std::vector<std::array<double, 4>> &existing,
                                   const bool                                must_fit)
  {
    const std::string where   = where_particles + " / subsection Insertion";
    const double      r_max   = 0.5 * d_largest;
    const double      spacing = d_largest * (1 + 1e-6) / (1 - jitter);
    const double      reach   = jitter * 0.5 * spacing; // how far jitter moves a point

    // Bins of the existing grains near the box, for the overlap test.
    const double                bin = std::max(d_largest, spacing);
    std::array<unsigned int, 3> n_bins{{1, 1, 1}};
    for (unsigned int d = 0; d < dim; ++d)
      n_bins[d] = 1 + static_cast<unsigned int>((region_upper[d] - region_lower[d]) / bin);
    const auto bin_index = [&](const double *x) -> long {
      long index = 0;
      for (int d = dim - 1; d >= 0; --d)
        {
          const long b = static_cast<long>(std::floor((x[d] - region_lower[d]) / bin));
          if (b < 0 || b >= static_cast<long>(n_bins[d]))
            return -1;
          index = index * n_bins[d] + b;
        }
      return index;
    };
    std::vector<std::vector<std::array<double, 4>>> bins(std::size_t(n_bins[0]) * n_bins[1] *
                                                         n_bins[2]);
    const auto add_to_bins = [&](const std::array<double, 4> &g) {
      // A grain is entered in every bin its sphere (plus the largest new one) reaches.
      std::array<long, 3> lo{{0, 0, 0}}, hi{{0, 0, 0}};
      for (unsigned int d = 0; d < dim; ++d)
        {
          lo[d] = std::max<long>(0, std::floor((g[d] - g[3] - r_max - region_lower[d]) / bin));
          hi[d] = std::min<long>(n_bins[d] - 1,
                                 std::floor((g[d] + g[3] + r_max - region_lower[d]) / bin));
          if (lo[d] > hi[d])
            return;
        }
      for (long k = lo[2]; k <= hi[2]; ++k)
        for (long j = lo[1]; j <= hi[1]; ++j)
          for (long i = lo[0]; i <= hi[0]; ++i)
            bins[(std::size_t(k) * n_bins[1] + j) * n_bins[0] + i].push_back(g);
    };
    for (const auto &g : existing)
      add_to_bins(g);
    const auto free_at = [&](const Point<dim> &p, const double r) {
      double x[3] = {0, 0, 0};
      for (unsigned int d = 0; d < dim; ++d)
        x[d] = p[d];
      const long b = bin_index(x);
      if (b < 0)
        return false;
      for (const auto &g : bins[b])
        {
          double d2 = 0;
          for (unsigned int d = 0; d < dim; ++d)
            d2 += (g[d] - x[d]) * (g[d] - x[d]);
          if (d2 < (g[3] + r) * (g[3] + r) * (1 + 1e-9))
            return false;
        }
      return true;
    };

    // The lattice candidates inside the domain, bottom up (the last axis is vertical).
    std::array<unsigned int, 3> n_lattice{{1, 1, 1}};
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double room = region_upper[d] - region_lower[d] - 2 * (r_max + reach);
        check_input(room >= 0,
                    "The box of `" + where + "` is narrower than one grain (" +
                      std::to_string(d_largest) + " m with the jitter) along axis " +
                      std::to_string(d) + ": enlarge it.");
        n_lattice[d] = 1 + static_cast<unsigned int>(room / spacing);
      }
    std::vector<Point<dim>>                candidates;
    unsigned long long                     n_lattice_total = 0;
    std::uniform_real_distribution<double> uniform(-0.5, 0.5);
    for (unsigned int k = 0; k < n_lattice[dim - 1]; ++k)
      for (unsigned int j = 0; j < (dim == 3 ? n_lattice[1] : 1); ++j)
        for (unsigned int i = 0; i < n_lattice[0]; ++i)
          {
            const unsigned int index[3] = {i, dim == 3 ? j : k, k};
            Point<dim>         p;
            for (unsigned int d = 0; d < dim; ++d)
              p[d] = region_lower[d] + r_max + reach + index[d] * spacing;
            ++n_lattice_total;
            if (sphere_in_domain(p, r_max + reach))
              candidates.push_back(p);
          }
    check_input(!candidates.empty(),
                "The box of `" + where + "` has no room for a grain inside the domain: move it.");

    // How many: the count, or grains up to the volume fraction of the box inside the domain.
    double box_volume = 1;
    for (unsigned int d = 0; d < dim; ++d)
      box_volume *= region_upper[d] - region_lower[d];
    const double domain_volume = box_volume * double(candidates.size()) / double(n_lattice_total);
    std::vector<double> diameters;
    if (n_wanted > 0)
      for (unsigned long long n = 0; n < n_wanted; ++n)
        diameters.push_back(draw_diameter());
    else
      {
        const double target = region_fraction * domain_volume;
        double       volume = 0;
        while (volume < target)
          {
            const double d = draw_diameter();
            diameters.push_back(d);
            volume += grain::coupled_volume<dim>(d);
          }
      }

    std::vector<Point<dim>> points;
    if (placement == "lattice")
      {
        for (const auto &c : candidates)
          {
            if (points.size() == diameters.size())
              break;
            Point<dim> p = c;
            for (unsigned int d = 0; d < dim; ++d)
              p[d] += jitter * uniform(rng) * spacing;
            const double r = 0.5 * diameters[points.size()];
            if (!free_at(p, r))
              continue;
            points.push_back(p);
          }
      }
    else
      {
        // Random sequential addition in the box.
        std::uniform_real_distribution<double> unit(0., 1.);
        unsigned long long                     attempts     = 0;
        const unsigned long long               max_attempts = 1000 * diameters.size() + 10000;
        while (points.size() < diameters.size() && attempts < max_attempts)
          {
            ++attempts;
            const double r = 0.5 * diameters[points.size()];
            Point<dim>   p;
            for (unsigned int d = 0; d < dim; ++d)
              p[d] = region_lower[d] + r + unit(rng) * (region_upper[d] - region_lower[d] - 2 * r);
            if (!sphere_in_domain(p, r) || !free_at(p, r))
              continue;
            points.push_back(p);
            std::array<double, 4> g{{0, 0, 0, r}};
            for (unsigned int d = 0; d < dim; ++d)
              g[d] = p[d];
            add_to_bins(g);
          }
      }
    if (must_fit)
      {
        std::ostringstream message;
        message << "`" << where << "` asks for " << diameters.size() << " grains"
                << (n_wanted == 0 ? " (`Volume fraction` " + std::to_string(region_fraction) + ")" :
                                    std::string())
                << ", but the box holds only " << points.size()
                << " with `Placement = " << placement << "`"
                << (placement == "lattice" ? " and `Jitter` " + std::to_string(jitter) : "")
                << ": lower `Number of particles` or `Volume fraction`, or enlarge the box.";
        check_input(points.size() == diameters.size(), message.str());
      }
    diameters.resize(points.size());
    insertion_diameters = diameters;
    insertion_points    = points;
    return points.size();
  }



  template <int dim>
  unsigned long long
  ParticleSystem<dim>::pour()
  {
    if (!pouring() || context.time.time < next_pour * (1 - 1e-12))
      return 0;
    SectionTimer::Scope scope(context.timer, "particles: pouring");
    next_pour += pour_interval;
    // Grains poured by the next batch: those due by now, at the rate.
    const auto due = std::min<unsigned long long>(region_count,
                                                  static_cast<unsigned long long>(
                                                    std::ceil(pour_rate * next_pour - 1e-9)));
    if (due <= n_poured)
      return 0;
    // The grains already near the box, from every rank.
    std::vector<std::array<double, 4>> near;
    for (const auto &particle : particle_handler)
      {
        const Point<dim> x  = particle.get_location();
        const double     r  = 0.5 * particle.get_properties()[diameter_index];
        bool             in = true;
        for (unsigned int d = 0; d < dim; ++d)
          in =
            in && x[d] + r + d_largest > region_lower[d] && x[d] - r - d_largest < region_upper[d];
        if (in)
          {
            std::array<double, 4> g{{0, 0, 0, r}};
            for (unsigned int d = 0; d < dim; ++d)
              g[d] = x[d];
            near.push_back(g);
          }
      }
    std::vector<std::array<double, 4>> all;
    for (const auto &part : Utilities::MPI::all_gather(context.mpi_communicator, near))
      all.insert(all.end(), part.begin(), part.end());
    std::sort(all.begin(), all.end()); // the same order on every rank and rank count

    const unsigned long long n = fill_region(due - n_poured, all, false);
    if (Utilities::MPI::this_mpi_process(context.mpi_communicator) != 0)
      insertion_points.clear();
    const unsigned long long before = particle_handler.n_global_particles();
    velocity_function->set_time(context.time.time);
    insert_from_root(insertion_points,
                     [&](Particles::ParticleAccessor<dim> &particle, const unsigned int k) {
                       initialize_inserted(particle, k);
                     });
    check_input(particle_handler.n_global_particles() == before + n,
                "Pouring: some grains of the region box of `subsection Particles / subsection "
                "Insertion` fell outside the mesh; move the box inside.");
    expected_count += n;
    n_poured += n;
    insertion_points.clear();
    insertion_diameters.clear();
    return n;
  }



  template <int dim>
  void
  ParticleSystem<dim>::insert_initial_particles()
  {
    const unsigned long long n_wanted =
      Utilities::MPI::sum<unsigned long long>(insertion_points.size(), context.mpi_communicator);
    velocity_function->set_time(0);
    insert_from_root(insertion_points,
                     [&](Particles::ParticleAccessor<dim> &particle, const unsigned int k) {
                       initialize_inserted(particle, k);
                     });
    const unsigned long long n_inserted = particle_handler.n_global_particles();
    check_input(n_inserted == n_wanted,
                std::to_string(n_wanted - n_inserted) + " of the " + std::to_string(n_wanted) +
                  " insertion points of `subsection Particles / subsection Insertion` lie "
                  "outside the mesh; move them inside.");
    expected_count = n_inserted;
    insertion_points.clear();
    insertion_velocities.clear();
    insertion_diameters.clear();
    insertion_materials.clear();
  }



  template void
  ParticleSystem<2>::insert_from_root(
    const std::vector<Point<2>> &,
    const std::function<void(Particles::ParticleAccessor<2> &, const unsigned int)> &);
  template void
  ParticleSystem<3>::insert_from_root(
    const std::vector<Point<3>> &,
    const std::function<void(Particles::ParticleAccessor<3> &, const unsigned int)> &);
  template void
  ParticleSystem<2>::initialize_inserted(Particles::ParticleAccessor<2> &, const unsigned int);
  template void
  ParticleSystem<3>::initialize_inserted(Particles::ParticleAccessor<3> &, const unsigned int);
  template double
  ParticleSystem<2>::draw_diameter();
  template double
  ParticleSystem<3>::draw_diameter();
  template bool
  ParticleSystem<2>::sphere_in_domain(const Point<2> &, const double) const;
  template bool
  ParticleSystem<3>::sphere_in_domain(const Point<3> &, const double) const;
  template unsigned long long
  ParticleSystem<2>::fill_region(const unsigned long long,
                                 const std::vector<std::array<double, 4>> &,
                                 const bool);
  template unsigned long long
  ParticleSystem<3>::fill_region(const unsigned long long,
                                 const std::vector<std::array<double, 4>> &,
                                 const bool);
  template unsigned long long
  ParticleSystem<2>::pour();
  template unsigned long long
  ParticleSystem<3>::pour();
  template void
  ParticleSystem<2>::insert_initial_particles();
  template void
  ParticleSystem<3>::insert_initial_particles();
} // namespace vofdem
