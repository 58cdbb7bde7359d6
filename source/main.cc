// vofdem: run a scene file, print its parameters, or show help.
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <vofdem/core/input_error.h>
#include <vofdem/core/scene.h>
#include <vofdem/core/simulation.h>

#include <cstdlib>
#include <iostream>
#include <string>

namespace
{
  const char *usage =
    "Usage: vofdem SCENE.prm             run a scene (mpirun -np N vofdem SCENE.prm in parallel)\n"
    "       vofdem --print-parameters [SCENE.prm]\n"
    "                                    print every parameter with its documentation and\n"
    "                                    default (or the scene's value) in prm syntax\n"
    "       vofdem --help                this text\n"
    "Documentation: doc/ (parameters: doc/parameters.prm).\n";

  void
  print_parameters(const std::string &filename)
  {
    if (filename.empty())
      {
        dealii::ParameterHandler prm;
        vofdem::declare_scene_parameters(prm, 2, {"<boundary name>"});
        prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
      }
    else
      {
        const vofdem::Scene scene = vofdem::read_scene(filename);
        scene.prm->print_parameters(std::cout, dealii::ParameterHandler::PRM);
      }
  }
} // namespace



namespace
{
  /**
   * Open MPI started without mpirun (a singleton) launches a support daemon and probes
   * UCX in MPI_Init: 0.35 s of every serial run on this machine, more than a small scene
   * takes. A serial vofdem never spawns processes: it asks for an isolated singleton
   * with the ob1 messaging layer (0.03 s), unless the environment sets these already.
   */
  void
  quick_singleton_start()
  {
#ifdef OPEN_MPI
    const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
                          std::getenv("PMIX_RANK") != nullptr || std::getenv("PMI_RANK") != nullptr;
    if (!launched)
      {
        setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
        setenv("OMPI_MCA_pml", "ob1", 0);
        // (isolated singletons share one session directory, which the shared file
        // pointers of the `sm` component would use for the checkpoints' MPI-IO)
        setenv("OMPI_MCA_sharedfp", "^sm", 0);
      }
#endif
  }
} // namespace



int
main(int argc, char **argv)
{
  quick_singleton_start();
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
  const MPI_Comm                           comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  (void)vofdem::wall_time();

  const std::vector<std::string> args(argv + 1, argv + argc);
  try
    {
      if (args.empty() || args[0] == "--help" || args[0] == "-h")
        {
          if (root)
            std::cout << usage;
          return args.empty() ? 1 : 0;
        }
      if (args[0] == "--print-parameters")
        {
          if (root)
            print_parameters(args.size() > 1 ? args[1] : "");
          return 0;
        }
      vofdem::check_input(args.size() == 1 && args[0].rfind("--", 0) != 0,
                          "Unknown arguments; run `vofdem --help`.");

      const vofdem::Scene scene = vofdem::read_scene(args[0]);
      if (scene.dim == 2)
        vofdem::Simulation<2>(*scene.prm, comm).run();
      else
        vofdem::Simulation<3>(*scene.prm, comm).run();
    }
  catch (const vofdem::InputError &e)
    {
      if (root)
        std::cerr << "vofdem: error: " << e.what() << std::endl;
      return 1;
    }
  catch (const vofdem::RunError &e)
    {
      // Run errors are found after global reductions, so every rank throws.
      if (root)
        std::cerr << "vofdem: run stopped: " << e.what() << std::endl;
      return 2;
    }
  catch (const vofdem::LocalInputError &e)
    {
      std::cerr << "vofdem: error: " << e.what() << std::endl;
      if (dealii::Utilities::MPI::n_mpi_processes(comm) > 1)
        MPI_Abort(comm, 1);
      return 1;
    }
  catch (const std::exception &e)
    {
      std::cerr << "vofdem: internal error on rank "
                << dealii::Utilities::MPI::this_mpi_process(comm) << ": "
                << vofdem::one_line(e.what()) << std::endl;
      MPI_Abort(comm, 3);
    }
  return 0;
}
