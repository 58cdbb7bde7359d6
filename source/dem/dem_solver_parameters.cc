// DEMSolver<dim>: the entries of `subsection DEM`, declared and parsed (materials and
// their pairs, walls, the time step against the contact time, the settle stage).

#include <vofdem/core/input_error.h>
#include <vofdem/core/parameters.h>
#include <vofdem/particles/particle_system.h>

#include "dem_solver_tools.h"
#include <cstdlib>
#include <string>
#include <vector>

namespace vofdem
{
  using namespace dealii;
  using namespace DEM::internal;
  using DEM::Vector3;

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
                      "kinetic energy (J; which one: `Settle energy`) is below this, after "
                      "`Settle minimum time` and when pouring is done; the run then writes a "
                      "checkpoint and `Bed file`. 0: no settle stage.");
    prm.declare_entry("Settle energy",
                      "translational and rotational",
                      Patterns::Selection("translational and rotational|translational"),
                      "The energy of `Settle kinetic energy`: `translational` leaves out the "
                      "spin of rattlers (grains caged by their neighbours without a contact, "
                      "which keep the spin of their last collision for ever in a DEM without "
                      "fluid: a large bed may never settle on the sum).");
    prm.declare_entry("Settle damping",
                      "0",
                      Patterns::Double(0.),
                      "Settle stage: a drag -m c v on every grain (c in 1/s; 0: none), which "
                      "takes the ringing out of a deep bed of soft contacts (the grains' "
                      "translational energy then falls as exp(-2 c t)); it also caps the "
                      "pour's speed at g / c. Only with `Settle kinetic energy` > 0.");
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
    prm.declare_entry("Overlap limit",
                      "0.25",
                      Patterns::Double(0.),
                      "The run stops when two grains, or a grain and a wall, overlap by more "
                      "than this fraction of the smallest grain diameter: contacts too stiff "
                      "for the time step (the check of `Contact time fraction` passed with a "
                      "`Characteristic velocity` below the real impact speed). 0: no limit.");
    prm.declare_entry("Skin",
                      "5e-4",
                      Patterns::Double(0.),
                      "Neighbour-list skin (m): lists are rebuilt when a grain moved skin/2.");
    prm.leave_subsection();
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
          double v = 0;
          check_input(parse_number(text, v),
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
    overlap_limit             = prm.get_double("Overlap limit");
    sleeping                  = prm.get_bool("Sleeping");
    sleep_velocity            = prm.get_double("Sleep velocity");
    sleep_force               = prm.get_double("Sleep force");
    sleep_time                = prm.get_double("Sleep time");
    settle_energy             = prm.get_double("Settle kinetic energy");
    settle_time               = prm.get_double("Settle minimum time");
    settle_damping            = prm.get_double("Settle damping");
    check_input(settle_damping == 0 || settle_energy > 0,
                "`Settle damping` in `" + where +
                  "` acts in the settle stage only: set `Settle kinetic energy` > 0 too, or "
                  "`Settle damping = 0`.");
    settle_translational = prm.get("Settle energy") == "translational";
    bed_file             = prm.get("Bed file");
    fixed_grains         = prm.get_bool("Fixed grains");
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
    for (const auto &mp : pairs_table)
      check_time_step(law,
                      mp,
                      material.density,
                      particles.nominal_diameter(),
                      time_step,
                      contact_fraction,
                      "grains of `Diameter`");

    find_walls();
  }



  template void
  DEMSolver<2>::declare_parameters(ParameterHandler &);
  template void
  DEMSolver<3>::declare_parameters(ParameterHandler &);
  template void
  DEMSolver<2>::parse_parameters(ParameterHandler &);
  template void
  DEMSolver<3>::parse_parameters(ParameterHandler &);
} // namespace vofdem
