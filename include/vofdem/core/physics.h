// The interface every physics implements: its lifecycle inside Simulation<dim>.
#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/types.h>

#include <vofdem/core/time_state.h>

#include <limits>
#include <string>

namespace dealii
{
  template <int dim, int spacedim>
  class DataOut;
  template <int dim, int spacedim>
  class Mapping;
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
  class ParticleSystem;
  template <int dim>
  class FluidSolver;
  template <int dim>
  class PhaseFraction;
  template <int dim>
  class VoidFraction;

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
    /** The grains, or nullptr if the scene has none. */
    ParticleSystem<dim> *particles = nullptr;
    /** The fluid, or nullptr if the scene has none. */
    FluidSolver<dim> *fluid = nullptr;
    /** The water phase fraction (VOF), or nullptr if the scene has none. */
    PhaseFraction<dim> *phase_fraction = nullptr;
    /** The coupling's void fraction, or nullptr if the scene has none. */
    VoidFraction<dim> *void_fraction = nullptr;
  };

  /**
   * The lifecycle of a physics, called by Simulation<dim> in this order:
   * setup_dofs() once the mesh exists; set_initial_conditions(); then per
   * step maximum_time_step(), advance(), add_statistics(); around every mesh
   * change (refinement, repartition) prepare_for_mesh_change() and, after it,
   * finish_mesh_change() (which must redo setup_dofs() and transfer the
   * state); around checkpoints prepare_for_serialization() / deserialize()
   * and save_state() / load_state() for what is not a field.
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

    /** Advance the state from time.time - time.dt to time.time. */
    virtual void
    advance()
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
