// DirectFactorization: the fluid's sparse direct solver through Amesos, with the control of
// MUMPS's workspace that deal.II's SolverDirect does not give (defined in direct_factorization.cc).
#pragma once

#include <mpi.h>

#include <memory>
#include <string>

class Epetra_LinearProblem;
class Amesos_BaseSolver;

namespace dealii
{
  namespace TrilinosWrappers
  {
    class SparseMatrix;
    namespace MPI
    {
      class Vector;
    }
  } // namespace TrilinosWrappers
} // namespace dealii

namespace vofdem
{
  /**
   * A sparse direct factorization through Amesos. Unlike deal.II's SolverDirect it
   * reaches MUMPS's controls: MUMPS sizes its workspace from the analysis, and numerical
   * pivoting (rows of rho/dt that differ by 1000 between water and air) can exceed it
   * (INFOG(1) = -9); the factorization is then repeated with ICNTL(14), the percentage
   * of extra workspace, doubled (20 -> 40 -> ... -> 1280). The percentage that worked
   * is where the next factorization starts (`extra_workspace`, kept by the caller).
   */
  class DirectFactorization
  {
  public:
    DirectFactorization();

    ~DirectFactorization();

    /** Factorizes `matrix`; false if the package failed (every rank agrees). */
    bool
    factorize(const dealii::TrilinosWrappers::SparseMatrix &matrix,
              const std::string                            &package,
              const MPI_Comm                                comm,
              int                                          &extra_workspace);

    /**
     * Factorizes the matrix of the last `factorize()` again, whose values changed but
     * not its sparsity pattern: the numeric phase only, on the analysis (ordering,
     * symbolic structure) of the first. Falls back to `factorize()` if that fails.
     */
    bool
    refactorize(const dealii::TrilinosWrappers::SparseMatrix &matrix,
                const std::string                            &package,
                const MPI_Comm                                comm,
                int                                          &extra_workspace);

    void
    solve(dealii::TrilinosWrappers::MPI::Vector &x, const dealii::TrilinosWrappers::MPI::Vector &b);

  private:
    std::unique_ptr<Epetra_LinearProblem> problem;
    std::unique_ptr<Amesos_BaseSolver>    solver;
    std::string                           factorized_package;
  };
} // namespace vofdem
