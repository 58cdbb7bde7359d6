// DirectFactorization: the sparse direct factorization of the fluid's Jacobian through
// Amesos (MUMPS, whose workspace it grows on demand, or KLU).
#include "direct_factorization.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Amesos_Mumps.h>
#include <Epetra_LinearProblem.h>
#include <algorithm>

namespace vofdem
{
  using namespace dealii;

  DirectFactorization::DirectFactorization() = default;



  DirectFactorization::~DirectFactorization() = default;



  bool
  DirectFactorization::factorize(const TrilinosWrappers::SparseMatrix &matrix,
                                 const std::string                    &package,
                                 const MPI_Comm                        comm,
                                 int                                  &extra_workspace)
  {
    problem          = std::make_unique<Epetra_LinearProblem>(const_cast<Epetra_CrsMatrix *>(
                                                       &matrix.trilinos_matrix()),
                                                     nullptr,
                                                     nullptr);
    const bool mumps = package == "Amesos_Mumps";
    for (int extra = std::max(extra_workspace, 20);; extra *= 2)
      {
        Amesos factory;
        solver.reset(factory.Create(package.c_str(), *problem));
        AssertThrow(solver, ExcMessage("Amesos has no package " + package));
        Teuchos::ParameterList list;
        list.set("MaxProcs", -3);
        solver->SetParameters(list);
        if (mumps)
          static_cast<Amesos_Mumps *>(solver.get())->SetICNTL(14, extra);
        // (every rank agrees on each phase before the next, collective one)
        int error = dealii::Utilities::MPI::max(solver->SymbolicFactorization() != 0 ? 1 : 0, comm);
        if (error == 0)
          error = dealii::Utilities::MPI::max(solver->NumericFactorization() != 0 ? 1 : 0, comm);
        if (error == 0)
          {
            extra_workspace    = extra;
            factorized_package = package;
            return true;
          }
        if (!mumps || extra >= 1280)
          {
            solver.reset();
            return false;
          }
      }
  }



  bool
  DirectFactorization::refactorize(const TrilinosWrappers::SparseMatrix &matrix,
                                   const std::string                    &package,
                                   const MPI_Comm                        comm,
                                   int                                  &extra_workspace)
  {
    if (solver && package == factorized_package &&
        &matrix.trilinos_matrix() == problem->GetMatrix() &&
        dealii::Utilities::MPI::max(solver->NumericFactorization() != 0 ? 1 : 0, comm) == 0)
      return true;
    return factorize(matrix, package, comm, extra_workspace);
  }



  void
  DirectFactorization::solve(TrilinosWrappers::MPI::Vector       &x,
                             const TrilinosWrappers::MPI::Vector &b)
  {
    problem->SetLHS(&x.trilinos_vector());
    problem->SetRHS(const_cast<Epetra_MultiVector *>(
      static_cast<const Epetra_MultiVector *>(&b.trilinos_vector())));
    AssertThrow(solver->Solve() == 0, ExcMessage("The direct solve failed."));
  }
} // namespace vofdem
