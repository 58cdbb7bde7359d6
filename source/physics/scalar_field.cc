// The prescribed scalar field.
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/vector_tools.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/core/statistics.h>
#include <vofdem/physics/scalar_field.h>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  void
  ScalarField<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Scalar field");
    prm.declare_entry("Enabled", "false", Patterns::Bool(), "Build the field?");
    prm.declare_entry("Degree", "1", Patterns::Integer(1, 4), "Polynomial degree of FE_Q.");
    prm.enter_subsection("Initial value");
    declare_function(prm, "0", "The field at t = 0.");
    prm.leave_subsection();
    prm.leave_subsection();
  }



  template <int dim>
  bool
  ScalarField<dim>::enabled(ParameterHandler &prm)
  {
    return subsection_enabled(prm, "Scalar field");
  }



  template <int dim>
  ScalarField<dim>::ScalarField(const SimulationContext<dim> &context)
      : context(context)
      , dof_handler(context.triangulation)
  {}



  template <int dim>
  void
  ScalarField<dim>::parse_parameters(ParameterHandler &prm)
  {
    check_input(context.boundaries.periodic.empty(),
                "`subsection Scalar field` does not take periodic boundaries yet: remove "
                "`Periodic boundaries` from `subsection Mesh` (or disable the scalar field).");
    prm.enter_subsection("Scalar field");
    fe = std::make_unique<FE_Q<dim>>(prm.get_integer("Degree"));
    prm.enter_subsection("Initial value");
    initial_value =
      parse_function<dim>(prm, 1, "subsection Scalar field / subsection Initial value");
    prm.leave_subsection();
    prm.leave_subsection();
  }



  template <int dim>
  void
  ScalarField<dim>::setup_dofs()
  {
    dof_handler.distribute_dofs(*fe);
    const IndexSet owned = dof_handler.locally_owned_dofs();
    IndexSet       relevant;
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    solution.reinit(owned, relevant, context.mpi_communicator);
    constraints.clear();
    constraints.reinit(relevant);
    DoFTools::make_hanging_node_constraints(dof_handler, constraints);
    constraints.close();
  }



  template <int dim>
  void
  ScalarField<dim>::make_conforming()
  {
    // Hanging nodes take the values of the coarse side, so the field is
    // continuous; then refresh the ghosts.
    VectorType owned(dof_handler.locally_owned_dofs(), context.mpi_communicator);
    owned.copy_locally_owned_data_from(solution);
    constraints.distribute(owned);
    solution.copy_locally_owned_data_from(owned);
    solution.update_ghost_values();
  }



  template <int dim>
  void
  ScalarField<dim>::set_initial_conditions()
  {
    initial_value->set_time(0);
    VectorTools::interpolate(context.mapping, dof_handler, *initial_value, solution);
    make_conforming();
  }



  template <int dim>
  void
  ScalarField<dim>::prepare_for_mesh_change()
  {
    transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, VectorType>>(dof_handler);
    solution.update_ghost_values();
    transfer->prepare_for_coarsening_and_refinement(solution);
  }



  template <int dim>
  void
  ScalarField<dim>::finish_mesh_change()
  {
    setup_dofs();
    // The target needs the ghost layout: cells write the dofs they share
    // with other ranks, and interpolate() compresses them.
    solution.zero_out_ghost_values();
    transfer->interpolate(solution);
    make_conforming();
    transfer.reset();
  }



  template <int dim>
  void
  ScalarField<dim>::prepare_for_serialization()
  {
    transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, VectorType>>(dof_handler);
    solution.update_ghost_values();
    transfer->prepare_for_serialization(solution);
  }



  template <int dim>
  void
  ScalarField<dim>::deserialize()
  {
    setup_dofs();
    transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, VectorType>>(dof_handler);
    solution.zero_out_ghost_values();
    transfer->deserialize(solution);
    make_conforming();
    transfer.reset();
  }



  template <int dim>
  void
  ScalarField<dim>::add_statistics(Statistics &statistics)
  {
    const QGauss<dim>     quadrature(fe->degree + 2);
    FEValues<dim>         fe_values(context.mapping,
                            *fe,
                            quadrature,
                            update_values | update_JxW_values | update_quadrature_points);
    std::vector<double>   values(quadrature.size());
    std::vector<ExactSum> sums(2);
    initial_value->set_time(0);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(solution, values);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const double exact = initial_value->value(fe_values.quadrature_point(q));
              sums[0] += values[q] * fe_values.JxW(q);
              sums[1] += (values[q] - exact) * (values[q] - exact) * fe_values.JxW(q);
            }
        }
    ExactSum::reduce(sums, context.mpi_communicator);
    statistics.add("scalar_field_integral", sums[0].value());
    statistics.add("scalar_field_error", std::sqrt(sums[1].value()));
  }



  template <int dim>
  void
  ScalarField<dim>::add_data_vectors(DataOut<dim, dim> &data_out) const
  {
    data_out.add_data_vector(dof_handler, solution, "scalar_field");
  }

  template class ScalarField<2>;
  template class ScalarField<3>;
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::ScalarField, "scalar field", 50)
