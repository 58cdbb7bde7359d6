// The DEM time step: velocity Verlet, Verlet half-lists from bins, contacts and planar walls.
#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>
#include <vofdem/dem/dem_solver.h>
#include <vofdem/particles/particle_system.h>

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <boost/serialization/unordered_map.hpp>
#include <boost/serialization/vector.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <unordered_map>

namespace vofdem
{
  using namespace dealii;
  using DEM::Vector3;

  namespace
  {
    const std::string where = "subsection DEM";

    template <int dim>
    Vector3
    to3(const Point<dim> &p)
    {
      Vector3 v;
      for (unsigned int d = 0; d < dim; ++d)
        v[d] = p[d];
      return v;
    }

    template <int dim>
    Point<dim>
    from3(const Vector3 &v)
    {
      Point<dim> p;
      for (unsigned int d = 0; d < dim; ++d)
        p[d] = v[d];
      return p;
    }

    Vector3
    slot(const double *props, const unsigned int first)
    {
      return Vector3({props[first], props[first + 1], props[first + 2]});
    }


    /** Key of a pair of grain ids, the smaller first. */
    std::uint64_t
    pair_key(const types::particle_index a, const types::particle_index b)
    {
      const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
      return (hi << 32) | lo;
    }

    struct Histories
    {
      // oriented from the smaller id to the larger one
      std::unordered_map<std::uint64_t, std::array<double, 3>> grains;
      // grain id * 64 + wall index
      std::unordered_map<std::uint64_t, std::array<double, 3>> walls;

      template <class Archive>
      void
      serialize(Archive &ar, const unsigned int)
      {
        ar &grains &walls;
      }
    };

    std::array<double, 3>
    as_array(const Vector3 &v)
    {
      return {{v[0], v[1], v[2]}};
    }

    Vector3
    as_vector(const std::array<double, 3> &a)
    {
      return Vector3({a[0], a[1], a[2]});
    }

    /** Add the non-zero histories of the current lists to `h`, keyed by grain ids. */
    template <typename PairList, typename WallList>
    void
    collect_histories(const PairList &pairs, const WallList &wall_contacts, Histories &h)
    {
      // (most listed pairs touch in a packed bed: no rehashing while they are added)
      h.grains.reserve(h.grains.size() + pairs.size() / 2);
      for (const auto &p : pairs)
        if (p.history.norm_square() > 0)
          h.grains[pair_key(p.id_i, p.id_j)] = as_array(p.id_i < p.id_j ? p.history : -p.history);
      for (const auto &w : wall_contacts)
        if (w.history.norm_square() > 0)
          h.walls[std::uint64_t(w.id) * 64 + w.wall] = as_array(w.history);
    }

    /** InputError unless dt <= fraction x the contact time of two grains of diameter d. */
    void
    check_time_step(const std::string       &law,
                    const DEM::MaterialPair &pair,
                    const double             density,
                    const double             d,
                    const double             dt,
                    const double             fraction,
                    const std::string       &which)
    {
      const double       m  = density * M_PI * d * d * d / 6;
      const double       tc = law == "hertz" ?
                                DEM::HertzMindlin::contact_time(pair, d / 4, m / 2, pair.char_velocity) :
                                DEM::LinearSpringDashpot::contact_time(pair, d / 4, m / 2, 0.);
      std::ostringstream message;
      message << "`Time step` in `" << where << "` is above the limit " << fraction * tc
              << " s (`Contact time fraction` times the contact time " << tc << " s of two "
              << which << ", d = " << d << " m): reduce it.";
      check_input(dt <= fraction * tc, message.str());
    }

  } // namespace



  template <int dim>
  void
  DEMSolver<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("DEM");
    prm.declare_entry("Enabled",
                      "false",
                      Patterns::Bool(),
                      "Move the particles as soft-sphere grains (3D; `Motion = none` in "
                      "`subsection Particles`; their `Density` and `Diameter` are the grains').");
    prm.declare_entry("Contact law",
                      "linear",
                      Patterns::Selection("linear|hertz"),
                      "`linear`: spring-dashpot with LIGGGHTS `hooke` stiffness from Y*, R*, m* "
                      "and `Characteristic velocity` (seed Table 1). `hertz`: Hertz-Mindlin. "
                      "Both with tangential history, Coulomb limit and CDT rolling torque "
                      "(doc/models.md).");
    prm.declare_entry("Young's modulus",
                      "5e6",
                      Patterns::Anything(),
                      "Y of the grains (Pa): one value per material, separated by ','; the "
                      "number of values is the number of materials (0, 1, ...).");
    prm.declare_entry("Poisson ratio",
                      "0.3",
                      Patterns::Anything(),
                      "nu of the grains, one value per material (or one for all).");
    prm.declare_entry("Restitution",
                      "0.9",
                      Patterns::Anything(),
                      "e, in (0, 1]: one value for every pair of materials, or the symmetric "
                      "N x N table row by row (N = number of materials).");
    prm.declare_entry("Friction",
                      "0.5",
                      Patterns::Anything(),
                      "Sliding friction mu: one value, or the N x N table.");
    prm.declare_entry("Rolling friction",
                      "0.01",
                      Patterns::Anything(),
                      "mu_r of the constant directional torque (seed: 0.01): one value, or the "
                      "N x N table.");
    prm.declare_entry("Wall material",
                      "0",
                      Patterns::Integer(0),
                      "The material of the walls (for the grain-wall pairs).");
    prm.declare_entry("Characteristic velocity",
                      "1.5",
                      Patterns::Double(0.),
                      "v_c of the linear law's stiffness (m/s), as LIGGGHTS `hooke`; also the "
                      "impact speed of the Hertz contact-time check.");
    prm.declare_entry("Gravity", "0, 0, -9.81", Patterns::Anything(), "g (m/s^2).");
    prm.declare_entry("Time step", "1e-5", Patterns::Double(0.), "DEM time step (s).");
    prm.declare_entry("Contact time fraction",
                      "0.2",
                      Patterns::Double(0., 1.),
                      "Largest allowed `Time step` as a fraction of the contact time.");
    prm.declare_entry("Sleeping",
                      "false",
                      Patterns::Bool(),
                      "Let resting grains sleep: a grain whose speed (and spin times radius) "
                      "stays below `Sleep velocity` and whose net force stays below `Sleep "
                      "force` times its weight for `Sleep time` is no longer integrated, and "
                      "contacts between two sleeping grains are not evaluated, until an awake "
                      "grain touching it moves faster than `Sleep velocity`. Off by default: it "
                      "freezes the last micro-motion of a bed, so answers change slightly.");
    prm.declare_entry("Sleep velocity", "1e-3", Patterns::Double(0.), "m/s.");
    prm.declare_entry("Sleep force",
                      "0.05",
                      Patterns::Double(0.),
                      "Largest net force of a sleeping grain, as a fraction of its weight.");
    prm.declare_entry("Sleep time", "0.01", Patterns::Double(0.), "s.");
    prm.declare_entry("Settle kinetic energy",
                      "0",
                      Patterns::Double(0.),
                      "Settle stage (bed generation): > 0 ends the run once the grains' "
                      "kinetic energy (translational and rotational, J) is below this, after "
                      "`Settle minimum time` and when pouring is done; the run then writes a "
                      "checkpoint and `Bed file`. 0: no settle stage.");
    prm.declare_entry("Settle minimum time",
                      "0",
                      Patterns::Double(0.),
                      "Earliest end of the settle stage (s).");
    prm.declare_entry("Bed file",
                      "bed.data",
                      Patterns::Anything(),
                      "File in the output folder that the settle stage writes: the grains in "
                      "the LIGGGHTS data format that `Method = file` of `subsection Particles "
                      "/ subsection Insertion` reads, for a later (coupled) scene to start from.");
    prm.declare_entry("Planes",
                      "",
                      Patterns::Anything(),
                      "Wall planes besides the boundaries, separated by ';', each 'x, y, z : "
                      "nx, ny, nz': a point on the plane and its normal towards the side "
                      "of the grains (for example a distributor plate that holds a bed above "
                      "a fluid inlet; the fluid passes through it). Walls with friction and "
                      "`Wall material`; empty for none.");
    prm.declare_entry("Fixed grains",
                      "false",
                      Patterns::Bool(),
                      "A fixed bed: the grains do not move (no contacts, no integration, no "
                      "DEM sub-steps); the coupling still computes their fluid forces.");
    prm.declare_entry("Skin",
                      "5e-4",
                      Patterns::Double(0.),
                      "Neighbour-list skin (m): lists are rebuilt when a grain moved skin/2.");
    prm.leave_subsection();
  }



  template <int dim>
  bool
  DEMSolver<dim>::enabled(ParameterHandler &prm)
  {
    return subsection_enabled(prm, "DEM");
  }



  template <int dim>
  DEMSolver<dim>::DEMSolver(const SimulationContext<dim> &context, ParticleSystem<dim> &particles)
      : context(context)
      , particles(particles)
  {
    check_input(dim == 3, "`Enabled = true` in `subsection DEM` needs `Dimension = 3`.");
    velocity      = particles.velocity_slot();
    diameter      = particles.diameter_slot();
    omega         = particles.layout().add(slots::angular_velocity, 3, true);
    force         = particles.layout().add(slots::force, 3, true);
    torque        = particles.layout().add(slots::torque, 3, true);
    quiet         = particles.layout().add(slots::quiet_time, 1, false);
    material_slot = particles.layout().add(slots::material, 1, false);
    particles.set_cell_work_function([this](std::vector<unsigned int> &work) {
      count_contacts_per_cell(work);
    });
    // The grains' statistics row in one reduction (with the particle system's columns).
    particles.set_statistics_provider(
      n_statistic_sets,
      [this](GridSums &sums) {
        fill_statistics(sums);
      },
      [this](Statistics &statistics, const GridSums &sums) {
        report_statistics(statistics, sums);
      });
  }



  template <int dim>
  DEMSolver<dim>::~DEMSolver()
  {
    cancel_ghost_exchange();
    if (ghost_communicator != MPI_COMM_NULL)
      Utilities::MPI::free_communicator(ghost_communicator);
  }



  template <int dim>
  void
  DEMSolver<dim>::parse_parameters(ParameterHandler &prm)
  {
    check_input(!particles.has_prescribed_motion(),
                "`subsection DEM` is enabled: set `Motion = none` in `subsection Particles` "
                "(the DEM moves the grains).");
    prm.enter_subsection("DEM");
    law             = prm.get("Contact law");
    const auto list = [&](const std::string &name) {
      std::vector<double> values;
      for (const auto &text : split_and_trim(prm.get(name), ','))
        {
          char        *end = nullptr;
          const double v   = std::strtod(text.c_str(), &end);
          check_input(!text.empty() && *end == '\0',
                      "`" + name + "` in `" + where + "`: '" + text + "' is not a number.");
          values.push_back(v);
        }
      check_input(!values.empty(), "`" + name + "` in `" + where + "` is empty.");
      return values;
    };
    const std::vector<double> youngs = list("Young's modulus");
    n_materials                      = youngs.size();
    std::vector<double> poisson      = list("Poisson ratio");
    if (poisson.size() == 1)
      poisson.assign(n_materials, poisson[0]);
    check_input(poisson.size() == n_materials,
                "`Poisson ratio` in `" + where + "` needs one value or " +
                  std::to_string(n_materials) + " (one per material of `Young's modulus`).");
    // a value for every pair, or the symmetric table
    const auto table = [&](const std::string &name, const double lo, const double hi) {
      std::vector<double> v = list(name);
      if (v.size() == 1)
        v.assign(n_materials * n_materials, v[0]);
      check_input(v.size() == n_materials * n_materials,
                  "`" + name + "` in `" + where + "` needs one value or the " +
                    std::to_string(n_materials) + " x " + std::to_string(n_materials) +
                    " table of the material pairs.");
      for (unsigned int a = 0; a < n_materials; ++a)
        for (unsigned int b = 0; b < n_materials; ++b)
          {
            check_input(v[a * n_materials + b] == v[b * n_materials + a],
                        "The table `" + name + "` in `" + where + "` must be symmetric.");
            check_input(v[a * n_materials + b] > lo && v[a * n_materials + b] <= hi,
                        "`" + name + "` in `" + where + "`: " +
                          std::to_string(v[a * n_materials + b]) + " is outside its range (" +
                          std::to_string(lo) + ", " + std::to_string(hi) + "].");
          }
      return v;
    };
    const std::vector<double> restitution = table("Restitution", 0, 1);
    const std::vector<double> friction    = table("Friction", -1e-300, 1e300);
    const std::vector<double> rolling     = table("Rolling friction", -1e-300, 1e300);
    wall_material                         = prm.get_integer("Wall material");
    check_input(wall_material < n_materials,
                "`Wall material` in `" + where + "` is " + std::to_string(wall_material) +
                  ", but `Young's modulus` lists " + std::to_string(n_materials) + " material(s).");
    std::vector<DEM::Material> materials(n_materials);
    for (unsigned int m = 0; m < n_materials; ++m)
      {
        check_input(youngs[m] > 0,
                    "`Young's modulus` in `" + where + "` must be > 0 for every material.");
        check_input(poisson[m] > -1 && poisson[m] <= 0.5,
                    "`Poisson ratio` in `" + where + "` must lie in (-1, 0.5].");
        materials[m].youngs_modulus = youngs[m];
        materials[m].poisson_ratio  = poisson[m];
        materials[m].density        = particles.particle_density();
      }
    material                  = materials[0];
    const double   char_speed = get_positive(prm, "Characteristic velocity", where);
    const Point<3> g          = get_point<3>(prm, "Gravity", where);
    gravity                   = Vector3({g[0], g[1], g[2]});
    time_step                 = get_positive(prm, "Time step", where);
    contact_fraction          = get_positive(prm, "Contact time fraction", where);
    skin                      = get_positive(prm, "Skin", where);
    sleeping                  = prm.get_bool("Sleeping");
    sleep_velocity            = prm.get_double("Sleep velocity");
    sleep_force               = prm.get_double("Sleep force");
    sleep_time                = prm.get_double("Sleep time");
    settle_energy             = prm.get_double("Settle kinetic energy");
    settle_time               = prm.get_double("Settle minimum time");
    bed_file                  = prm.get("Bed file");
    fixed_grains              = prm.get_bool("Fixed grains");
    extra_planes.clear();
    for (const auto &[point, normal] : get_planes(prm, "Planes", where))
      extra_planes.push_back({to3<3>(point), Vector3({normal[0], normal[1], normal[2]})});
    check_input(settle_energy == 0 ||
                  (!bed_file.empty() && bed_file.find('/') == std::string::npos),
                "`Bed file` in `" + where +
                  "` must be a file name without '/' (it is written "
                  "into the output folder).");
    prm.leave_subsection();

    pairs_table.resize(n_materials * n_materials);
    wall_pairs.resize(n_materials);
    symmetry_pairs.resize(n_materials);
    for (unsigned int a = 0; a < n_materials; ++a)
      for (unsigned int b = 0; b < n_materials; ++b)
        pairs_table[a * n_materials + b] = DEM::MaterialPair::make(materials[a],
                                                                   materials[b],
                                                                   restitution[a * n_materials + b],
                                                                   friction[a * n_materials + b],
                                                                   rolling[a * n_materials + b],
                                                                   char_speed);
    for (unsigned int a = 0; a < n_materials; ++a)
      {
        wall_pairs[a]                      = pairs_table[a * n_materials + wall_material];
        symmetry_pairs[a]                  = wall_pairs[a];
        symmetry_pairs[a].friction         = 0;
        symmetry_pairs[a].rolling_friction = 0;
      }
    pair = pairs_table[0];

    // dt against the contact time of two grains of the insertion diameter
    // (set_initial_conditions() checks the inserted grains again).
    prm.enter_subsection("Particles");
    for (const auto &mp : pairs_table)
      check_time_step(law,
                      mp,
                      material.density,
                      prm.get_double("Diameter"),
                      time_step,
                      contact_fraction,
                      "grains of `Diameter`");
    prm.leave_subsection();

    find_walls();
  }



  template <int dim>
  void
  DEMSolver<dim>::find_walls()
  {
    // A boundary where grains are kept in is a set of planes (each an infinite
    // wall, so the domain must lie on the inner side of each: convex walls) or
    // a cylinder whose exact shape the mesh generator gives (the weir).
    walls.clear();
    const double size = [&] {
      double s = 0;
      for (const auto &cell : context.triangulation.active_cell_iterators())
        if (!cell->is_artificial())
          s = std::max(s, cell->diameter());
      return Utilities::MPI::max(s, context.mpi_communicator);
    }();
    const double tolerance = 1e-9 * size;
    for (const auto &[id, type] : particles.boundary_conditions())
      {
        if (type == ParticleBoundary::outflow)
          continue;
        const std::string &name     = context.boundaries.names.at(id);
        const bool         friction = type == ParticleBoundary::wall;
        const auto         shape    = context.boundaries.cylinders.find(id);
        if (shape != context.boundaries.cylinders.end())
          {
            Wall wall;
            wall.point = Vector3({shape->second.point_on_axis[0],
                                  shape->second.point_on_axis[1],
                                  shape->second.point_on_axis[2]});
            wall.axis =
              Vector3({shape->second.axis[0], shape->second.axis[1], shape->second.axis[2]});
            wall.radius   = shape->second.radius;
            wall.friction = friction;
            wall.boundary = id;
            // Which side are the grains on? Ask a cell next to the boundary.
            wall.side = 1;
            int side  = 0;
            for (const auto &cell : context.triangulation.active_cell_iterators())
              if (cell->is_locally_owned())
                for (const auto &face : cell->face_iterators())
                  if (face->at_boundary() && face->boundary_id() == id)
                    {
                      Vector3 n;
                      side = wall.distance(to3<dim>(cell->center()), n) > 0 ? 1 : -1;
                    }
            const int outside = Utilities::MPI::max(side, context.mpi_communicator);
            const int inside  = Utilities::MPI::min(side, context.mpi_communicator);
            if (outside == 0 && inside == 0)
              continue; // the mesh has no face of it
            wall.side = outside == 1 ? 1 : -1;
            walls.push_back(wall);
            continue;
          }

        // The distinct planes of the boundary's faces, from all ranks.
        std::vector<std::array<double, 6>> planes;
        for (const auto &cell : context.triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
            for (const auto &face : cell->face_iterators())
              if (face->at_boundary() && face->boundary_id() == id)
                {
                  const Vector3 c = to3<dim>(face->center());
                  Vector3       n;
                  if constexpr (dim == 3)
                    n = cross_product_3d(to3<dim>(face->vertex(3)) - to3<dim>(face->vertex(0)),
                                         to3<dim>(face->vertex(2)) - to3<dim>(face->vertex(1)));
                  n /= n.norm();
                  if ((to3<dim>(cell->center()) - c) * n < 0)
                    n *= -1;
                  planes.push_back({{c[0], c[1], c[2], n[0], n[1], n[2]}});
                }
        std::vector<Wall> found;
        for (const auto &part : Utilities::MPI::all_gather(context.mpi_communicator, planes))
          for (const auto &q : part)
            {
              const Vector3 c({q[0], q[1], q[2]}), n({q[3], q[4], q[5]});
              bool          known = false;
              for (const auto &w : found)
                known = known || (std::abs((c - w.point) * w.normal) < tolerance &&
                                  (n - w.normal).norm() < 1e-9);
              if (!known)
                {
                  Wall wall;
                  wall.point    = c;
                  wall.normal   = n;
                  wall.friction = friction;
                  wall.boundary = id;
                  found.push_back(wall);
                }
            }
        // Each plane is infinite: no vertex of the mesh may lie behind it.
        bool convex = true;
        for (const auto &w : found)
          for (const auto &cell : context.triangulation.active_cell_iterators())
            if (cell->is_locally_owned())
              for (const unsigned int v : cell->vertex_indices())
                convex = convex && (to3<dim>(cell->vertex(v)) - w.point) * w.normal > -tolerance;
        convex = !Utilities::MPI::logical_or(!convex, context.mpi_communicator);
        check_input(convex,
                    "Boundary '" + name +
                      "' has a face whose plane cuts through the domain: "
                      "the DEM treats flat walls as infinite planes, so a wall boundary must be "
                      "convex (a curved one needs its exact shape, which only the `weir` and "
                      "`channel with cylinder` meshes give). Make it `Particles = outflow`, or "
                      "use a mesh whose wall planes all have the whole domain on one side.");
        check_input(walls.size() + found.size() <= 64,
                    "The DEM supports at most 64 wall planes; boundary '" + name +
                      "' brings the count to " + std::to_string(walls.size() + found.size()) + ".");
        walls.insert(walls.end(), found.begin(), found.end());
      }
    // The planes of `Planes`: walls with friction, not tied to a boundary.
    for (const auto &[point, normal] : extra_planes)
      {
        Wall wall;
        wall.point    = point;
        wall.normal   = normal;
        wall.friction = true;
        wall.boundary = numbers::invalid_unsigned_int;
        walls.push_back(wall);
      }
    check_input(walls.size() <= 64,
                "The DEM supports at most 64 walls; with `Planes` of `" + where + "` there are " +
                  std::to_string(walls.size()) + ".");
  }



  template <int dim>
  void
  DEMSolver<dim>::set_initial_conditions()
  {
    if (fixed_grains)
      for (auto &particle : particles.handler())
        {
          auto props = particle.get_properties();
          for (unsigned int c = 0; c < 3; ++c)
            props[velocity + c] = props[omega + c] = 0; // a fixed bed is at rest
        }
    // The inserted grains (a file may hold several sizes): the smallest sets
    // the contact time, the largest the reach of the neighbour search.
    double d_min = std::numeric_limits<double>::max(), d_max = 0;
    for (const auto &particle : particles.handler())
      {
        d_min = std::min(d_min, particle.get_properties()[diameter]);
        d_max = std::max(d_max, particle.get_properties()[diameter]);
      }
    d_min = Utilities::MPI::min(d_min, context.mpi_communicator);
    d_max = Utilities::MPI::max(d_max, context.mpi_communicator);
    if (particles.pouring())
      {
        // and the grains still to come
        d_min = std::min(d_min, particles.smallest_diameter());
        d_max = std::max(d_max, particles.largest_diameter());
      }
    if (d_max > 0)
      {
        for (const auto &mp : pairs_table)
          check_time_step(law,
                          mp,
                          material.density,
                          d_min,
                          time_step,
                          contact_fraction,
                          "of the smallest inserted grains");

        double h = std::numeric_limits<double>::max();
        for (const auto &cell : context.triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
            h = std::min(h, cell->minimum_vertex_distance());
        h = Utilities::MPI::min(h, context.mpi_communicator);
        std::ostringstream cells;
        cells << "The smallest cell (" << h << " m) is narrower than the largest grain plus the "
              << "`Skin` of `" << where << "` (" << d_max + skin << " m): on several MPI ranks "
              << "the ghost layer of one cell would miss contacts. Use a coarser mesh or a "
              << "smaller `Maximum level`.";
        check_input(Utilities::MPI::n_mpi_processes(context.mpi_communicator) == 1 ||
                      h >= d_max + skin,
                    cells.str());
      }

    {
      double largest = 0;
      for (const auto &particle : particles.handler())
        largest = std::max(largest, particle.get_properties()[material_slot]);
      largest = Utilities::MPI::max(largest, context.mpi_communicator);
      check_input(largest < n_materials,
                  "A grain has material " + std::to_string(static_cast<int>(largest)) +
                    " (a data file's atom type minus 1, or `Material` of `subsection Particles "
                    "/ subsection Insertion`), but `Young's modulus` in `" +
                    where + "` lists " + std::to_string(n_materials) + " material(s).");
    }
    find_coupling_slots();
    needs_rebuild = true;
    rebuild();
    compute_forces();

    // Inserted grains must not overlap (each other or the walls) by more than
    // round-off: an overlap is a spring loaded at the start.
    const double       overlap = Utilities::MPI::max(max_overlap, context.mpi_communicator);
    std::ostringstream message;
    message << "The inserted grains overlap by up to " << overlap << " m, more than 5 % of the "
            << "smallest diameter (each other or a wall; "
            << "`subsection Particles / subsection Insertion`): space them further apart, "
            << "lower `Jitter`, or keep them a radius away from the walls.";
    check_input(overlap <= 0.05 * d_min, message.str());
  }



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
          m_[k]               = rho * M_PI * 8 * r_[k] * r_[k] * r_[k] / 6;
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
      for (unsigned int i = 0; i < n_local; ++i)
        {
          const double r_i = r_[i];
          const int    bx = bin_of(x[i], 0), by = bin_of(x[i], 1), bz = bin_of(x[i], 2);
          for (int kz = std::max(0, bz - 1); kz <= std::min<int>(n_bins[2] - 1, bz + 1); ++kz)
            for (int ky = std::max(0, by - 1); ky <= std::min<int>(n_bins[1] - 1, by + 1); ++ky)
              for (int kx = std::max(0, bx - 1); kx <= std::min<int>(n_bins[0] - 1, bx + 1); ++kx)
                {
                  const std::size_t b = (std::size_t(kz) * n_bins[1] + ky) * n_bins[0] + kx;
                  for (unsigned int m = start[b]; m < start[b + 1]; ++m)
                    {
                      const unsigned int j     = members[m];
                      const bool         local = j < n_local;
                      if (j == i || (local && j < i))
                        continue;
                      const double reach = r_i + r_[j] + skin;
                      if ((x[j] - x[i]).norm_square() > reach * reach)
                        continue;
                      const auto a = id[i], c = id[j];
                      Pair       p{i, j, a, c, local, Vector3()};
                      const auto h = old.grains.find(pair_key(a, c));
                      if (h != old.grains.end())
                        p.history = a < c ? as_vector(h->second) : -as_vector(h->second);
                      pairs.push_back(p);
                    }
                }
        }

      wall_contacts.clear();
      for (unsigned int i = 0; i < n_local; ++i)
        {
          const double r_i = r_[i];
          for (unsigned int w = 0; w < walls.size(); ++w)
            if (Vector3 n; walls[w].distance(x[i], n) < r_i + skin)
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
  DEMSolver<dim>::compute_forces()
  {
    SectionTimer::Scope scope(context.timer, "dem: forces");
    if (law == "hertz")
      compute_forces_with<DEM::HertzMindlin>();
    else
      compute_forces_with<DEM::LinearSpringDashpot>();
  }



  template <int dim>
  template <typename Law>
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
                if ((x_[j] - x_[i]).norm_square() < reach * reach && (p.j_local || p.id_i < p.id_j))
                  ++n_contacts;
                continue;
              }
            const Vector3 d     = x_[j] - x_[i];
            const double  reach = r_[i] + r_[j];
            const double  d2    = d.norm_square();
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

    for (auto &c : wall_contacts)
      {
        const unsigned int i = c.grain;
        if (asleep_[i])
          continue;
        const Wall  &wall = walls[c.wall];
        Vector3      inward;
        const double overlap = r_[i] - wall.distance(x_[i], inward);
        if (overlap <= 0)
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



  template <int dim>
  std::unique_ptr<DEMSolver<dim>>
  DEMSolver<dim>::create(const SimulationContext<dim> &context, ParameterHandler &prm)
  {
    auto *particles = context.template find<ParticleSystem<dim>>();
    check_input(particles != nullptr,
                "`subsection DEM` is enabled, but the scene has no particles: set "
                "`Enabled = true` in `subsection Particles`.");
    auto dem = std::make_unique<DEMSolver<dim>>(context, *particles);
    dem->parse_parameters(prm);
    return dem;
  }



  template <int dim>
  void
  DEMSolver<dim>::advance(const Stage)
  {
    if (fixed_grains)
      return; // a fixed bed: nothing moves, nothing to integrate
    // Sub-steps of at most `Time step` within the simulation's step (the fluid's
    // step with `Coupling interval` > 1); the fluid force is held over them.
    const unsigned int n = std::max<unsigned int>(1,
                                                  static_cast<unsigned int>(std::ceil(
                                                    context.time.dt / time_step * (1 - 1e-9))));
    for (unsigned int s = 0; s < n; ++s)
      step(context.time.dt / n);
  }



  template <int dim>
  void
  DEMSolver<dim>::pack_ghost_values(const unsigned int k, double *out) const
  {
    const double *props = properties_of[k];
    const Vector3 x     = to3<dim>(*location_of[k]);
    for (unsigned int c = 0; c < 3; ++c)
      {
        out[c]     = x[c];
        out[3 + c] = props[velocity + c];
        out[6 + c] = props[omega + c];
      }
    out[9] = props[quiet];
  }



  template <int dim>
  void
  DEMSolver<dim>::setup_ghost_exchange()
  {
    // The ghosts as the ParticleHandler just sent them, and who owns each. Of the
    // ghosts (every grain in the ghost cells, a layer one fluid cell thick) only
    // those in a pair of the new list can touch a grain of this rank before the next
    // rebuild: only they are asked for in each step.
    const unsigned int n_ghosts = grains.size() - n_local;
    ghost_state.resize(ghost_values * n_ghosts);
    std::vector<char> in_a_pair(n_ghosts, 0);
    for (const auto &p : pairs)
      if (!p.j_local)
        in_a_pair[p.j - n_local] = 1;
    std::map<unsigned int, std::vector<types::particle_index>> wanted;
    std::map<unsigned int, std::vector<unsigned int>>          slots;
    for (unsigned int k = n_local; k < grains.size(); ++k)
      {
        pack_ghost_values(k, &ghost_state[ghost_values * (k - n_local)]);
        if (!in_a_pair[k - n_local])
          continue;
        const unsigned int owner = grains[k]->get_surrounding_cell()->subdomain_id();
        wanted[owner].push_back(grains[k]->get_id());
        slots[owner].push_back(k);
      }
    if (Utilities::MPI::n_mpi_processes(context.mpi_communicator) == 1)
      {
        AssertDimension(n_ghosts, 0);
        return;
      }
    if (ghost_communicator == MPI_COMM_NULL)
      ghost_communicator = Utilities::MPI::duplicate_communicator(context.mpi_communicator);
    receive_peers.clear();
    receive_slots.clear();
    for (auto &[rank, k] : slots)
      {
        receive_peers.push_back(rank);
        receive_slots.push_back(std::move(k));
      }
    // Each owner learns which of its grains each peer holds, in the peer's order.
    const auto asked = Utilities::MPI::some_to_some(context.mpi_communicator, wanted);
    std::unordered_map<types::particle_index, unsigned int> local_of;
    local_of.reserve(n_local);
    for (unsigned int k = 0; k < n_local; ++k)
      local_of[grains[k]->get_id()] = k;
    send_peers.clear();
    send_grains.clear();
    for (const auto &[rank, ids] : asked)
      {
        std::vector<unsigned int> which(ids.size());
        for (unsigned int j = 0; j < ids.size(); ++j)
          {
            const auto found = local_of.find(ids[j]);
            AssertThrow(found != local_of.end(),
                        ExcMessage("DEM ghost exchange: rank " + std::to_string(rank) +
                                   " holds grain " + std::to_string(ids[j]) +
                                   " as a ghost of this rank, which does not own it."));
            which[j] = found->second;
          }
        send_peers.push_back(rank);
        send_grains.push_back(std::move(which));
      }
    send_buffers.resize(send_peers.size());
    receive_buffers.resize(receive_peers.size());
    for (unsigned int p = 0; p < send_peers.size(); ++p)
      send_buffers[p].resize(ghost_values * send_grains[p].size());
    for (unsigned int p = 0; p < receive_peers.size(); ++p)
      receive_buffers[p].resize(ghost_values * receive_slots[p].size());
  }



  template <int dim>
  void
  DEMSolver<dim>::pack_next_ghost_values(const unsigned int k, double *out) const
  {
    // The state step() will give grain k at the start of the next step of length
    // dt_step: the same operations, so the same bits.
    const double *props = properties_of[k];
    if (sleeping && props[quiet] >= sleep_time)
      {
        pack_ghost_values(k, out);
        return;
      }
    const double h_rot = half_spin_kick(k, dt_step);
    Vector3      v;
    const auto   x = to3<dim>(from3<dim>(next_location(k, props, v)));
    for (unsigned int c = 0; c < 3; ++c)
      {
        out[c]     = x[c];
        out[3 + c] = v[c];
        out[6 + c] = props[omega + c] + h_rot * props[torque + c];
      }
    out[9] = props[quiet];
  }



  template <int dim>
  inline DEM::Vector3
  DEMSolver<dim>::next_location(const unsigned int k, const double *props, Vector3 &v) const
  {
    // step()'s first half kick and drift, in its operations (so in its bits)
    const double h = half_kick(k, props, dt_step);
    Vector3      x = to3<dim>(*location_of[k]);
    for (unsigned int c = 0; c < 3; ++c)
      {
        v[c] = props[velocity + c] + h * props[force + c];
        x[c] += dt_step * v[c];
      }
    return x;
  }



  template <int dim>
  void
  DEMSolver<dim>::check_early_ghost_state() const
  {
    // What was sent at the end of the last step must be what this step's drift gave
    // (the send buffers may be read while the sends are in flight).
    double now[ghost_values];
    for (unsigned int p = 0; p < send_peers.size(); ++p)
      for (unsigned int j = 0; j < send_grains[p].size(); ++j)
        {
          pack_ghost_values(send_grains[p][j], now);
          if (!std::equal(now, now + ghost_values, &send_buffers[p][ghost_values * j]))
            throw RunError("DEM (a bug): the ghost state sent at the end of step " +
                           std::to_string(context.time.step - 1) + " differs from the state step " +
                           std::to_string(context.time.step) + " gave grain " +
                           std::to_string(grains[send_grains[p][j]]->get_id()) + ".");
        }
  }



  template <int dim>
  void
  DEMSolver<dim>::cancel_ghost_exchange()
  {
    if (!ghost_exchange_pending)
      return;
    const int ierr = MPI_Waitall(ghost_requests.size(), ghost_requests.data(), MPI_STATUSES_IGNORE);
    AssertThrowMPI(ierr);
    ghost_exchange_pending = false;
  }



  template <int dim>
  void
  DEMSolver<dim>::begin_ghost_exchange(const bool next_step)
  {
    if (ghost_communicator == MPI_COMM_NULL)
      return; // one rank: no ghosts
    const int tag = 1;
    ghost_requests.resize(send_peers.size() + receive_peers.size());
    for (unsigned int p = 0; p < receive_peers.size(); ++p)
      {
        const int ierr = MPI_Irecv(receive_buffers[p].data(),
                                   receive_buffers[p].size(),
                                   MPI_DOUBLE,
                                   receive_peers[p],
                                   tag,
                                   ghost_communicator,
                                   &ghost_requests[p]);
        AssertThrowMPI(ierr);
      }
    for (unsigned int p = 0; p < send_peers.size(); ++p)
      {
        double *b = send_buffers[p].data();
        for (const unsigned int k : send_grains[p])
          {
            if (next_step)
              pack_next_ghost_values(k, b);
            else
              pack_ghost_values(k, b);
            b += ghost_values;
          }
        const int ierr = MPI_Isend(send_buffers[p].data(),
                                   send_buffers[p].size(),
                                   MPI_DOUBLE,
                                   send_peers[p],
                                   tag,
                                   ghost_communicator,
                                   &ghost_requests[receive_peers.size() + p]);
        AssertThrowMPI(ierr);
      }
    ghost_exchange_pending = true;
    early_ghost_dt         = next_step ? dt_step : -1;
  }



  template <int dim>
  void
  DEMSolver<dim>::end_ghost_exchange()
  {
    if (!ghost_exchange_pending)
      return; // none in flight (one rank, or the lists were just rebuilt)
    const int ierr = MPI_Waitall(ghost_requests.size(), ghost_requests.data(), MPI_STATUSES_IGNORE);
    AssertThrowMPI(ierr);
    ghost_exchange_pending = false;
    for (unsigned int p = 0; p < receive_peers.size(); ++p)
      {
        const double *b = receive_buffers[p].data();
        for (const unsigned int k : receive_slots[p])
          {
            std::copy(b, b + ghost_values, &ghost_state[ghost_values * (k - n_local)]);
            b += ghost_values;
          }
      }
  }



  template <int dim>
  inline double
  DEMSolver<dim>::half_spin_kick(const unsigned int k, const double dt) const
  {
    // dt / 2I of a solid sphere, I = m d^2 / 10 (m_ and r_ from the last rebuild)
    const double m = m_[k];
    const double d = 2 * r_[k];
    const double I = 0.1 * m * d * d;
    return 0.5 * dt / I;
  }



  template <int dim>
  inline double
  DEMSolver<dim>::half_kick(const unsigned int k, const double *props, const double dt) const
  {
    // with the coupling's virtual mass, the fluid carried along adds to the inertia
    const double m = m_[k];
    const double m_translation =
      added_mass != numbers::invalid_unsigned_int ? m + props[added_mass] : m;
    return 0.5 * dt / m_translation;
  }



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
    if (predicted_move >= 0 && predicted_dt == dt)
      max_move = std::sqrt(predicted_move);
    else
      max_move = std::sqrt(Utilities::MPI::max(max_move, context.mpi_communicator));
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
        double energy = 0;
        for (unsigned int k = 0; k < n_local; ++k)
          {
            // (m_ has the bits of rho pi d^3 / 6, and d = 2 r_ exactly)
            const double *props = properties_of[k];
            const double  d = 2 * r_[k], m = m_[k];
            const Vector3 v = slot(props, velocity), w = slot(props, omega);
            energy += 0.5 * m * (v * v) + 0.05 * m * d * d * (w * w);
          }
        energy = Utilities::MPI::sum(energy, context.mpi_communicator);
        if (energy < settle_energy && particles.handler().n_global_particles() > 0)
          {
            settled = true;
            write_bed_file();
          }
      }
  }



  template <int dim>
  void
  DEMSolver<dim>::write_bed_file() const
  {
    // id, diameter, x, v, omega of every grain, to rank 0
    std::vector<std::array<double, 11>> mine;
    for (unsigned int k = 0; k < n_local; ++k)
      {
        const auto    props = grains[k]->get_properties();
        const Vector3 x     = to3<dim>(grains[k]->get_location());
        mine.push_back({{double(grains[k]->get_id()),
                         props[diameter],
                         x[0],
                         x[1],
                         x[2],
                         props[velocity],
                         props[velocity + 1],
                         props[velocity + 2],
                         props[omega],
                         props[omega + 1],
                         props[omega + 2]}});
      }
    const auto all = Utilities::MPI::gather(context.mpi_communicator, mine, 0);
    if (Utilities::MPI::this_mpi_process(context.mpi_communicator) != 0)
      return;
    std::vector<std::array<double, 11>> bed;
    for (const auto &part : all)
      bed.insert(bed.end(), part.begin(), part.end());
    std::sort(bed.begin(), bed.end());
    Vector3 lo, hi;
    for (unsigned int d = 0; d < 3; ++d)
      {
        lo[d] = std::numeric_limits<double>::max();
        hi[d] = -lo[d];
      }
    for (const auto &g : bed)
      for (unsigned int d = 0; d < 3; ++d)
        {
          lo[d] = std::min(lo[d], g[2 + d] - 0.5 * g[1]);
          hi[d] = std::max(hi[d], g[2 + d] + 0.5 * g[1]);
        }
    const std::string name = context.output_directory + "/" + bed_file;
    std::ofstream     out(name + ".tmp");
    out << std::setprecision(17);
    out << "LIGGGHTS data file: the settled bed of a vofdem settle stage at t = "
        << context.time.time << " s (step " << context.time.step << ")\n\n"
        << bed.size() << " atoms\n1 atom types\n\n"
        << lo[0] << ' ' << hi[0] << " xlo xhi\n"
        << lo[1] << ' ' << hi[1] << " ylo yhi\n"
        << lo[2] << ' ' << hi[2] << " zlo zhi\n\nAtoms # granular: id type diameter "
        << "density x y z\n\n";
    for (const auto &g : bed)
      out << static_cast<unsigned long>(g[0]) + 1 << " 1 " << g[1] << ' ' << material.density << ' '
          << g[2] << ' ' << g[3] << ' ' << g[4] << '\n';
    out << "\nVelocities # id vx vy vz wx wy wz\n\n";
    for (const auto &g : bed)
      out << static_cast<unsigned long>(g[0]) + 1 << ' ' << g[5] << ' ' << g[6] << ' ' << g[7]
          << ' ' << g[8] << ' ' << g[9] << ' ' << g[10] << '\n';
    out.close();
    std::rename((name + ".tmp").c_str(), name.c_str());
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



  template <int dim>
  void
  DEMSolver<dim>::finish_mesh_change()
  {
    // The particle iterators changed: rebuild the lists (histories are kept by
    // id and handed over to whichever rank the grains went to).
    hand_over_to_all = true;
    rebuild();
  }



  template <int dim>
  void
  DEMSolver<dim>::prepare_for_serialization()
  {
    rebuild();
  }



  template <int dim>
  Tensor<1, 3>
  DEMSolver<dim>::up() const
  {
    double norm = 0;
    for (unsigned int c = 0; c < 3; ++c)
      norm += gravity[c] * gravity[c];
    norm = std::sqrt(norm);
    Tensor<1, 3> u;
    for (unsigned int c = 0; c < 3; ++c)
      u[c] = norm > 0 ? -gravity[c] / norm : (c == 2 ? 1. : 0.);
    return u;
  }



  template <int dim>
  std::vector<std::pair<Point<3>, Tensor<1, 3>>>
  DEMSolver<dim>::planes() const
  {
    std::vector<std::pair<Point<3>, Tensor<1, 3>>> result;
    for (const auto &[point, normal] : extra_planes)
      result.emplace_back(Point<3>(point), normal);
    return result;
  }



  template <int dim>
  void
  DEMSolver<dim>::find_coupling_slots()
  {
    // The slots through which the fluid acts on the grains, if a coupling set them: its
    // held force, and the drag's gamma and u_f for `Fluid forces in sub-steps = updated`.
    if (const FluidForceSlots *f = particles.fluid_force_slots())
      {
        fluid_force      = f->force;
        drag_coefficient = f->drag_coefficient;
        drag_velocity    = f->drag_velocity;
        added_mass       = f->added_mass;
      }
  }



  template <int dim>
  void
  DEMSolver<dim>::deserialize()
  {
    find_coupling_slots(); // (set_initial_conditions() does not run on resume)
    // The lists as they were after the checkpoint's own rebuild (which the
    // count already holds).
    pairs.clear();
    wall_contacts.clear();
    grains.clear();
    const auto count = n_rebuilds;
    rebuild();
    n_rebuilds = count;
  }



  template <int dim>
  std::string
  DEMSolver<dim>::save_state() const
  {
    Histories h;
    collect_histories(pairs, wall_contacts, h);
    // Each rank saves its own part; rank 0 writes the metadata, so gather them.
    const auto all = Utilities::MPI::gather(context.mpi_communicator, h, 0);
    Histories  merged;
    for (const auto &part : all)
      {
        merged.grains.insert(part.grains.begin(), part.grains.end());
        merged.walls.insert(part.walls.begin(), part.walls.end());
      }
    std::ostringstream            out;
    boost::archive::text_oarchive archive(out);
    archive << merged << n_rebuilds;
    return out.str();
  }



  template <int dim>
  void
  DEMSolver<dim>::load_state(const std::string &state)
  {
    // Keep the histories until the first rebuild after the particles are back.
    std::istringstream            in(state);
    boost::archive::text_iarchive archive(in);
    Histories                     h;
    archive >> h >> n_rebuilds;
    std::ostringstream            out;
    boost::archive::text_oarchive histories(out);
    histories << h;
    restored_state = out.str();
  }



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
        const double mass   = rho_p * numbers::PI * d * d * d / 6.;
        set[0][k]           = 0.5 * mass * v2;
        const Point<dim> &x = *location_of[k];
        for (unsigned int c = 0; c < dim; ++c)
          set[1 + c][k] = x[c];
        const Vector3 w = slot(props, omega);
        const double  I = 0.1 * rho * M_PI * d * d * d / 6 * d * d;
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
  bool
  DEMSolver<dim>::can_predict_move() const
  {
    // Not with a fluid (its force, drag and added mass are set between the steps), not
    // before the arrays of the grains are rebuilt, nor while grains are poured.
    return fluid_force == numbers::invalid_unsigned_int &&
           added_mass == numbers::invalid_unsigned_int &&
           drag_coefficient == numbers::invalid_unsigned_int && !fixed_grains && !needs_rebuild &&
           !particles.pouring();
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
        predicted_move = sums.largest(first + 7);
        predicted_dt   = dt_step;
      }
    else
      predicted_move = -1;
  }

  template class DEMSolver<2>;
  template class DEMSolver<3>;
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::DEMSolver, "dem", 10)
