// The DEM: soft-sphere grains on the simulation's ParticleHandler, moved by velocity Verlet
// under gravity, contacts (Verlet half-lists from bins independent of the fluid cells) and
// planar walls.
#pragma once

#include <mpi.h>

#include <deal.II/base/parameter_handler.h>

#include <deal.II/particles/particle_iterator.h>

#include <vofdem/core/grid_sum.h>
#include <vofdem/core/physics.h>
#include <vofdem/dem/contact_laws.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace vofdem
{
  template <int dim>
  class ParticleSystem;

  /**
   * `subsection DEM`. 3D only. Newton's third law is used within a rank (half
   * lists); a pair of a local and a ghost grain is computed on both ranks, each
   * for its own grain, with its own copy of the tangential history.
   */
  template <int dim>
  class DEMSolver : public Physics<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    static bool
    enabled(dealii::ParameterHandler &prm);

    /** Adds the DEM's property slots to `particles`, which must not be initialised yet. */
    DEMSolver(const SimulationContext<dim> &context, ParticleSystem<dim> &particles);

    ~DEMSolver() override;

    void
    parse_parameters(dealii::ParameterHandler &prm);

    std::string
    name() const override
    {
      return "dem";
    }

    void
    set_initial_conditions() override;

    /** The DEM sub-cycles within a step of the fluid of `n` of its own steps (set by the
        coupling, which owns `Coupling interval`). */
    void
    set_steps_per_fluid_step(const unsigned int n)
    {
      coupling_interval = n;
    }

    /** Its own step (s). */
    double
    dem_time_step() const
    {
      return time_step;
    }

    /** g of `subsection DEM` (m/s^2). */
    const dealii::Tensor<1, 3> &
    gravity_vector() const
    {
      return gravity;
    }

    /** Against the DEM's gravity (for a bed's height), or +z without gravity. */
    dealii::Tensor<1, 3>
    up() const;

    /** The planes of `Planes` (a point and the normal into the domain), where the
        coupling's kernels stop too. */
    std::vector<std::pair<dealii::Point<3>, dealii::Tensor<1, 3>>>
    planes() const;

    /** `Time step` times the coupling interval (the DEM sub-cycles within the fluid's step). */
    double
    maximum_time_step() const override
    {
      // A fixed bed does not limit the step.
      return fixed_grains ? std::numeric_limits<double>::max() : time_step * coupling_interval;
    }

    /** The grains, which it needs: an InputError without them. */
    static std::unique_ptr<DEMSolver<dim>>
    create(const SimulationContext<dim> &context, dealii::ParameterHandler &prm);

    std::vector<Stage>
    stages() const override
    {
      return {Stage::grain_motion};
    }

    /** Sub-steps of at most `Time step` up to the new time. */
    void
    advance(const Stage stage) override;

    void
    finish_mesh_change() override;

    /**
     * Rebuild the lists before a checkpoint, so that a resumed run, which
     * rebuilds after loading, continues with the very same lists.
     */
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

    bool
    finished() const override
    {
      return settled;
    }

    std::string
    finish_condition() const override
    {
      return "settle condition of `subsection DEM`";
    }

  private:
    struct Pair
    {
      unsigned int                  i, j;       // indices into `grains`
      dealii::types::particle_index id_i, id_j; // their ids, to carry the history
      bool                          j_local;    // j is owned here: apply the reaction too
      /** The periodic image of j in contact with i: periodic_shift[image] is added to x_j
          (image 13 = none: no shift). Fits the padding after j_local. */
      std::uint8_t image = 13;
      DEM::Vector3 history; // tangential spring
    };

    /**
     * A wall of the DEM: an infinite plane (a flat boundary, or one plane of a
     * boundary made of several) or a circular cylinder (a curved boundary
     * whose exact shape the mesh generator gives, such as the weir).
     */
    struct Wall
    {
      DEM::Vector3 point;           // on the plane, or on the cylinder's axis
      DEM::Vector3 normal;          // plane: unit, into the domain
      DEM::Vector3 axis;            // cylinder: unit axis
      double       radius   = 0;    // cylinder radius; 0 for a plane
      double       side     = 1;    // cylinder: +1 if the grains are outside it, -1 inside
      bool         friction = true; // wall (true) or symmetry (false)
      unsigned int boundary = 0;
      /** A bounded plane: the rectangle point +- e1 t1 +- e2 t2 (a face patch of a boundary
          that is not convex, such as the floor and walls of a pit). */
      bool         bounded = false;
      DEM::Vector3 t1, t2;
      double       e1 = 0, e2 = 0;

      /** Distance of x from the surface, positive in the domain; `n` = unit normal into the domain.
       */
      double
      distance(const DEM::Vector3 &x, DEM::Vector3 &n) const
      {
        bool edge;
        return distance(x, n, edge);
      }

      /** For the neighbour lists: a bounded plane's Euclidean distance to its rectangle
          (it may become the nearest when the grain moves within the skin), else distance. */
      double
      reach(const DEM::Vector3 &x) const
      {
        DEM::Vector3 n;
        if (!bounded)
          return distance(x, n);
        const DEM::Vector3 q = x - point;
        return (q - std::clamp(q * t1, -e1, e1) * t1 - std::clamp(q * t2, -e2, e2) * t2).norm();
      }

      /** The same; for a bounded plane, `edge` tells whether the nearest point is on its
          rim (then n points from it to x), and a point behind its plane beyond the rim is
          far (another patch of the boundary is nearer). */
      double
      distance(const DEM::Vector3 &x, DEM::Vector3 &n, bool &edge) const
      {
        edge = false;
        if (bounded)
          {
            const DEM::Vector3 q  = x - point;
            const double       h  = q * normal;
            const double       s1 = q * t1, s2 = q * t2;
            const double       c1 = std::clamp(s1, -e1, e1), c2 = std::clamp(s2, -e2, e2);
            n = normal;
            if (c1 == s1 && c2 == s2)
              return h;
            if (h <= 0)
              return 1e30;
            edge                   = true;
            const DEM::Vector3 d   = q - c1 * t1 - c2 * t2;
            const double       rho = d.norm();
            n                      = (1 / rho) * d;
            return rho;
          }
        if (radius == 0)
          {
            n = normal;
            return (x - point) * normal;
          }
        DEM::Vector3 q = x - point;
        q -= (q * axis) * axis;
        const double rho = q.norm();
        n                = (side / rho) * q;
        return side * (rho - radius);
      }
    };

    struct WallContact
    {
      unsigned int                  grain, wall;
      dealii::types::particle_index id;
      DEM::Vector3                  history;
    };

    /** The contacts of the local grains per active cell (the load-balancing work). */
    void
    count_contacts_per_cell(std::vector<unsigned int> &work) const;

    void
    find_walls();

    /** The boundary `id` (not convex) as bounded planes: the rectangles its coarse faces
        tile in each of its planes; `why` says what does not fit, if anything. */
    std::vector<Wall>
    bounded_patches(const dealii::types::boundary_id id,
                    const bool                       friction,
                    const double                     tolerance,
                    std::string                     &why) const;

    /** The slots of the coupling's force and drag, if it added them. */
    void
    find_coupling_slots();

    /** Sort, exchange ghosts, rebuild the bins and the pair list, carry the histories. */
    void
    rebuild();

    void
    compute_forces();

    /** One velocity-Verlet step of length dt. */
    void
    step(const double dt);

    template <typename Law, bool periodic>
    void
    compute_forces_with();

    SimulationContext<dim> context;
    ParticleSystem<dim>   &particles;

    // parameters
    std::string       law;
    DEM::Material     material;
    DEM::MaterialPair pair;
    /** Materials: pair table (row-major), and the grain-wall and grain-symmetry pairs. */
    unsigned int                   n_materials   = 1;
    unsigned int                   wall_material = 0;
    std::vector<DEM::MaterialPair> pairs_table, wall_pairs, symmetry_pairs;
    DEM::Vector3                   gravity;
    double                         time_step         = 1e-5;
    double                         dt_step           = 1e-5; // of the current sub-step
    unsigned int                   coupling_interval = 1;
    /** Slot of the force of the fluid (set by the coupling), or invalid. */
    unsigned int fluid_force = dealii::numbers::invalid_unsigned_int;
    /** Slots of the drag's gamma and u_f for drag updated in every sub-step, or invalid. */
    unsigned int drag_coefficient = dealii::numbers::invalid_unsigned_int;
    unsigned int drag_velocity    = dealii::numbers::invalid_unsigned_int;
    /** Slot of the coupling's virtual mass C rho V_p (kg), or invalid. */
    unsigned int added_mass       = dealii::numbers::invalid_unsigned_int;
    double       skin             = 5e-4;
    double       contact_fraction = 0.2;
    /** `Overlap limit` (a fraction of d_min, 0: none) and the smallest diameter of the
        grains inserted so far (m). */
    double      overlap_limit        = 0.25;
    double      smallest_diameter    = 0;
    double      settle_energy        = 0; // J; 0: no settle stage
    double      settle_time          = 0;
    bool        settle_translational = false; // `Settle energy = translational`
    double      settle_damping       = 0;     // `Settle damping` (1/s)
    std::string bed_file;
    bool        fixed_grains = false;
    /** `Planes`: a point and the unit normal towards the grains. */
    std::vector<std::pair<DEM::Vector3, DEM::Vector3>> extra_planes;
    bool                                               settled = false;

    /** Write the grains to `bed_file` in the output folder (LIGGGHTS data format). */
    void
    write_bed_file() const;

    // slots
    unsigned int velocity = 0, omega = 0, force = 0, torque = 0, diameter = 0, quiet = 0,
                 material_slot = 0;

    // sleeping grains
    bool   sleeping       = false;
    double sleep_velocity = 1e-3;
    double sleep_force    = 0.05;
    double sleep_time     = 0.01;

    // the grains this rank sees: locally owned first, then ghosts
    std::vector<dealii::Particles::ParticleIterator<dim>> grains;
    unsigned int                                          n_local = 0;
    // each grain's properties and location in the property pool (set by rebuild())
    std::vector<double *>             properties_of;
    std::vector<dealii::Point<dim> *> location_of;
    std::vector<DEM::Vector3>         position_at_rebuild;
    std::vector<Pair>                 pairs;
    std::vector<Wall>                 walls;
    std::vector<WallContact>          wall_contacts;
    bool                              needs_rebuild = true;
    /** Ids of the locally owned grains at the last rebuild, sorted (MPI history hand-over). */
    std::vector<dealii::types::particle_index> local_ids;
    bool                                       hand_over_to_all = false;
    /** Contiguous copies of the grain state for the contact loop (reused, no allocation). */
    std::vector<DEM::Vector3> x_, v_, w_, f_, t_;
    std::vector<double>       r_, m_;
    std::vector<char>         asleep_, wake_;
    std::vector<unsigned int> mat_;
    /** Histories from a checkpoint, for the first rebuild after it. */
    std::string restored_state;
    /**
     * Between two rebuilds the ghosts' changing state (position, velocity, angular velocity,
     * rest time: ghost_values doubles each) comes from exchange_ghost_state(), not from
     * ParticleHandler::update_ghost_particles(), which sends every property, the reference
     * location and the id of every ghost. Per peer rank: the local grains it holds as ghosts
     * (send), the ghost slots it fills here (receive), their buffers.
     */
    static constexpr unsigned int          ghost_values = 10;
    std::vector<unsigned int>              send_peers, receive_peers;
    std::vector<std::vector<unsigned int>> send_grains, receive_slots;
    std::vector<std::vector<double>>       send_buffers, receive_buffers;
    /** The state of ghost k - n_local at ghost_values * (k - n_local). */
    std::vector<double> ghost_state;
    /** A duplicate of the simulation's communicator for these messages. */
    MPI_Comm ghost_communicator = MPI_COMM_NULL;

    /** The peers and their lists, after the ParticleHandler's ghost exchange (collective). */
    void
    setup_ghost_exchange();

    /** The ghost_values doubles of grain k's changing state (x, v, omega, rest time). */
    void
    pack_ghost_values(const unsigned int k, double *out) const;

    /**
     * Send the state of the local grains others hold as ghosts and post the receives of
     * ours (non-blocking: the forces of the pairs of two local grains are computed
     * meanwhile); end_ghost_exchange() waits for them and fills ghost_state.
     */
    void
    begin_ghost_exchange(const bool next_step = false);
    /**
     * With `next_step`, begin_ghost_exchange() sends the state the grains will have at
     * the start of the next step (at the end of a step, with the statistics, when the
     * move is predictable): this step length, or -1.
     */
    double early_ghost_dt = -1;
    /** The ghost_values doubles of grain k at the start of the next step of length dt_step. */
    void
    pack_next_ghost_values(const unsigned int k, double *out) const;
    /**
     * Where an awake grain k will be after the next step's drift (step length dt_step),
     * and its velocity then (`v`): the predicted move and the early ghost state.
     */
    DEM::Vector3
    next_location(const unsigned int k, const double *props, DEM::Vector3 &v) const;
    /** RunError unless the early ghost state sent is the state the step gave (every 64 steps). */
    void
    check_early_ghost_state() const;
    /** Complete an exchange in flight and drop what it brought. */
    void
    cancel_ghost_exchange();
    void
                             end_ghost_exchange();
    std::vector<MPI_Request> ghost_requests;
    bool                     ghost_exchange_pending = false;
    /** pairs[0, n_local_pairs) are of two local grains, the rest with a ghost. */
    std::size_t n_local_pairs = 0;

    // statistics of the last force computation
    unsigned long long n_contacts  = 0;
    double             max_overlap = 0;
    unsigned long long n_rebuilds  = 0;
    unsigned long long n_asleep    = 0;

    // the terms of the statistics sums: rotational energy, then the velocity components
    /** Sets this solver adds to the particle system's statistics sums. */
    static constexpr unsigned int n_statistic_sets = 8;
    /**
     * The largest squared distance from its place at the last rebuild that a grain will
     * have after the next step's drift, over all ranks, computed with the statistics (the
     * drift x + dt (v + dt F / 2m) is known at the end of a step): the next step then
     * decides on a rebuild without a collective of its own. Negative when not known
     * (a coupled scene, whose fluid forces and added mass change between the steps).
     */
    double predicted_move = -1;
    /** The largest overlap over all ranks with predicted_move (the statistics' max_overlap). */
    double predicted_overlap = 0;
    /** Stop the run if `overlap` (m, over all ranks) exceeds `Overlap limit`. */
    void
    check_overlap(const double overlap) const;
    /** The step the prediction is for. */
    double predicted_dt = 0;
    /** Whether the statistics predict the next step's largest move (the same on all ranks). */
    bool
    can_predict_move() const;
    /** dt / 2m of local grain k (m with the added mass): half a velocity Verlet kick is
     * v += half_kick() F, the same bits in step() and in the move's prediction. */
    double
    half_kick(unsigned int k, const double *props, double dt) const;
    /** dt / 2I of local grain k: half a kick of the spin is omega += half_spin_kick() T
     * (the same bits in step() and in the early ghost state). */
    double
    half_spin_kick(unsigned int k, double dt) const;
    void
    fill_statistics(GridSums &sums);
    void
    report_statistics(Statistics &statistics, const GridSums &sums);

    /** The 27 shifts of the periodic images (x, y, z each -1, 0, +1 periods; index
        9 (k_z + 1) + 3 (k_y + 1) + (k_x + 1)), zero along axes that are not periodic. */
    std::array<DEM::Vector3, 27> periodic_shift;
    /** Does some pair of the lists touch through a periodic boundary (image != 13)? Then
        the force loop adds the shifts (a loop of its own: the plain one stays as fast). */
    bool periodic_pairs = false;
  };
} // namespace vofdem
