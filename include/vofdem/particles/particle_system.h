// The grains: a deal.II ParticleHandler with named slots, insertion, motion, and loss accounting.
#pragma once

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <deal.II/grid/grid_tools_cache.h>

#include <deal.II/particles/particle_handler.h>

#include <vofdem/core/grid_sum.h>
#include <vofdem/core/physics.h>
#include <vofdem/core/pvd_record.h>
#include <vofdem/particles/property_layout.h>
#include <vofdem/particles/slots.h>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <vector>

namespace vofdem
{
  /** What happens to a particle at a boundary (the per-boundary `Particles` entry). */
  enum class ParticleBoundary
  {
    unset,
    wall,
    symmetry,
    outflow,
    /** A side of `Periodic boundaries`: the grain leaves into the partner side. */
    periodic
  };

  /**
   * Owns the Particles::ParticleHandler of the simulation. Every step the
   * global particle count is accounted for: particles leave only through
   * `outflow` boundaries and are counted in `particles_removed`; a particle
   * that crosses a wall is an error, and one that deal.II loses inside the
   * domain (9.4.1 can drop particles sitting on vertices, or ones that moved
   * past the ghost layer) is found again and re-inserted, or the run stops.
   */
  template <int dim>
  class ParticleSystem : public Physics<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** The per-boundary entry, declared in each `Boundary conditions` subsection. */
    static void
    declare_boundary_parameters(dealii::ParameterHandler &prm);

    /** Is `Enabled` set in `subsection Particles`? */
    static bool
    enabled(dealii::ParameterHandler &prm);

    ParticleSystem(const SimulationContext<dim> &context);

    void
    parse_parameters(dealii::ParameterHandler &prm);

    /** Modules add their slots here before initialize(). */
    PropertyLayout &
    layout()
    {
      return property_layout;
    }

    /** Fix the layout and attach the handler to the triangulation. */
    void
    initialize();

    /** Insert the particles of `subsection Insertion`. */
    void
    insert_initial_particles();

    std::string
    name() const override
    {
      return "particles";
    }

    double
    maximum_time_step() const override;

    /** `grain_motion` with `Motion = prescribed velocity`, else none. */
    std::vector<Stage>
    stages() const override;

    /** The prescribed motion over the step (midpoint rule). */
    void
    advance(const Stage stage) override;

    /** Every physics is built and has added its slots: initialize(). */
    void
    connect() override;

    /** insert_initial_particles(). */
    void
    start_new_run() override;

    /** `Particle weight` per particle and `Contact weight` per unit of cell work. */
    unsigned int
    partition_work(const dealii::TriaIterator<dealii::CellAccessor<dim, dim>> &cell,
                   const unsigned int status) const override;

    /** update_cell_work(). */
    void
    update_partition_work() override;

    std::vector<std::string>
    output_files() const override;

    void
    prepare_for_mesh_change() override;

    void
    finish_mesh_change() override;

    void
    prepare_for_serialization() override;

    void
    deserialize() override;

    std::string
    save_state() const override;

    void
    load_state(const std::string &state) override;

    void
    add_statistics(Statistics &statistics) override;

    /**
     * Statistics another physics (the DEM) reduces together with these, so that the
     * grains' whole row costs one `GridSums::reduce()` (two collectives) instead of one
     * per physics and column. `n_sets` sets follow this system's 1 + dim (kinetic
     * energy, coordinates); `fill` fills all of them, these first ones too, from the
     * provider's arrays of the local particles (replacing the loop over the handler:
     * kinetic energy 1/2 rho pi d^3 / 6 |v|^2 and the location, as add_statistics
     * defines them); `report` adds the provider's columns after this system's.
     */
    void
    set_statistics_provider(const unsigned int                                  n_sets,
                            std::function<void(GridSums &)>                     fill,
                            std::function<void(Statistics &, const GridSums &)> report);

    void
    write_output(const unsigned int index) override;

    /** Cell weight for load balancing: `base + per_particle * n` (step-68). */
    unsigned int
    n_particles_in_cell_or_children(
      const typename dealii::Triangulation<dim>::cell_iterator &cell,
      const typename dealii::Triangulation<dim>::CellStatus     status) const;

    /**
     * Work of the grains per locally owned active cell beyond their number (the DEM's
     * contacts), for the load-balancing weight: `f` fills a vector indexed by
     * `active_cell_index()` (sized by it). Set once by the physics that knows the work.
     */
    void
    set_cell_work_function(std::function<void(std::vector<unsigned int> &)> f);

    /** Ask the function of set_cell_work_function() for the present work (before a check or a mesh
     * change). */
    void
    update_cell_work();

    /** The work of update_cell_work() in this cell (its children if it is coarsened); 0 without.
     */
    unsigned int
    cell_work_in_cell_or_children(
      const typename dealii::Triangulation<dim>::cell_iterator &cell,
      const typename dealii::Triangulation<dim>::CellStatus     status) const;

    dealii::Particles::ParticleHandler<dim> &
    handler()
    {
      return particle_handler;
    }

    /** Set by the physics that computes the fluid's forces on the grains (the coupling),
        before initialize(). */
    void
    set_fluid_force_slots(const FluidForceSlots &slots)
    {
      fluid_slots     = slots;
      has_fluid_slots = true;
    }

    /** The slots of the fluid's action on the grains, or nullptr without a coupling. */
    const FluidForceSlots *
    fluid_force_slots() const
    {
      return has_fluid_slots ? &fluid_slots : nullptr;
    }

    /** What particles do at each boundary id. */
    const std::map<dealii::types::boundary_id, ParticleBoundary> &
    boundary_conditions() const
    {
      return boundary_types;
    }

    unsigned int
    velocity_slot() const
    {
      return velocity_index;
    }

    unsigned int
    diameter_slot() const
    {
      return diameter_index;
    }

    double
    particle_density() const
    {
      return density;
    }

    /** Let a physics (DEM) move the particles: no prescribed motion then. */
    bool
    has_prescribed_motion() const
    {
      return motion == "prescribed velocity";
    }

    const dealii::Particles::ParticleHandler<dim> &
    handler() const
    {
      return particle_handler;
    }

    /**
     * Pour the next batch of `Method = region` with a `Pouring rate` if it is
     * due at the current time: returns how many grains were inserted (then
     * every particle iterator is invalid). The DEM calls it once per step.
     */
    unsigned long long
    pour();

    /** Is there still something to pour? */
    bool
    pouring() const
    {
      return pour_rate > 0 && n_poured < region_count;
    }

    /** `Diameter` of `subsection Particles` (m). */
    double
    nominal_diameter() const
    {
      return diameter;
    }

    /** The largest diameter the scene inserts (the DEM's neighbour reach and dt checks). */
    double
    largest_diameter() const
    {
      return d_largest;
    }

    double
    smallest_diameter() const
    {
      return d_smallest;
    }

    /**
     * Sort the particles into cells after they moved, re-insert particles
     * that deal.II lost inside the domain, and check the global count.
     * `what` says in the error message what moved them.
     */
    void
    sort_and_account(const std::string &what);

  private:
    void
    on_particle_lost(const typename dealii::Particles::ParticleIterator<dim>         &particle,
                     const typename dealii::Triangulation<dim>::active_cell_iterator &cell);

    void
    update_bounding_boxes();

    /**
     * Insert `points` (given on rank 0 only) and let `init(particle, k)` set
     * the properties of the particle made from points[k] on its owner.
     */
    void
    insert_from_root(const std::vector<dealii::Point<dim>>         &points,
                     const std::function<void(dealii::Particles::ParticleAccessor<dim> &,
                                              const unsigned int)> &init);

    void
    check_count(const std::string &what, const unsigned long long n_before);

    /** Velocity and diameter of the particle made from insertion point k. */
    void
    initialize_inserted(dealii::Particles::ParticleAccessor<dim> &particle, const unsigned int k);

    /** A diameter of `Diameter distribution`. */
    double
    draw_diameter();

    /**
     * Grains for the region box: up to `n_wanted` (or, if 0, to the volume
     * fraction), none overlapping the `existing` grains (x, y, z, r) or the
     * walls. Every rank computes the same (same random state); `positions`
     * and `diameters` are filled on rank 0 only. Returns how many fitted.
     */
    unsigned long long
    fill_region(const unsigned long long                  n_wanted,
                const std::vector<std::array<double, 4>> &existing,
                const bool                                must_fit);

    /** Does a sphere of radius r at p lie inside the mesh's box and outside its solid cylinders? */
    bool
    sphere_in_domain(const dealii::Point<dim> &p, const double r) const;

    SimulationContext<dim> context;
    /** Vertex-to-cell map for classifying lost particles; rebuilt after mesh changes. */
    dealii::GridTools::Cache<dim>           cache;
    PropertyLayout                          property_layout;
    dealii::Particles::ParticleHandler<dim> particle_handler;

    // parameters
    std::string                     insertion_method;
    std::vector<dealii::Point<dim>> insertion_points;
    /** Per inserted point (file insertion): dim velocity components. */
    std::vector<double>                                    insertion_velocities;
    double                                                 diameter = 1e-3;
    double                                                 density  = 2500;
    std::string                                            motion;
    FluidForceSlots                                        fluid_slots;
    bool                                                   has_fluid_slots = false;
    std::unique_ptr<dealii::FunctionParser<dim>>           velocity_function;
    double                                                 cfl = 0.5;
    std::map<dealii::types::boundary_id, ParticleBoundary> boundary_types;
    std::string                                            diameter_distribution = "constant";
    double                                                 diameter_spread       = 0;
    double                                                 d_largest = 0, d_smallest = 0;
    /** Per inserted point (region or file insertion): its diameter. */
    std::vector<double> insertion_diameters;
    /** Per inserted point (file insertion): its material; else `Material` for all. */
    std::vector<int> insertion_materials;
    int              insertion_material = 0;

    // region insertion and pouring
    dealii::Point<dim> region_lower, region_upper;
    double             region_fraction = 0;
    std::string        placement       = "lattice";
    double             jitter          = 0;
    double             pour_rate       = 0;
    double             pour_interval   = 0.01;
    /** Grains to insert in all (pouring: the total to pour). */
    unsigned long long region_count = 0;
    unsigned long long n_poured     = 0;
    double             next_pour    = 0;
    std::mt19937_64    rng;
    dealii::Point<dim> domain_lower, domain_upper;

    // slots
    unsigned int velocity_index = 0;
    unsigned int diameter_index = 0;
    /** The DEM's `material` slot, if there is one. */
    unsigned int material_index = dealii::numbers::invalid_unsigned_int;

    // accounting
    unsigned long long                                 n_removed_total = 0;
    unsigned long long                                 n_removed_now   = 0;
    unsigned long long                                 n_reinserted    = 0;
    std::vector<std::string>                           leaks;
    std::vector<dealii::Point<dim>>                    stray_positions;
    std::vector<std::vector<double>>                   stray_properties;
    std::vector<dealii::types::particle_index>         stray_ids;
    std::vector<std::vector<dealii::BoundingBox<dim>>> global_bounding_boxes;
    unsigned long long                                 expected_count = 0;
    /** See set_cell_work_function(). */
    std::function<void(std::vector<unsigned int> &)> cell_work_function;
    std::vector<unsigned int>                        cell_work;
    double                                           minimum_cell_size = 0;

    PvdRecord pvd;

    // the terms of the statistics sums: kinetic energy, then the coordinates, then the
    // provider's sets
    GridSums                                            statistic_sums{1 + dim};
    std::function<void(GridSums &)>                     statistics_fill;
    std::function<void(Statistics &, const GridSums &)> statistics_report;
  };
} // namespace vofdem
