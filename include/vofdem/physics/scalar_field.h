// A prescribed scalar field: the smallest physics with a finite element field, for the
// foundation's tests of output, adaptivity transfer and checkpoints.
#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <deal.II/distributed/solution_transfer.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_q.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <vofdem/core/physics.h>

#include <memory>

namespace vofdem
{
  /**
   * `subsection Scalar field`: a continuous field interpolated from a
   * function at t = 0 and then only carried along: through mesh changes by
   * SolutionTransfer and through checkpoints. Its statistics show whether
   * the transfer kept it (`scalar_field_integral`, `scalar_field_error`, the
   * L2 distance to the function).
   */
  template <int dim>
  class ScalarField : public Physics<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    static bool
    enabled(dealii::ParameterHandler &prm);

    ScalarField(const SimulationContext<dim> &context);

    void
    parse_parameters(dealii::ParameterHandler &prm);

    std::string
    name() const override
    {
      return "scalar field";
    }

    void
    setup_dofs() override;

    void
    set_initial_conditions() override;

    void
    prepare_for_mesh_change() override;

    void
    finish_mesh_change() override;

    void
    prepare_for_serialization() override;

    void
    deserialize() override;

    void
    add_statistics(Statistics &statistics) override;

    void
    add_data_vectors(dealii::DataOut<dim, dim> &data_out) const override;

    dealii::types::global_dof_index
    n_dofs() const override
    {
      return dof_handler.n_dofs();
    }

  private:
    void
    make_conforming();

    using VectorType = dealii::LinearAlgebra::distributed::Vector<double>;

    SimulationContext<dim>                                                            context;
    std::unique_ptr<dealii::FE_Q<dim>>                                                fe;
    dealii::DoFHandler<dim>                                                           dof_handler;
    VectorType                                                                        solution;
    dealii::AffineConstraints<double>                                                 constraints;
    std::unique_ptr<dealii::FunctionParser<dim>>                                      initial_value;
    std::unique_ptr<dealii::parallel::distributed::SolutionTransfer<dim, VectorType>> transfer;
  };
} // namespace vofdem
