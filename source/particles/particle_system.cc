// The particle skeleton: insertion, prescribed motion, transfer, loss accounting, output.
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping.h>

#include <deal.II/grid/filtered_iterator.h>
#include <deal.II/grid/grid_tools.h>

#include <deal.II/particles/data_out.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>
#include <vofdem/particles/particle_system.h>

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <fstream>
#include <random>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  namespace
  {
    const std::string where_particles = "subsection Particles";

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
  ParticleSystem<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Particles");
    prm.declare_entry("Enabled", "false", Patterns::Bool(), "Does the scene have particles?");
    prm.declare_entry("Diameter",
                      "1e-3",
                      Patterns::Double(0.),
                      "Particle diameter (m); the mean of `Diameter distribution`.");
    prm.declare_entry("Diameter distribution",
                      "constant",
                      Patterns::Selection("constant|uniform|normal|lognormal"),
                      "Diameters of the grains that `Method = region` inserts: `uniform` in "
                      "Diameter +- `Diameter spread`; `normal` and `lognormal` with mean "
                      "`Diameter` and standard deviation `Diameter spread`, truncated to "
                      "Diameter +- 3 spread (and above Diameter / 10).");
    prm.declare_entry("Diameter spread",
                      "0",
                      Patterns::Double(0.),
                      "Half-width (uniform) or standard deviation (normal, lognormal) of the "
                      "diameters (m).");
    prm.declare_entry("Density", "2500", Patterns::Double(0.), "Particle density (kg/m^3).");
    prm.declare_entry("Motion",
                      "none",
                      Patterns::Selection("none|prescribed velocity"),
                      "`none`: particles stay. `prescribed velocity`: tracers moved "
                      "with `subsection Velocity` by the midpoint rule.");
    prm.declare_entry("Motion CFL",
                      "0.5",
                      Patterns::Double(0.),
                      "Largest fraction of the smallest cell a particle may cross "
                      "in one step; limits dt.");
    prm.enter_subsection("Velocity");
    declare_function(prm,
                     dim == 2 ? "0; 0" : "0; 0; 0",
                     "Prescribed particle velocity (m/s); with `Motion = none`, the initial "
                     "velocity of the inserted particles (the DEM's grains).");
    prm.leave_subsection();
    prm.enter_subsection("Insertion");
    prm.declare_entry("Method",
                      "none",
                      Patterns::Selection("none|list|lattice|file|region"),
                      "`list`: at `Positions`. `region`: grains that do not overlap each "
                      "other or the walls, filling the box between `Lower corner` and "
                      "`Upper corner` (clipped to the domain: the weir's cylinder is left "
                      "out) to `Number of particles` or `Volume fraction`, on a lattice "
                      "moved by `Jitter` or at random (`Placement`), at once or poured "
                      "(`Pouring rate`). `lattice`: the centres of a "
                      "`Number per direction` lattice filling the box between "
                      "`Lower corner` and `Upper corner`, moved by a random "
                      "`Jitter`. `file`: the `Atoms` (id type diameter density x y z) "
                      "and `Velocities` (id vx vy vz ...) of a LIGGGHTS data file, so "
                      "that both codes start from the same grains.");
    prm.declare_entry("File name",
                      "",
                      Patterns::Anything(),
                      "The LIGGGHTS data file of `Method = file`, relative to the working "
                      "directory.");
    prm.declare_entry("Positions",
                      "",
                      Patterns::Anything(),
                      "Points separated by ';', coordinates by ','.");
    const std::string zeros = dim == 2 ? "0, 0" : "0, 0, 0";
    const std::string ones  = dim == 2 ? "1, 1" : "1, 1, 1";
    prm.declare_entry("Lower corner", zeros, Patterns::Anything(), "Lattice or region box (m).");
    prm.declare_entry("Upper corner", ones, Patterns::Anything(), "Lattice or region box (m).");
    prm.declare_entry("Material",
                      "0",
                      Patterns::Integer(0),
                      "DEM material of the inserted grains (`list`, `lattice`, `region`); "
                      "`file` takes the atom type minus 1.");
    prm.declare_entry("Number of particles",
                      "0",
                      Patterns::Integer(0),
                      "`Method = region`: how many grains (0: as `Volume fraction` gives).");
    prm.declare_entry("Volume fraction",
                      "0",
                      Patterns::Double(0., 1.),
                      "`Method = region` with `Number of particles = 0`: grain volume over "
                      "the volume of the box inside the domain.");
    prm.declare_entry("Placement",
                      "lattice",
                      Patterns::Selection("lattice|random"),
                      "`Method = region`: `lattice` (cubic, spacing the largest diameter / "
                      "(1 - Jitter), filled from the bottom up) or `random` (random "
                      "sequential addition; up to a volume fraction of about 0.3).");
    prm.declare_entry("Pouring rate",
                      "0",
                      Patterns::Double(0.),
                      "`Method = region`: 0 inserts all grains at the start; > 0 pours them "
                      "(grains/s), a batch every `Pouring interval`, each grain where it "
                      "overlaps no grain already there (needs the DEM).");
    prm.declare_entry("Pouring interval",
                      "0.01",
                      Patterns::Double(0.),
                      "Time between two pouring batches (s).");
    prm.declare_entry("Number per direction",
                      ones,
                      Patterns::Anything(),
                      "Lattice points per direction, dim integers.");
    prm.declare_entry("Jitter",
                      "0",
                      Patterns::Double(0., 1.),
                      "Random displacement of lattice points: each coordinate moves by "
                      "up to +-Jitter/2 of the lattice spacing.");
    prm.leave_subsection();
    prm.leave_subsection();
  }



  template <int dim>
  void
  ParticleSystem<dim>::declare_boundary_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Particles",
                      "unset",
                      Patterns::Selection("unset|wall|symmetry|outflow"),
                      "What particles do here: `wall` and `symmetry` keep them in "
                      "(crossing one is an error), `outflow` removes them and counts "
                      "them in `particles_removed`. Must be set on every boundary "
                      "when `subsection Particles` is enabled.");
  }



  template <int dim>
  bool
  ParticleSystem<dim>::enabled(ParameterHandler &prm)
  {
    return subsection_enabled(prm, "Particles");
  }



  template <int dim>
  ParticleSystem<dim>::ParticleSystem(const SimulationContext<dim> &context)
      : context(context)
      , cache(context.triangulation, context.mapping)
  {
    velocity_index = property_layout.add(slots::velocity, dim, true);
    diameter_index = property_layout.add(slots::diameter, 1, false);
  }



  template <int dim>
  void
  ParticleSystem<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Particles");
    diameter              = get_positive(prm, "Diameter", where_particles);
    diameter_distribution = prm.get("Diameter distribution");
    diameter_spread       = prm.get_double("Diameter spread");
    {
      const double s = diameter_spread;
      check_input(diameter_distribution == "constant" || s > 0,
                  "`Diameter distribution = " + diameter_distribution + "` in `" + where_particles +
                    "` needs a `Diameter spread` > 0.");
      check_input(diameter_distribution != "uniform" || s < diameter,
                  "`Diameter spread` in `" + where_particles +
                    "` must be below `Diameter` for `Diameter distribution = uniform` "
                    "(the diameters would reach zero).");
      d_largest  = diameter_distribution == "constant" ? diameter :
                   diameter_distribution == "uniform"  ? diameter + s :
                                                         diameter + 3 * s;
      d_smallest = diameter_distribution == "constant" ? diameter :
                   diameter_distribution == "uniform"  ? diameter - s :
                                                         std::max(diameter - 3 * s, 0.1 * diameter);
    }
    rng.seed(context.random_seed);
    density = get_positive(prm, "Density", where_particles);
    motion  = prm.get("Motion");
    cfl     = get_positive(prm, "Motion CFL", where_particles);
    prm.enter_subsection("Velocity");
    velocity_function = parse_function<dim>(prm, dim, where_particles + " / subsection Velocity");
    prm.leave_subsection();
    prm.enter_subsection("Insertion");
    insertion_method        = prm.get("Method");
    insertion_material      = prm.get_integer("Material");
    const std::string where = where_particles + " / subsection Insertion";
    insertion_points.clear();
    if (insertion_method == "list")
      {
        for (const auto &text : split_and_trim(prm.get("Positions"), ';'))
          {
            std::vector<double> x;
            for (const auto &c : split_and_trim(text, ','))
              {
                std::size_t used = 0;
                try
                  {
                    x.push_back(std::stod(c, &used));
                  }
                catch (...)
                  {
                    used = 0;
                  }
                check_input(used == c.size() && used > 0,
                            "`Positions` in `" + where + "`: '" + c + "' is not a number.");
              }
            check_input(x.size() == dim,
                        "`Positions` in `" + where + "`: '" + text + "' does not have " +
                          std::to_string(dim) + " coordinates.");
            Point<dim> p;
            for (unsigned int d = 0; d < dim; ++d)
              p[d] = x[d];
            insertion_points.push_back(p);
          }
        check_input(!insertion_points.empty(),
                    "`Method = list` in `" + where + "` needs at least one point in `Positions`.");
      }
    else if (insertion_method == "file")
      {
        const std::string file_name = prm.get("File name");
        std::ifstream     in(file_name);
        check_input(static_cast<bool>(in),
                    "`File name` in `" + where + "`: cannot open '" + file_name + "'.");
        // Rank 0 reads; the per-grain data go to every rank (the owners fill
        // them in after insertion).
        if (Utilities::MPI::this_mpi_process(context.mpi_communicator) == 0)
          {
            std::string                                    line, section;
            std::map<unsigned long, std::array<double, 7>> grains; // d x y z vx vy vz
            std::map<unsigned long, int>                   types;
            while (std::getline(in, line))
              {
                const std::string text = trim(line);
                // Section headers may carry a comment ("Atoms # granular").
                const std::string word = text.substr(0, text.find_first_of(" \t#"));
                if (word == "Atoms" || word == "Velocities")
                  {
                    section = word;
                    continue;
                  }
                if (text.empty() || section.empty())
                  continue;
                std::istringstream fields(text);
                unsigned long      id;
                if (section == "Atoms")
                  {
                    int                   type;
                    double                density_in_file;
                    std::array<double, 7> g{};
                    if (!(fields >> id >> type >> g[0] >> density_in_file >> g[1] >> g[2] >> g[3]))
                      throw InputError("`File name` in `" + where + "`: '" + file_name +
                                       "' has an Atoms line that is not `id type diameter "
                                       "density x y z`: '" +
                                       text + "'.");
                    grains[id] = g;
                    types[id]  = type;
                  }
                else
                  {
                    double vx, vy, vz;
                    if ((fields >> id >> vx >> vy >> vz) && grains.count(id))
                      {
                        grains[id][4] = vx;
                        grains[id][5] = vy;
                        grains[id][6] = vz;
                      }
                  }
              }
            check_input(!grains.empty(),
                        "`File name` in `" + where + "`: '" + file_name + "' has no Atoms.");
            for (const auto &[id, g] : grains)
              {
                Point<dim> p;
                for (unsigned int d = 0; d < dim; ++d)
                  p[d] = g[1 + d];
                insertion_points.push_back(p);
                insertion_materials.push_back(std::max(0, types[id] - 1));
                insertion_diameters.push_back(g[0]);
                for (unsigned int d = 0; d < dim; ++d)
                  insertion_velocities.push_back(g[4 + d]);
              }
          }
        insertion_diameters =
          Utilities::MPI::broadcast(context.mpi_communicator, insertion_diameters, 0);
        insertion_velocities =
          Utilities::MPI::broadcast(context.mpi_communicator, insertion_velocities, 0);
        insertion_materials =
          Utilities::MPI::broadcast(context.mpi_communicator, insertion_materials, 0);
      }
    else if (insertion_method == "lattice")
      {
        const Point<dim>            lower  = get_point<dim>(prm, "Lower corner", where);
        const Point<dim>            upper  = get_point<dim>(prm, "Upper corner", where);
        const Point<dim>            count  = get_point<dim>(prm, "Number per direction", where);
        const double                jitter = prm.get_double("Jitter");
        std::array<unsigned int, 3> n{{1, 1, 1}};
        for (unsigned int d = 0; d < dim; ++d)
          {
            check_input(upper[d] > lower[d],
                        "`Upper corner` must exceed `Lower corner` in `" + where + "`.");
            check_input(count[d] >= 1 && count[d] == std::floor(count[d]),
                        "`Number per direction` in `" + where + "` must be whole numbers >= 1.");
            n[d] = static_cast<unsigned int>(count[d]);
          }
        // Only rank 0 inserts, so the points do not depend on the number of ranks.
        if (Utilities::MPI::this_mpi_process(context.mpi_communicator) == 0)
          {
            std::mt19937_64                        rng(context.random_seed);
            std::uniform_real_distribution<double> uniform(-0.5, 0.5);
            for (unsigned int k = 0; k < n[2]; ++k)
              for (unsigned int j = 0; j < n[1]; ++j)
                for (unsigned int i = 0; i < n[0]; ++i)
                  {
                    const unsigned int index[3] = {i, j, k};
                    Point<dim>         p;
                    for (unsigned int d = 0; d < dim; ++d)
                      {
                        const double h = (upper[d] - lower[d]) / n[d];
                        p[d]           = lower[d] + (index[d] + 0.5 + jitter * uniform(rng)) * h;
                      }
                    insertion_points.push_back(p);
                  }
          }
      }
    else if (insertion_method == "region")
      {
        region_lower = get_point<dim>(prm, "Lower corner", where);
        region_upper = get_point<dim>(prm, "Upper corner", where);
        for (unsigned int d = 0; d < dim; ++d)
          check_input(region_upper[d] > region_lower[d],
                      "`Upper corner` must exceed `Lower corner` in `" + where + "`.");
        region_count    = prm.get_integer("Number of particles");
        region_fraction = prm.get_double("Volume fraction");
        check_input(region_count > 0 || region_fraction > 0,
                    "`Method = region` in `" + where +
                      "` needs `Number of particles` or `Volume fraction` > 0.");
        placement     = prm.get("Placement");
        jitter        = prm.get_double("Jitter");
        pour_rate     = prm.get_double("Pouring rate");
        pour_interval = prm.get_double("Pouring interval");
        check_input(jitter < 0.9,
                    "`Jitter` in `" + where + "` must be below 0.9 for `Method = region`.");
        check_input(pour_rate == 0 || pour_interval > 0,
                    "`Pouring interval` in `" + where + "` must be > 0 when pouring.");

        // The box of the mesh (every rank has all coarse vertices).
        for (unsigned int d = 0; d < dim; ++d)
          {
            domain_lower[d] = std::numeric_limits<double>::max();
            domain_upper[d] = -std::numeric_limits<double>::max();
          }
        const auto &vertices = context.triangulation.get_vertices();
        const auto &used     = context.triangulation.get_used_vertices();
        for (unsigned int v = 0; v < vertices.size(); ++v)
          if (used[v])
            for (unsigned int d = 0; d < dim; ++d)
              {
                domain_lower[d] = std::min(domain_lower[d], vertices[v][d]);
                domain_upper[d] = std::max(domain_upper[d], vertices[v][d]);
              }

        if (pour_rate == 0)
          {
            const unsigned long long n = fill_region(region_count, {}, true);
            region_count               = n;
          }
        else if (region_count == 0)
          {
            // Pouring to a volume fraction: count what would fit at once.
            std::mt19937_64 saved = rng;
            region_count          = fill_region(0, {}, true);
            rng                   = saved;
            insertion_points.clear();
            insertion_diameters.clear();
          }
      }
    prm.leave_subsection();
    prm.leave_subsection();

    if (Utilities::MPI::this_mpi_process(context.mpi_communicator) != 0)
      insertion_points.clear();

    prm.enter_subsection("Boundary conditions");
    for (const auto &[id, boundary_name] : context.boundaries.names)
      {
        prm.enter_subsection(boundary_name);
        const std::string type = prm.get("Particles");
        prm.leave_subsection();
        check_input(type != "unset",
                    "Boundary '" + boundary_name +
                      "' has no particle condition: set `Particles = "
                      "wall|symmetry|outflow` in `subsection Boundary conditions / subsection " +
                      boundary_name + "`.");
        boundary_types[id] = type == "wall"     ? ParticleBoundary::wall :
                             type == "symmetry" ? ParticleBoundary::symmetry :
                                                  ParticleBoundary::outflow;
      }
    prm.leave_subsection();
  }



  template <int dim>
  void
  ParticleSystem<dim>::initialize()
  {
    property_layout.freeze();
    if (property_layout.has(slots::material))
      material_index = property_layout.index(slots::material);
    particle_handler.initialize(context.triangulation, context.mapping, property_layout.size());
    particle_handler.signals.particle_lost.connect(
      [this](const typename Particles::ParticleIterator<dim>         &particle,
             const typename Triangulation<dim>::active_cell_iterator &cell) {
        on_particle_lost(particle, cell);
      });
    update_bounding_boxes();
  }



  template <int dim>
  void
  ParticleSystem<dim>::update_bounding_boxes()
  {
    const auto local =
      GridTools::compute_mesh_predicate_bounding_box(context.triangulation,
                                                     IteratorFilters::LocallyOwnedCell());
    global_bounding_boxes = Utilities::MPI::all_gather(context.mpi_communicator, local);

    double h = std::numeric_limits<double>::max();
    for (const auto &cell : context.triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        h = std::min(h, cell->minimum_vertex_distance());
    minimum_cell_size = Utilities::MPI::min(h, context.mpi_communicator);
  }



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
            volume += dim == 3 ? M_PI * d * d * d / 6 : M_PI * d * d / 4;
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



  template <int dim>
  double
  ParticleSystem<dim>::maximum_time_step() const
  {
    if (motion != "prescribed velocity")
      return std::numeric_limits<double>::max();
    double v_max = 0;
    for (const auto &particle : particle_handler)
      {
        const auto props = particle.get_properties();
        double     v2    = 0;
        for (unsigned int d = 0; d < dim; ++d)
          v2 += props[velocity_index + d] * props[velocity_index + d];
        v_max = std::max(v_max, std::sqrt(v2));
      }
    v_max = Utilities::MPI::max(v_max, context.mpi_communicator);
    return v_max > 0 ? cfl * minimum_cell_size / v_max : std::numeric_limits<double>::max();
  }



  template <int dim>
  std::vector<Stage>
  ParticleSystem<dim>::stages() const
  {
    if (has_prescribed_motion())
      return {Stage::grain_motion};
    return {};
  }



  template <int dim>
  void
  ParticleSystem<dim>::connect()
  {
    initialize();
  }



  template <int dim>
  void
  ParticleSystem<dim>::start_new_run()
  {
    insert_initial_particles();
  }



  template <int dim>
  unsigned int
  ParticleSystem<dim>::partition_work(
    const dealii::TriaIterator<dealii::CellAccessor<dim, dim>> &cell,
    const unsigned int                                          status) const
  {
    const auto cell_status = static_cast<typename Triangulation<dim>::CellStatus>(status);
    return context.partition_weights.particle * n_particles_in_cell_or_children(cell, cell_status) +
           context.partition_weights.contact * cell_work_in_cell_or_children(cell, cell_status);
  }



  template <int dim>
  void
  ParticleSystem<dim>::update_partition_work()
  {
    update_cell_work();
  }



  template <int dim>
  std::vector<std::string>
  ParticleSystem<dim>::output_files() const
  {
    if (context.write_particles)
      return {"particles.pvd"};
    return {};
  }



  template <int dim>
  void
  ParticleSystem<dim>::advance(const Stage)
  {
    if (motion != "prescribed velocity")
      return;
    SectionTimer::Scope scope(context.timer, "particles: motion");
    const double        dt    = context.time.dt;
    const double        t_old = context.time.time - dt;
    Vector<double>      v(dim);
    for (auto &particle : particle_handler)
      {
        const Point<dim> x = particle.get_location();
        velocity_function->set_time(t_old);
        velocity_function->vector_value(x, v);
        Point<dim> midpoint = x;
        for (unsigned int d = 0; d < dim; ++d)
          midpoint[d] += 0.5 * dt * v[d];
        velocity_function->set_time(t_old + 0.5 * dt);
        velocity_function->vector_value(midpoint, v);
        Point<dim> x_new = x;
        auto       props = particle.get_properties();
        for (unsigned int d = 0; d < dim; ++d)
          {
            x_new[d] += dt * v[d];
            props[velocity_index + d] = v[d];
          }
        particle.set_location(x_new);
      }
    sort_and_account("motion");
  }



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
    for (const auto &particle : particle_handler)
      {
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
  ParticleSystem<dim>::prepare_for_mesh_change()
  {
    particle_handler.prepare_for_coarsening_and_refinement();
  }



  template <int dim>
  void
  ParticleSystem<dim>::finish_mesh_change()
  {
    particle_handler.unpack_after_coarsening_and_refinement();
    cell_work.clear(); // indexed by the cells of the old mesh
    update_bounding_boxes();
    check_count("mesh adaptation or repartition", expected_count);
  }



  template <int dim>
  void
  ParticleSystem<dim>::prepare_for_serialization()
  {
    particle_handler.prepare_for_serialization();
  }



  template <int dim>
  void
  ParticleSystem<dim>::deserialize()
  {
    particle_handler.deserialize();
    update_bounding_boxes();
    check_count("restart from a checkpoint", expected_count);
  }



  template <int dim>
  std::string
  ParticleSystem<dim>::save_state() const
  {
    std::ostringstream            out;
    boost::archive::text_oarchive archive(out);
    std::ostringstream            random_state;
    random_state << rng;
    const std::string random = random_state.str();
    archive << n_removed_total << n_reinserted << expected_count << pvd << particle_handler
            << n_poured << next_pour << region_count << random;
    return out.str();
  }



  template <int dim>
  void
  ParticleSystem<dim>::load_state(const std::string &state)
  {
    std::istringstream            in(state);
    boost::archive::text_iarchive archive(in);
    std::string                   random;
    archive >> n_removed_total >> n_reinserted >> expected_count >> pvd >> particle_handler >>
      n_poured >> next_pour >> region_count >> random;
    std::istringstream random_state(random);
    random_state >> rng;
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
            const double mass = density * numbers::PI * d * d * d / 6.;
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



  template <int dim>
  void
  ParticleSystem<dim>::set_statistics_provider(
    const unsigned int                                  n_sets,
    std::function<void(GridSums &)>                     fill,
    std::function<void(Statistics &, const GridSums &)> report)
  {
    statistic_sums.resize(1 + dim + n_sets);
    statistics_fill   = std::move(fill);
    statistics_report = std::move(report);
  }



  template <int dim>
  void
  ParticleSystem<dim>::write_output(const unsigned int index)
  {
    if (!context.write_particles)
      return;
    Particles::DataOut<dim> data_out;
    data_out.build_patches(particle_handler,
                           property_layout.component_names(),
                           property_layout.component_interpretations());
    const std::string file = data_out.write_vtu_with_pvtu_record(context.output_directory + "/",
                                                                 "particles",
                                                                 index,
                                                                 context.mpi_communicator,
                                                                 5);
    pvd.add(context.output_directory,
            "particles",
            context.time.time,
            file,
            context.mpi_communicator);
  }



  template <int dim>
  unsigned int
  ParticleSystem<dim>::n_particles_in_cell_or_children(
    const typename Triangulation<dim>::cell_iterator &cell,
    const typename Triangulation<dim>::CellStatus     status) const
  {
    switch (status)
      {
        case Triangulation<dim>::CELL_PERSIST:
        case Triangulation<dim>::CELL_REFINE:
          return particle_handler.n_particles_in_cell(cell);
        case Triangulation<dim>::CELL_COARSEN:
          {
            unsigned int n = 0;
            for (const auto &child : cell->child_iterators())
              n += particle_handler.n_particles_in_cell(child);
            return n;
          }
        default:
          return 0;
      }
  }

  template <int dim>
  void
  ParticleSystem<dim>::set_cell_work_function(std::function<void(std::vector<unsigned int> &)> f)
  {
    cell_work_function = std::move(f);
  }



  template <int dim>
  void
  ParticleSystem<dim>::update_cell_work()
  {
    cell_work.clear();
    if (cell_work_function)
      cell_work_function(cell_work);
  }



  template <int dim>
  unsigned int
  ParticleSystem<dim>::cell_work_in_cell_or_children(
    const typename Triangulation<dim>::cell_iterator &cell,
    const typename Triangulation<dim>::CellStatus     status) const
  {
    const auto of = [this](const typename Triangulation<dim>::cell_iterator &c) -> unsigned int {
      return c->is_active() && c->active_cell_index() < cell_work.size() ?
               cell_work[c->active_cell_index()] :
               0;
    };
    switch (status)
      {
        case Triangulation<dim>::CELL_PERSIST:
        case Triangulation<dim>::CELL_REFINE:
          return of(cell);
        case Triangulation<dim>::CELL_COARSEN:
          {
            unsigned int w = 0;
            for (const auto &child : cell->child_iterators())
              w += of(child);
            return w;
          }
        default:
          return 0;
      }
  }

  template class ParticleSystem<2>;
  template class ParticleSystem<3>;
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::ParticleSystem, "particles", 0)
