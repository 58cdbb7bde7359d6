// Simulation<dim>: owns the mesh, the physics and the particles, and runs the time loop.
#pragma once

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/parameter_handler.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/fe/mapping_q.h>

#include <vofdem/adaptivity/adaptivity.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/physics.h>
#include <vofdem/core/pvd_record.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>
#include <vofdem/core/time_state.h>
#include <vofdem/postprocess/postprocessing.h>

#include <array>
#include <memory>
#include <vector>

namespace vofdem
{
  /** Seconds since the program started (the `wall_time` column). */
  double
  wall_time();

  /**
   * The orchestrator: reads the parameters of every module, checks the
   * scene (before any work), builds the mesh, the physics and the particles,
   * and runs the steps of DESIGN.md's coupled step with adaptation,
   * repartition, statistics, output and checkpoints.
   */
  template <int dim>
  class Simulation
  {
  public:
    /** `subsection Load balancing`, `Mapping degree` of `subsection Mesh` and
        `subsection Postprocess`. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    Simulation(dealii::ParameterHandler &prm, const MPI_Comm comm);
    ~Simulation();

    void
    run();

  private:
    void
    prepare_output_directory();
    void
    make_mesh();
    void
    setup_physics(dealii::ParameterHandler &prm);
    /** The part of the physics of `stage` in the step. */
    void
    advance_stage(const Stage stage);
    void
    change_mesh(const bool refine);
    void
    adapt_mesh();
    bool
    load_balancing_due();
    /** Repartition by the weights; with `Maximum imbalance`, measure the result. */
    void
    repartition_by_weight();
    /** The heaviest rank's partition weight over the mean, minus 1 (collective). */
    double
    imbalance();
    /** The work of a cell for the partition (Load balancing weights). */
    unsigned int
    partition_weight(const typename dealii::Triangulation<dim>::cell_iterator &cell,
                     const typename dealii::Triangulation<dim>::CellStatus     status) const;
    void
    add_statistics_row();
    void
    write_output();
    void
    write_checkpoint();
    void
    read_checkpoint();
    void
    print_progress(const bool last);
    SimulationContext<dim>
    context();

    MPI_Comm                   mpi_communicator;
    dealii::ConditionalOStream pcout;
    SectionTimer               timer;

    SimulationControlParameters control;
    OutputParameters            output;
    CheckpointParameters        checkpoint;
    MeshParameters              mesh;
    BoundaryInfo                boundaries;
    Adaptivity<dim>             adaptivity;
    Postprocessing<dim>         postprocessing;
    unsigned int                mapping_degree         = 1;
    unsigned int                load_balance_frequency = 0;
    PartitionWeights            partition_weights;
    double                      maximum_imbalance = 0;
    /** imbalance() after the last repartition by `Maximum imbalance` (checkpointed). */
    double imbalance_after_partition = 0;
    /** The last imbalance() measured (column `partition_imbalance`; checkpointed). */
    double measured_imbalance = 0;

    dealii::parallel::distributed::Triangulation<dim> triangulation;
    std::unique_ptr<dealii::MappingQ<dim>>            mapping;
    TimeState                                         time;

    std::vector<std::unique_ptr<Physics<dim>>> owned_physics;
    /** Every physics in the registry's order (of construction and of the lifecycle). */
    std::vector<Physics<dim> *> physics;
    /** The physics of each stage of the coupled step, or nullptr. */
    std::array<Physics<dim> *, n_stages> stage_physics{};

    Statistics                     statistics;
    PvdRecord                      field_pvd;
    std::vector<dealii::XDMFEntry> xdmf_entries;
    unsigned int                   output_index         = 0;
    unsigned int                   last_output_step     = static_cast<unsigned int>(-1);
    unsigned int                   checkpoint_slot      = 1;
    double                         last_checkpoint_wall = 0;
    unsigned int                   last_checkpoint_step = static_cast<unsigned int>(-1);
    double                         run_start_time       = 0;
    unsigned int                   resumed_step         = static_cast<unsigned int>(-1);
    double                         run_start_wall       = 0;
    unsigned int                   progress_decile      = 0;
    unsigned int                   last_progress_step   = static_cast<unsigned int>(-1);
  };
} // namespace vofdem
