// The time loop: setup, steps, adaptation, repartition, statistics, output, checkpoints.
#include <deal.II/base/mpi.h>

#include <deal.II/numerics/data_out.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/core/simulation.h>

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <boost/serialization/map.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <unistd.h>

namespace vofdem
{
  using namespace dealii;
  namespace fs = std::filesystem;

  namespace
  {
    const auto program_start = std::chrono::steady_clock::now();

    std::string
    format_seconds(const double s)
    {
      char buffer[32];
      if (s < 60)
        std::snprintf(buffer, sizeof(buffer), "%.1fs", s);
      else if (s < 3600)
        std::snprintf(buffer, sizeof(buffer), "%dm%02ds", int(s) / 60, int(s) % 60);
      else
        std::snprintf(buffer, sizeof(buffer), "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
      return buffer;
    }

    /** The files of one run in its output folder (what Overwrite = true replaces). */
    bool
    is_run_file(const fs::path &path)
    {
      const std::string name = path.filename().string();
      const std::string ext  = path.extension().string();
      const bool        ours = name.rfind("fields", 0) == 0 || name.rfind("particles", 0) == 0;
      return name == "statistics.csv" || name == "checkpoint.last" ||
             name.rfind("checkpoint-", 0) == 0 ||
             (ours &&
              (ext == ".pvd" || ext == ".pvtu" || ext == ".vtu" || ext == ".xdmf" || ext == ".h5"));
    }
  } // namespace



  double
  wall_time()
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - program_start).count();
  }



  template <int dim>
  void
  Simulation<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Load balancing");
    prm.declare_entry("Frequency",
                      "0",
                      Patterns::Integer(0),
                      "Repartition the mesh among the MPI ranks every this many steps "
                      "(0: only when the mesh is adapted).");
    prm.declare_entry("Maximum imbalance",
                      "0",
                      Patterns::Double(0),
                      "0: repartition at every `Frequency`-th step. More: check there, and "
                      "repartition only if the heaviest rank's weight exceeds the mean over "
                      "the ranks by more than this fraction (e.g. 0.05), so that a check "
                      "every few hundred steps follows moving grains at little cost.");
    prm.declare_entry("Cell weight",
                      "100",
                      Patterns::Integer(1),
                      "Work of a cell, relative to `Particle weight`.");
    prm.declare_entry("Particle weight",
                      "10",
                      Patterns::Integer(0),
                      "Work of a particle in a cell, relative to `Cell weight`.");
    prm.declare_entry("Contact weight",
                      "0",
                      Patterns::Integer(0),
                      "Work of a grain contact in a cell, relative to `Cell weight`: each "
                      "contact the rank computes counts twice, once for each grain of a pair "
                      "of local grains, twice for the local grain of a pair with a ghost or "
                      "of a wall contact (the DEM's count at the present positions). 0: the "
                      "partition weighs cells and particles only.");
    prm.leave_subsection();
    prm.enter_subsection("Mesh");
    prm.declare_entry("Mapping degree",
                      "1",
                      Patterns::Integer(1, 4),
                      "Polynomial degree of the mapping (2 follows curved boundaries "
                      "inside cells).");
    prm.leave_subsection();
    Postprocessing<dim>::declare_parameters(prm);
  }



  template <int dim>
  Simulation<dim>::Simulation(ParameterHandler &prm, const MPI_Comm comm)
      : mpi_communicator(comm)
      , pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0)
      // Mesh reconstruction after repartitioning keeps the cell order
      // reproducible across checkpoint/resume. No deal.II smoothing: p4est
      // enforces the 2:1 balance itself, and local smoothing near partition
      // boundaries would make the mesh depend on the number of ranks.
      , triangulation(
          comm,
          Triangulation<dim>::none,
          parallel::distributed::Triangulation<dim>::mesh_reconstruction_after_repartitioning)
      , statistics(comm)
  {
    control.parse_parameters(prm);
    output.parse_parameters(prm);
    checkpoint.parse_parameters(prm);
    mesh.parse_parameters(prm, dim);
    boundaries = mesh.boundary_info(dim);
    adaptivity.parse_parameters(prm, mesh.initial_refinement);
    postprocessing.parse_parameters(prm);
    prm.enter_subsection("Load balancing");
    load_balance_frequency     = prm.get_integer("Frequency");
    partition_weights.cell     = prm.get_integer("Cell weight");
    partition_weights.particle = prm.get_integer("Particle weight");
    partition_weights.contact  = prm.get_integer("Contact weight");
    maximum_imbalance          = prm.get_double("Maximum imbalance");
    prm.leave_subsection();
    prm.enter_subsection("Mesh");
    mapping_degree = prm.get_integer("Mapping degree");
    prm.leave_subsection();
    if (control.method == SimulationControlParameters::Method::steady)
      {
        // One step per steady solve; `time` counts the cycles.
        time.steady       = true;
        control.time_step = 1;
        control.end_time  = control.steady_cycles;
      }

    mapping = std::make_unique<MappingQ<dim>>(mapping_degree);
    prepare_output_directory();
    make_mesh();
    setup_physics(prm);
  }



  template <int dim>
  Simulation<dim>::~Simulation() = default;



  template <int dim>
  SimulationContext<dim>
  Simulation<dim>::context()
  {
    return SimulationContext<dim>{mpi_communicator,
                                  triangulation,
                                  *mapping,
                                  time,
                                  boundaries,
                                  timer,
                                  control.random_seed,
                                  output.directory,
                                  output.write_particles,
                                  adaptivity.enabled() ?
                                    static_cast<int>(adaptivity.maximum_level()) :
                                    -1,
                                  partition_weights,
                                  physics};
  }



  namespace
  {
    /**
     * What of a run the folder holds ("" if nothing): a statistics.csv with a row of
     * numbers, a checkpoint. (A statistics.csv with its header only is what a run that
     * failed before its first row leaves: it holds nothing, and a rerun may use the folder.)
     */
    std::string
    run_in_folder(const fs::path &dir)
    {
      std::error_code error;
      std::string     held;
      {
        std::ifstream statistics(dir / "statistics.csv");
        std::string   header, row;
        if (statistics && std::getline(statistics, header) && std::getline(statistics, row) &&
            row.find_first_not_of(" \t\r") != std::string::npos)
          held = "statistics.csv";
      }
      bool checkpoint = fs::exists(dir / "checkpoint.last", error);
      if (!checkpoint && fs::is_directory(dir, error))
        for (const auto &entry : fs::directory_iterator(dir, error))
          if (entry.path().filename().string().rfind("checkpoint-", 0) == 0)
            checkpoint = true;
      if (checkpoint)
        held += std::string(held.empty() ? "" : ", ") + "checkpoints";
      return held;
    }
  } // namespace



  template <int dim>
  void
  Simulation<dim>::prepare_output_directory()
  {
    const fs::path dir(output.directory);
    int            ok = 1;
    std::string    problem;
    if (Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
      {
        std::error_code error;
        if (checkpoint.resume)
          {
            if (!fs::exists(dir / "checkpoint.last"))
              {
                ok      = 0;
                problem = "`Resume = true` in `subsection Checkpoint`, but '" + dir.string() +
                          "' holds no complete checkpoint (checkpoint.last); run without Resume "
                          "first, or set `Directory` in `subsection Output` to the folder of "
                          "the run to continue.";
              }
          }
        else if (const std::string held = run_in_folder(dir); !held.empty() && !output.overwrite)
          {
            ok      = 0;
            problem = "The output folder '" + dir.string() + "' already holds a run (" + held +
                      "). Choose another `Directory` in `subsection Output`, or set "
                      "`Overwrite = true` there to replace it.";
          }
        else
          {
            fs::create_directories(dir, error);
            std::ofstream probe(dir / ".vofdem-write-test");
            if (!probe)
              {
                ok      = 0;
                problem = "Cannot write into the output folder '" + dir.string() +
                          "' (`Directory` in `subsection Output`): choose a writable folder.";
              }
            else
              {
                probe.close();
                fs::remove(dir / ".vofdem-write-test", error);
              }
          }
      }
    ok      = Utilities::MPI::broadcast(mpi_communicator, ok, 0);
    problem = Utilities::MPI::broadcast(mpi_communicator, problem, 0);
    check_input(ok == 1, problem);
  }



  template <int dim>
  void
  Simulation<dim>::make_mesh()
  {
    create_coarse_mesh(triangulation, mesh, boundaries);
    if (!checkpoint.resume)
      {
        // Before the refinement: a mesh that cannot fit ended in bad_alloc and MPI_Abort.
        // The estimate: 2^(dim level) cells per coarse cell, each at least 1 kB with its
        // p4est quadrant, deal.II's cell data and a few DoFs, against the memory of the run's
        // nodes.
        const double cells = static_cast<double>(triangulation.n_global_coarse_cells()) *
                             std::pow(2., dim * static_cast<double>(mesh.initial_refinement));
        const double bytes = 1024. * cells;
        const long   pages = sysconf(_SC_PHYS_PAGES);
        const long   size  = sysconf(_SC_PAGE_SIZE);
        // the memory of every node the run has: this node's times the number of nodes (the
        // ranks over the ranks on this node)
        MPI_Comm node;
        MPI_Comm_split_type(mpi_communicator, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
        const double nodes =
          static_cast<double>(Utilities::MPI::n_mpi_processes(mpi_communicator)) /
          Utilities::MPI::n_mpi_processes(node);
        MPI_Comm_free(&node);
        const double memory =
          pages > 0 && size > 0 ? nodes * static_cast<double>(pages) * size : 0.;
        if (memory > 0. && (bytes >= memory || cells >= 2e9))
          {
            std::ostringstream message;
            message << std::setprecision(3)
                    << "`Initial global refinement` = " << mesh.initial_refinement
                    << " in `subsection Mesh` makes " << cells << " cells, at least " << bytes / 1e9
                    << " GB for the mesh alone, more than the " << memory / 1e9
                    << " GB of the run's nodes: lower it (each level multiplies the cells by "
                    << (1 << dim) << "), or refine only where needed with `subsection Adaptivity`.";
            throw InputError(message.str());
          }
        triangulation.refine_global(mesh.initial_refinement);
      }
  }



  template <int dim>
  void
  Simulation<dim>::setup_physics(ParameterHandler &prm)
  {
    // Every physics the scene switches on, in the registry's order (each checks there
    // what it needs of the physics built before it).
    const auto &registered = PhysicsRegistry<dim>::instance().entries();
    if (time.steady)
      {
        bool steady_solver = false;
        for (const auto &entry : registered)
          if (entry.enabled(prm))
            {
              check_input(entry.has_steady_state,
                          "`Method = steady` in `subsection Simulation control` needs the "
                          "fluid (`Enabled = true` in `subsection Fluid`) and no particles "
                          "or scalar field, which have no steady state (`" +
                            entry.name + "` has none); use `Method = transient`.");
              steady_solver = true;
            }
        check_input(steady_solver,
                    "`Method = steady` in `subsection Simulation control` needs the fluid "
                    "(`Enabled = true` in `subsection Fluid`); use `Method = transient`.");
      }
    for (const auto &entry : registered)
      if (entry.enabled(prm))
        {
          owned_physics.push_back(entry.create(context(), prm));
          physics.push_back(owned_physics.back().get());
        }

    // The coupled step: who does what in each stage. Two physics in one stage would make
    // the result depend on the order they were built in.
    for (auto *p : physics)
      for (const Stage stage : p->stages())
        {
          auto &in_stage = stage_physics[static_cast<unsigned int>(stage)];
          AssertThrow(in_stage == nullptr,
                      ExcMessage(std::string("Two physics take part in the stage `") +
                                 stage_name(stage) + "`: `" + in_stage->name() + "` and `" +
                                 p->name() + "`."));
          in_stage = p;
        }

    postprocessing.prepare(context());
    for (auto *p : physics)
      p->connect();
    triangulation.signals.weight.connect(
      [this](const typename Triangulation<dim>::cell_iterator &cell,
             const typename Triangulation<dim>::CellStatus     status) -> unsigned int {
        return partition_weight(cell, status);
      });

    // Every check that needs the whole scene, before any work.
    adaptivity.check(context());
    postprocessing.check(context());
    postprocessing.connect(context());

    if (!checkpoint.resume)
      for (auto *p : physics)
        p->setup_dofs();
  }



  template <int dim>
  void
  Simulation<dim>::advance_stage(const Stage stage)
  {
    if (auto *p = stage_physics[static_cast<unsigned int>(stage)])
      p->advance(stage);
  }



  template <int dim>
  void
  Simulation<dim>::change_mesh(const bool refine)
  {
    SectionTimer::Scope scope(timer, refine ? "mesh adaptation" : "repartition");
    for (auto *p : physics)
      p->update_partition_work(); // for `Contact weight`
    for (auto *p : physics)
      p->prepare_for_mesh_change();
    if (refine)
      triangulation.execute_coarsening_and_refinement();
    else
      triangulation.repartition();
    for (auto *p : physics)
      p->finish_mesh_change();
  }



  template <int dim>
  void
  Simulation<dim>::adapt_mesh()
  {
    bool flagged;
    {
      SectionTimer::Scope scope(timer, "refinement indicators");
      flagged = adaptivity.flag_cells(context());
    }
    if (flagged)
      {
        change_mesh(true);
        // the adapted mesh is partitioned by the weights too: the next check of
        // `Maximum imbalance` compares with what this partition reached
        if (maximum_imbalance > 0 && Utilities::MPI::n_mpi_processes(mpi_communicator) > 1)
          measured_imbalance = imbalance_after_partition = imbalance();
      }
  }



  template <int dim>
  unsigned int
  Simulation<dim>::partition_weight(const typename Triangulation<dim>::cell_iterator &cell,
                                    const typename Triangulation<dim>::CellStatus     status) const
  {
    // step-68's weight: the cell, and what the physics do in it (grains, contacts)
    unsigned int weight = partition_weights.cell;
    for (const auto *p : physics)
      weight += p->partition_work(cell, static_cast<unsigned int>(status));
    return weight;
  }



  template <int dim>
  double
  Simulation<dim>::imbalance()
  {
    // The heaviest rank's weight over the mean, minus 1 (the partition's own
    // weights; one collective).
    for (auto *p : physics)
      p->update_partition_work();
    double local = 0;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        local += partition_weight(cell, Triangulation<dim>::CELL_PERSIST);
    const auto w = Utilities::MPI::min_max_avg(local, mpi_communicator);
    return w.avg > 0 ? w.max / w.avg - 1 : 0.;
  }



  template <int dim>
  void
  Simulation<dim>::repartition_by_weight()
  {
    change_mesh(false);
    if (maximum_imbalance > 0)
      measured_imbalance = imbalance_after_partition = imbalance();
  }



  template <int dim>
  bool
  Simulation<dim>::load_balancing_due()
  {
    if (Utilities::MPI::n_mpi_processes(mpi_communicator) == 1 || load_balance_frequency == 0 ||
        time.step % load_balance_frequency != 0)
      return false;
    if (maximum_imbalance == 0)
      return true;
    // Beyond the threshold, and by the threshold beyond what the last partition
    // reached (the cells are the partition's grain: a rest it cannot remove must
    // not repartition at every check).
    measured_imbalance = imbalance();
    return measured_imbalance > maximum_imbalance &&
           measured_imbalance > imbalance_after_partition + maximum_imbalance;
  }



  template <int dim>
  void
  Simulation<dim>::add_statistics_row()
  {
    // the postprocessors' output of this state, whose numbers the row then repeats
    postprocessing.execute_if_due(context());
    SectionTimer::Scope scope(timer, "statistics");
    statistics.add_integer("step", time.step);
    statistics.add("time", time.time);
    statistics.add("dt", time.dt);
    statistics.add("wall_time", wall_time());
    statistics.add_integer("cells", triangulation.n_global_active_cells());
    types::global_dof_index n_dofs = 0;
    for (const auto *p : physics)
      n_dofs += p->n_dofs();
    statistics.add_integer("dofs", n_dofs);
    if (maximum_imbalance > 0)
      statistics.add("partition_imbalance", measured_imbalance);
    for (auto *p : physics)
      p->add_statistics(statistics);
    postprocessing.add_statistics(statistics);
    const std::string bad = statistics.first_non_finite();
    if (!bad.empty())
      {
        std::ostringstream message;
        std::error_code    error;
        const bool         checkpoint =
          std::filesystem::exists(std::filesystem::path(output.directory) / "checkpoint.last",
                                  error);
        if (time.step == 0)
          message << "The initial state is not finite: `" << bad << "` (t = " << time.time
                  << " s, before any step): check the initial conditions and the functions "
                     "of the scene.";
        else
          {
            message << "The run diverged at step " << time.step << " (t = " << time.time << " s): `"
                    << bad << "` is not finite. ";
            if (checkpoint)
              message << "The last good checkpoint is kept in '" << output.directory
                      << "' (resume with `Resume = true` after ";
            else
              message << "No checkpoint was written yet (rerun after ";
            if (time.steady)
              message << "a better initial state (`Initial velocity` of `subsection Fluid`), "
                         "or reach the steady state by a transient run).";
            else
              message << "reducing `Time step` in `subsection Simulation control`).";
          }
        throw RunError(message.str());
      }
    statistics.end_row();
  }



  template <int dim>
  void
  Simulation<dim>::write_output()
  {
    if (last_output_step == time.step)
      return;
    SectionTimer::Scope scope(timer, "output");
    last_output_step = time.step;
    if (output.write_fields)
      {
        DataOut<dim> data_out;
        data_out.attach_triangulation(triangulation);
        for (const auto *p : physics)
          p->add_data_vectors(data_out);
        Vector<float> subdomain(triangulation.n_active_cells());
        Vector<float> level(triangulation.n_active_cells());
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              subdomain[cell->active_cell_index()] = cell->subdomain_id();
              level[cell->active_cell_index()]     = cell->level();
            }
        data_out.add_data_vector(subdomain, "subdomain");
        data_out.add_data_vector(level, "level");
        data_out.build_patches(*mapping, mapping_degree, DataOut<dim>::curved_inner_cells);

        if (output.format == "vtu")
          {
            const std::string file = data_out.write_vtu_with_pvtu_record(output.directory + "/",
                                                                         "fields",
                                                                         output_index,
                                                                         mpi_communicator,
                                                                         5);
            field_pvd.add(output.directory, "fields", time.time, file, mpi_communicator);
          }
        else
          {
            DataOutBase::DataOutFilter filter(DataOutBase::DataOutFilterFlags(true, true));
            data_out.write_filtered_data(filter);
            const std::string h5 = "fields_" + Utilities::int_to_string(output_index, 5) + ".h5";
            data_out.write_hdf5_parallel(filter, output.directory + "/" + h5, mpi_communicator);
            xdmf_entries.push_back(
              data_out.create_xdmf_entry(filter, h5, time.time, mpi_communicator));
            data_out.write_xdmf_file(xdmf_entries,
                                     output.directory + "/fields.xdmf",
                                     mpi_communicator);
          }
      }
    for (auto *p : physics)
      p->write_output(output_index);
    ++output_index;
  }



  template <int dim>
  void
  Simulation<dim>::write_checkpoint()
  {
    SectionTimer::Scope scope(timer, "checkpoint");
    statistics.flush(); // (a resume from this checkpoint keeps the rows up to it)
    checkpoint_slot = 1 - checkpoint_slot;
    const fs::path dir =
      fs::path(output.directory) / ("checkpoint-" + std::to_string(checkpoint_slot));
    const bool root = Utilities::MPI::this_mpi_process(mpi_communicator) == 0;
    if (root)
      {
        fs::remove_all(dir);
        fs::create_directories(dir);
      }
    MPI_Barrier(mpi_communicator);

    for (auto *p : physics)
      p->prepare_for_serialization();
    triangulation.save((dir / "triangulation").string());

    std::map<std::string, std::string> states;
    for (const auto *p : physics)
      states[p->name()] = p->save_state();
    {
      std::ostringstream balance;
      balance << std::hexfloat << imbalance_after_partition << ' ' << measured_imbalance;
      states["(load balancing)"] = balance.str();
    }
    if (!postprocessing.empty())
      states["(postprocess)"] = postprocessing.save_state();
    if (root)
      {
        std::ofstream                 file(dir / "metadata");
        boost::archive::text_oarchive archive(file);
        const unsigned int            n_ranks = Utilities::MPI::n_mpi_processes(mpi_communicator);
        archive << n_ranks << time << output_index << last_output_step << field_pvd << xdmf_entries
                << progress_decile << states;
      }
    MPI_Barrier(mpi_communicator);
    if (root)
      {
        // The pointer to the newest set is replaced last and atomically, so a
        // crash while writing leaves the previous set in force.
        const fs::path tmp = fs::path(output.directory) / "checkpoint.last.tmp";
        {
          std::ofstream pointer(tmp);
          pointer << checkpoint_slot << ' ' << time.step << '\n';
        }
        fs::rename(tmp, fs::path(output.directory) / "checkpoint.last");
      }
    last_checkpoint_wall = wall_time();
    last_checkpoint_step = time.step;
    // deal.II 9.4's load() partitions the cells evenly, not as they were saved: with
    // `Maximum imbalance` a run repartitions at each checkpoint, as a run resumed
    // from it does after loading, so that both continue on the same partition.
    if (maximum_imbalance > 0 && Utilities::MPI::n_mpi_processes(mpi_communicator) > 1)
      repartition_by_weight();
  }



  template <int dim>
  void
  Simulation<dim>::read_checkpoint()
  {
    SectionTimer::Scope scope(timer, "checkpoint");
    unsigned int        slot = 0;
    {
      std::ifstream pointer(fs::path(output.directory) / "checkpoint.last");
      pointer >> slot;
    }
    checkpoint_slot    = slot;
    const fs::path dir = fs::path(output.directory) / ("checkpoint-" + std::to_string(slot));

    unsigned int                       n_ranks = 0;
    std::map<std::string, std::string> states;
    {
      std::ifstream file(dir / "metadata");
      check_input(static_cast<bool>(file),
                  "Resume: the checkpoint '" + dir.string() + "' has no metadata file.");
      boost::archive::text_iarchive archive(file);
      archive >> n_ranks >> time >> output_index >> last_output_step >> field_pvd >> xdmf_entries >>
        progress_decile >> states;
    }
    const unsigned int n_now = Utilities::MPI::n_mpi_processes(mpi_communicator);
    if (n_ranks != n_now)
      pcout << "Note: the checkpoint was written on " << n_ranks << " ranks and is read on "
            << n_now << "; the mesh is repartitioned and results may differ in the last digits."
            << std::endl;
    triangulation.load((dir / "triangulation").string());

    if (const auto b = states.find("(load balancing)"); b != states.end())
      {
        std::istringstream balance(b->second);
        std::string        after, measured;
        balance >> after >> measured;
        imbalance_after_partition = std::strtod(after.c_str(), nullptr); // (hexfloat)
        measured_imbalance        = std::strtod(measured.c_str(), nullptr);
        states.erase(b);
      }
    if (const auto p = states.find("(postprocess)"); p != states.end())
      {
        postprocessing.load_state(p->second);
        states.erase(p);
      }
    check_input(states.size() == physics.size(),
                "Resume: the checkpoint holds " + std::to_string(states.size()) +
                  " physics, the scene has " + std::to_string(physics.size()) +
                  "; the scene was changed since it was written. Resume with the same scene.");
    for (auto *p : physics)
      {
        check_input(states.count(p->name()) == 1,
                    "Resume: the checkpoint has no state for '" + p->name() +
                      "'; the scene was changed since it was written. Resume with the same scene.");
        p->load_state(states[p->name()]);
      }
    for (auto *p : physics)
      p->deserialize();
    // On another number of ranks the loaded partition only balances cells:
    // balance the particle load too.
    if (maximum_imbalance > 0 && n_now > 1)
      repartition_by_weight(); // as the run that wrote the checkpoint did after it
    else if (n_ranks != n_now)
      change_mesh(false);
    last_checkpoint_step = time.step;
    resumed_step         = time.step;
    pcout << "Resumed from " << dir.string() << " at step " << time.step << ", t = " << time.time
          << " s." << std::endl;
  }



  template <int dim>
  void
  Simulation<dim>::print_progress(const bool last)
  {
    if (Utilities::MPI::this_mpi_process(mpi_communicator) != 0 || last_progress_step == time.step)
      return;
    const double fraction = control.end_time > 0 ? time.time / control.end_time : 1.;
    // Whether a line is due, before it is composed (this runs every step).
    bool         due      = last;
    unsigned int decile   = progress_decile;
    const bool   terminal = control.progress_every == 0 && isatty(STDOUT_FILENO);
    if (control.progress_every > 0)
      due = due || time.step % control.progress_every == 0;
    else if (terminal)
      due = true;
    else
      {
        decile = static_cast<unsigned int>(std::floor(10 * fraction + 1e-9));
        due    = due || decile > progress_decile;
      }
    if (!due)
      return;

    const double elapsed = wall_time();
    // ETA from the pace of this run (which may have resumed midway).
    const double       done = control.end_time > run_start_time ?
                                (time.time - run_start_time) / (control.end_time - run_start_time) :
                                1.;
    const double       eta  = done > 0 ? (elapsed - run_start_wall) * (1 - done) / done : 0;
    std::ostringstream line;
    line << "step " << time.step << "  t = " << std::setprecision(6) << time.time
         << " s  dt = " << std::setprecision(3) << time.dt << " s  wall " << format_seconds(elapsed)
         << "  ETA " << format_seconds(eta);

    if (terminal)
      std::cout << '\r' << line.str() << "    " << (last ? "\n" : "") << std::flush;
    else
      {
        progress_decile    = decile;
        last_progress_step = time.step;
        std::cout << line.str() << std::endl;
      }
  }



  template <int dim>
  void
  Simulation<dim>::run()
  {
    pcout << "vofdem: " << dim << "D scene on " << Utilities::MPI::n_mpi_processes(mpi_communicator)
          << " MPI rank(s); output in '" << output.directory << "'" << std::endl;

    const std::string statistics_file = output.directory + "/statistics.csv";
    if (checkpoint.resume)
      {
        read_checkpoint();
        // (the row of the last step of the run before is dropped if it is off the grid of
        // `Statistics interval`: the resumed run's file is the uninterrupted run's)
        statistics.open(statistics_file,
                        time.step % output.statistics_interval == 0 ? time.step : time.step - 1);
        postprocessing.open_files(context(), true);
      }
    else
      {
        {
          SectionTimer::Scope scope(timer, "setup");
          for (auto *p : physics)
            p->start_new_run();
          for (auto *p : physics)
            p->set_initial_conditions();
          for (unsigned int cycle = 0; cycle < adaptivity.initial_cycles(); ++cycle)
            {
              adapt_mesh();
              for (auto *p : physics)
                p->set_initial_conditions();
            }
        }
        if (output.overwrite && !checkpoint.resume &&
            Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
          {
            // Only now, after every check of the scene passed, replace the old run.
            std::error_code error;
            for (const auto &entry : fs::directory_iterator(output.directory, error))
              if (is_run_file(entry.path()))
                fs::remove_all(entry.path(), error);
          }
        MPI_Barrier(mpi_communicator);

        statistics.open(statistics_file);
        postprocessing.open_files(context(), false);
        add_statistics_row();
        write_output();
      }
    last_checkpoint_wall = wall_time();
    run_start_time       = time.time;
    run_start_wall       = wall_time();

    const double end            = control.end_time;
    bool         finished_early = false;
    while (time.time < end * (1 - 1e-12) &&
           (control.maximum_steps == 0 || time.step < control.maximum_steps))
      {
        double dt = control.time_step;
        for (const auto *p : physics)
          dt = std::min(dt, p->maximum_time_step());
        // The last step ends on `End time` exactly; a step that would leave less than 1e-6
        // of itself to go is stretched to the end, so that the round-off of many steps
        // summed (1e-12 of t after 1e5 steps) never leaves a step of 1e-12 s at the end.
        const double remaining = end - time.time;
        if (dt >= remaining * (1 - 1e-9) || remaining - dt < 1e-6 * dt)
          dt = remaining;

        time.dt_old = time.dt;
        time.dt     = dt;
        time.time   = dt == remaining ? end : time.time + dt;
        ++time.step;

        // The coupled step (DESIGN.md): the grains of t_n give the void fraction, in which
        // the free surface and the fluid advance to t_n+1; the grains then feel the fluid
        // just solved and move to t_n+1 themselves.
        advance_stage(Stage::void_fraction);
        advance_stage(Stage::free_surface);
        advance_stage(Stage::turbulence);
        advance_stage(Stage::fluid);
        advance_stage(Stage::grain_forces);
        advance_stage(Stage::grain_motion);

        if (adaptivity.due(time.step))
          adapt_mesh();
        else if (load_balancing_due())
          repartition_by_weight();

        const Physics<dim> *finisher = nullptr;
        for (const auto *p : physics)
          if (finisher == nullptr && p->finished())
            finisher = p;
        finished_early      = finisher != nullptr;
        const bool by_steps = checkpoint.frequency > 0 && time.step % checkpoint.frequency == 0;
        const bool by_wall  = checkpoint.wall_minutes > 0 &&
                             Utilities::MPI::max(wall_time() - last_checkpoint_wall,
                                                 mpi_communicator) >= 60 * checkpoint.wall_minutes;
        const bool last = finished_early || time.time >= end * (1 - 1e-12) ||
                          (control.maximum_steps > 0 && time.step >= control.maximum_steps);

        // A row every `Statistics interval` steps and at the last step of the run (a resume
        // keeps the rows up to its step and goes on); the postprocessors keep their schedule.
        if (time.step % output.statistics_interval == 0 || last)
          add_statistics_row();
        else
          postprocessing.execute_if_due(context(), false);
        if (output.frequency > 0 && time.step % output.frequency == 0)
          write_output();

        if (by_steps || by_wall)
          write_checkpoint();
        print_progress(false);

        if (finished_early)
          {
            pcout << "The stage ended at step " << time.step << ", t = " << time.time << " s ("
                  << finisher->finish_condition() << ")." << std::endl;
            break;
          }
      }

    write_output();
    if ((checkpoint.at_end || finished_early) && last_checkpoint_step != time.step)
      write_checkpoint();
    // (after the checkpoint, which then holds the postprocessors' state of their schedule)
    postprocessing.execute_at_end(context());
    print_progress(true);

    std::string written = "statistics.csv";
    if (output.write_fields)
      written += output.format == "vtu" ? ", fields.pvd" : ", fields.xdmf";
    for (const auto *p : physics)
      for (const auto &file : p->output_files())
        written += ", " + file;
    for (const auto &file : postprocessing.output_files())
      written += ", " + file;
    if (last_checkpoint_step == time.step && time.step != resumed_step)
      written += ", checkpoint";
    pcout << "Finished at step " << time.step << ", t = " << time.time << " s. Results in '"
          << output.directory << "' (" << written << ")." << std::endl;
    timer.print_wall_time_statistics(mpi_communicator, std::cout);
  }



  template class Simulation<2>;
  template class Simulation<3>;
} // namespace vofdem
