// The interface every physics implements: its lifecycle inside Simulation<dim>.
#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/types.h>

#include <vofdem/core/time_state.h>

#include <limits>
#include <string>
#include <vector>

namespace dealii
{
  template <int dim, int spacedim>
  class DataOut;
  template <int dim, int spacedim>
  class Mapping;
  template <int dim, int spacedim>
  class CellAccessor;
  template <typename Accessor>
  class TriaIterator;
  namespace parallel
  {
    namespace distributed
    {
      template <int dim, int spacedim>
      class Triangulation;
    }
  } // namespace parallel
} // namespace dealii

namespace vofdem
{
  class Statistics;
  class SectionTimer;
  struct BoundaryInfo;
  template <int dim>
  class Physics;

  /**
   * The stages of one coupled step (DESIGN.md), in the order Simulation<dim>::run() calls
   * them. A physics takes part in the stages it names in Physics::stages(); no two physics
   * share a stage, so no result depends on the order in which they were built.
   */
  enum class Stage : unsigned int
  {
    /** alpha_f and the cell-averaged grain velocity <u_p> from the grains of the last step
        (seed eqs. 3-6 need both). */
    void_fraction,
    /** The water phase fraction alpha_1 (eq. 3) and the mixture properties. */
    free_surface,
    /** The turbulent viscosity mu_t (eq. 5's mu_eff = mu_f + mu_t). */
    turbulence,
    /** Navier-Stokes (eqs. 4-5), with the exchange R_pf (eq. 6). */
    fluid,
    /** The fluid forces on every grain, from the fluid just solved (Table 1, eqs. 7-13). */
    grain_forces,
    /** The grains move to the new time: DEM sub-steps, or a prescribed motion. */
    grain_motion
  };

  /** Number of stages. */
  constexpr unsigned int n_stages = static_cast<unsigned int>(Stage::grain_motion) + 1;

  /** The stage's name, for messages. */
  const char *
  stage_name(const Stage stage);

  /** `subsection Load balancing`'s weights, which the physics with partition work read. */
  struct PartitionWeights
  {
    unsigned int cell     = 100;
    unsigned int particle = 10;
    unsigned int contact  = 0;
  };

  /** What a physics may use of the simulation that owns it. */
  template <int dim>
  struct SimulationContext
  {
    MPI_Comm                                                mpi_communicator;
    dealii::parallel::distributed::Triangulation<dim, dim> &triangulation;
    const dealii::Mapping<dim, dim>                        &mapping;
    const TimeState                                        &time;
    const BoundaryInfo                                     &boundaries;
    SectionTimer                                           &timer;
    unsigned int                                            random_seed;
    std::string                                             output_directory;
    /** `Write particles` of `subsection Output`. */
    bool write_particles = true;
    /** The finest level adaptive refinement may reach, or -1 without adaptivity. */
    int                     finest_level = -1;
    const PartitionWeights &partition_weights;
    /** Every physics of the scene built so far, in the order they were built (owned by
        Simulation<dim>; a physics built later is seen by one built earlier once the
        scene is complete, i.e. from Physics::connect() on). */
    const std::vector<Physics<dim> *> &physics;

    /** The physics of type T (or derived from it), or nullptr if the scene has none. The
        caller includes T's header; the core knows no physics. */
    template <class T>
    T *
    find() const
    {
      for (auto *p : physics)
        if (auto *t = dynamic_cast<T *>(p))
          return t;
      return nullptr;
    }
  };

  /**
   * The lifecycle of a physics, called by Simulation<dim> in this order:
   * connect() once every physics of the scene is built; setup_dofs() once the
   * mesh exists; start_new_run() and set_initial_conditions(); then per step
   * maximum_time_step(), advance(stage) for each of its stages() in the order
   * of Stage, add_statistics(); around every mesh change (refinement,
   * repartition) prepare_for_mesh_change() and, after it, finish_mesh_change()
   * (which must redo setup_dofs() and transfer the state); around checkpoints
   * prepare_for_serialization() / deserialize() and save_state() / load_state()
   * for what is not a field.
   *
   * A physics registers itself with VOFDEM_REGISTER_PHYSICS (physics_registry.h)
   * from its own .cc file: the core includes no physics header.
   */
  template <int dim>
  class Physics
  {
  public:
    virtual ~Physics() = default;

    /** Short unique name: used in messages and as the key of its state in checkpoints. */
    virtual std::string
    name() const = 0;

    virtual void
    setup_dofs()
    {}

    virtual void
    set_initial_conditions()
    {}

    /** Largest stable dt for the next step (CFL, contact time...). */
    virtual double
    maximum_time_step() const
    {
      return std::numeric_limits<double>::max();
    }

    /** The stages of the coupled step this physics takes part in (none: it only
        follows the mesh, like a field given at t = 0). */
    virtual std::vector<Stage>
    stages() const
    {
      return {};
    }

    /** Its part of `stage` in the step from time.time - time.dt to time.time. */
    virtual void
    advance(const Stage /*stage*/)
    {}

    /** Once every physics of the scene is built (find partners with
        SimulationContext::find(), attach to them); before setup_dofs(). */
    virtual void
    connect()
    {}

    /** Once at the start of a new run (not on resume), before set_initial_conditions():
        what happens once, like the insertion of the initial grains. */
    virtual void
    start_new_run()
    {}

    /** Work in `cell` beyond `Cell weight` for the partition (its grains, their
        contacts). `status` is the Triangulation's CellStatus as an integer. */
    virtual unsigned int
    partition_work(const dealii::TriaIterator<dealii::CellAccessor<dim, dim>> & /*cell*/,
                   const unsigned int /*status*/) const
    {
      return 0;
    }

    /** Before the partition's weights are asked for (a repartition, a mesh change, a
        measurement of the imbalance). */
    virtual void
    update_partition_work()
    {}

    virtual void
    prepare_for_mesh_change()
    {}

    virtual void
    finish_mesh_change()
    {}

    /** Attach fields and particles to the triangulation before it is saved. */
    virtual void
    prepare_for_serialization()
    {}

    /** Restore fields and particles after the triangulation was loaded. */
    virtual void
    deserialize()
    {}

    /** State that is not attached to the mesh (histories, counters). */
    virtual std::string
    save_state() const
    {
      return {};
    }

    virtual void
    load_state(const std::string &)
    {}

    virtual void
    add_statistics(Statistics &)
    {}

    /**
     * Has this physics reached the end of its stage (the DEM's settle stage)?
     * The run then stops after this step, with a checkpoint. The same on every rank.
     */
    virtual bool
    finished() const
    {
      return false;
    }

    /** What finished() tested, for the message that ends the run. */
    virtual std::string
    finish_condition() const
    {
      return "end of the stage of `" + name() + "`";
    }

    /** The files of its own that the last output wrote (for the closing line). */
    virtual std::vector<std::string>
    output_files() const
    {
      return {};
    }

    virtual void
    add_data_vectors(dealii::DataOut<dim, dim> &) const
    {}

    /** Output of its own (e.g. particles), numbered like the field output. */
    virtual void
    write_output(const unsigned int /*index*/)
    {}

    virtual dealii::types::global_dof_index
    n_dofs() const
    {
      return 0;
    }
  };
} // namespace vofdem
