// ParticleSystem<dim>: the entries of `subsection Particles` and each boundary's `Particles`,
// declared and parsed (diameters, motion, the insertion methods).

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/particles/particle_system.h>

#include "particle_system_section.h"
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace vofdem
{
  using namespace dealii;
  using namespace ParticleSystemInternal;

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
                      Patterns::Selection("unset|wall|symmetry|outflow|periodic"),
                      "What particles do here: `wall` and `symmetry` keep them in "
                      "(crossing one is an error), `outflow` removes them and counts "
                      "them in `particles_removed`, `periodic` (a side of `Periodic "
                      "boundaries` in `subsection Mesh`, one rank only for now) moves them to "
                      "the partner side. Must be set on every boundary when `subsection "
                      "Particles` is enabled.");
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
                double value = 0;
                check_input(parse_number(c, value),
                            "`Positions` in `" + where + "`: '" + c + "' is not a number.");
                x.push_back(value);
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
        // them in after insertion). A defect of the file stops every rank.
        std::string problem;
        if (Utilities::MPI::this_mpi_process(context.mpi_communicator) == 0)
          try
            {
              const std::string in_file = "`File name` in `" + where + "`: '" + file_name + "'";
              std::string       line, section;
              std::map<unsigned long, std::array<double, 7>> grains; // d x y z vx vy vz
              std::map<unsigned long, int>                   types;
              long long                                      header_atoms = -1;
              unsigned int                                   n_velocities = 0;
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
                  if (text.empty() || text[0] == '#')
                    continue;
                  std::istringstream fields(text);
                  if (section.empty())
                    {
                      // the header: "N atoms" is the count the Atoms section must have
                      long long   n;
                      std::string what;
                      if ((fields >> n >> what) && what == "atoms")
                        header_atoms = n;
                      continue;
                    }
                  unsigned long id;
                  if (section == "Atoms")
                    {
                      int                   type;
                      double                density_in_file;
                      std::array<double, 7> g{};
                      if (!(fields >> id >> type >> g[0] >> density_in_file >> g[1] >> g[2] >>
                            g[3]) ||
                          !std::isfinite(g[0]) || !std::isfinite(g[1]) || !std::isfinite(g[2]) ||
                          !std::isfinite(g[3]))
                        throw InputError(in_file +
                                         " has an Atoms line that is not `id type diameter "
                                         "density x y z` (numbers): '" +
                                         text + "'.");
                      check_input(grains.count(id) == 0,
                                  in_file + " has two Atoms lines for the grain id " +
                                    std::to_string(id) + ".");
                      grains[id] = g;
                      types[id]  = type;
                    }
                  else
                    {
                      double vx, vy, vz;
                      if (!(fields >> id >> vx >> vy >> vz) || !std::isfinite(vx) ||
                          !std::isfinite(vy) || !std::isfinite(vz))
                        throw InputError(in_file +
                                         " has a Velocities line that is not `id vx vy vz "
                                         "[wx wy wz]` (numbers): '" +
                                         text + "'.");
                      check_input(grains.count(id) == 1,
                                  in_file + " has a Velocities line for the grain id " +
                                    std::to_string(id) + ", which has no Atoms line before it.");
                      grains[id][4] = vx;
                      grains[id][5] = vy;
                      grains[id][6] = vz;
                      ++n_velocities;
                    }
                }
              check_input(!grains.empty(), in_file + " has no Atoms.");
              check_input(header_atoms < 0 || static_cast<long long>(grains.size()) == header_atoms,
                          in_file + " says " + std::to_string(header_atoms) +
                            " atoms in its header but has " + std::to_string(grains.size()) +
                            " Atoms lines: is it truncated?");
              check_input(n_velocities == 0 || n_velocities == grains.size(),
                          in_file + " has " + std::to_string(n_velocities) +
                            " Velocities lines for " + std::to_string(grains.size()) +
                            " Atoms: is it truncated?");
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
          catch (const InputError &e)
            {
              problem = e.what();
            }
        problem = Utilities::MPI::broadcast(context.mpi_communicator, problem, 0);
        check_input(problem.empty(), problem);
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
        const std::string here     = "subsection Boundary conditions / subsection " + boundary_name;
        const bool        periodic = context.boundaries.is_periodic(id);
        check_input(periodic == (type == "periodic") || (periodic && type != "outflow"),
                    periodic ? "`Particles = outflow` in `" + here +
                                 "` cannot be: the boundary is periodic (`Periodic boundaries` "
                                 "in `subsection Mesh`); use `periodic`, `wall` or `symmetry`." :
                               "`Particles = periodic` in `" + here +
                                 "` needs the boundary in "
                                 "a pair of `Periodic boundaries` in `subsection Mesh`.");
        boundary_types[id] = type == "wall"     ? ParticleBoundary::wall :
                             type == "symmetry" ? ParticleBoundary::symmetry :
                             type == "periodic" ? ParticleBoundary::periodic :
                                                  ParticleBoundary::outflow;
        if (type == "periodic")
          {
            check_input(Utilities::MPI::n_mpi_processes(context.mpi_communicator) == 1,
                        "`Particles = periodic` in `" + here +
                          "` runs on one MPI rank only "
                          "for now (deal.II 9.4 sends no ghost grains across a periodic "
                          "boundary): run without mpirun, or give the grains `wall` there.");
            for (const auto &pair : context.boundaries.periodic)
              if (pair.first == id || pair.second == id)
                {
                  const types::boundary_id partner = pair.first == id ? pair.second : pair.first;
                  prm.enter_subsection(context.boundaries.names.at(partner));
                  const std::string other = prm.get("Particles");
                  prm.leave_subsection();
                  check_input(other == "periodic",
                              "`Particles = periodic` in `" + here +
                                "` needs `Particles = "
                                "periodic` on its partner '" +
                                context.boundaries.names.at(partner) + "' too.");
                }
          }
      }
    prm.leave_subsection();
  }



  template void
  ParticleSystem<2>::declare_parameters(ParameterHandler &);
  template void
  ParticleSystem<3>::declare_parameters(ParameterHandler &);
  template void
  ParticleSystem<2>::declare_boundary_parameters(ParameterHandler &);
  template void
  ParticleSystem<3>::declare_boundary_parameters(ParameterHandler &);
  template void
  ParticleSystem<2>::parse_parameters(ParameterHandler &);
  template void
  ParticleSystem<3>::parse_parameters(ParameterHandler &);
} // namespace vofdem
