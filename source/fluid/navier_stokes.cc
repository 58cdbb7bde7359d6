// NavierStokes<dim>, the FluidSolver<dim> of `subsection Fluid` (declared in navier_stokes.h):
// construction, dofs and vectors, initial conditions, the time step, mesh changes, restarts.

#include "navier_stokes.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>

#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/error_estimator.h>
#include <deal.II/numerics/vector_tools.h>

#include <vofdem/core/section_timer.h>

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>

#include "direct_factorization.h"
#include <limits>
#include <sstream>

namespace vofdem
{
  using namespace dealii;

  template <int dim>
  void
  FluidCoefficients<dim>::resize(const unsigned int n)
  {
    density.resize(n);
    viscosity.resize(n);
    viscosity_gradient.resize(n);
    void_fraction.resize(n);
    void_fraction_rate.resize(n);
    void_fraction_gradient.resize(n);
    exchange_coefficient.resize(n);
    particle_velocity.resize(n);
    force.resize(n);
  }



  template <int dim>
  NavierStokes<dim>::NavierStokes(const SimulationContext<dim> &context, ParameterHandler &prm)
      : context(context)
      , comm(context.mpi_communicator)
      , dof_handler(context.triangulation)
  {
    parse_parameters(prm);
  }



  template <int dim>
  NavierStokes<dim>::~NavierStokes() = default;



  template <int dim>
  std::unique_ptr<FluidSolver<dim>>
  FluidSolver<dim>::create(const SimulationContext<dim> &context, ParameterHandler &prm)
  {
    return std::make_unique<NavierStokes<dim>>(context, prm);
  }



  template <int dim>
  void
  NavierStokes<dim>::init_vectors()
  {
    present.reinit(owned, relevant, comm);
    old_solution.reinit(owned, relevant, comm);
    older_solution.reinit(owned, relevant, comm);
  }



  template <int dim>
  void
  NavierStokes<dim>::setup_dofs()
  {
    if (!fe)
      fe = std::make_unique<FESystem<dim>>(FE_Q<dim>(velocity_degree),
                                           dim,
                                           FE_Q<dim>(equal_order ? velocity_degree :
                                                                   velocity_degree - 1),
                                           1);
    dof_handler.distribute_dofs(*fe);
    shape_component.resize(fe->n_dofs_per_cell());
    for (unsigned int i = 0; i < fe->n_dofs_per_cell(); ++i)
      shape_component[i] = fe->system_to_component_index(i).first;
    owned = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
    init_vectors();
    system_rhs.reinit(owned, comm);
    pressure_dofs = DoFTools::extract_dofs(dof_handler, fe->component_mask(pressure));
    hanging_constraints.clear();
    hanging_constraints.reinit(relevant);
    DoFTools::make_hanging_node_constraints(dof_handler, hanging_constraints);
    hanging_constraints.close();
    find_force_dofs();
    make_constraints(context.time.time, true);

    TrilinosWrappers::SparsityPattern pattern(owned, owned, relevant, comm);
    DoFTools::make_sparsity_pattern(dof_handler,
                                    pattern,
                                    zero_constraints,
                                    false,
                                    dealii::Utilities::MPI::this_mpi_process(comm));
    pattern.compress();
    // The factorization and preconditioner refer to the old matrix: drop them first.
    direct.reset();
    preconditioner_object.reset();
    system_matrix.reinit(pattern);
  }



  template <int dim>
  void
  NavierStokes<dim>::set_initial_conditions()
  {
    // u from `Initial velocity`, p* = 0; hanging nodes and boundary values applied.
    VectorType          initial(owned, comm);
    const ComponentMask mask = fe->component_mask(velocities);
    class Initial : public Function<dim>
    {
    public:
      Initial(const Coefficient<dim> &u)
          : Function<dim>(dim + 1)
          , u(u)
      {}
      double
      value(const Point<dim> &p, const unsigned int c) const override
      {
        return c < dim ? u.value(p, c) : 0.;
      }
      const Coefficient<dim> &u;
    } function(initial_velocity);
    initial_velocity.set_time(context.time.time);
    VectorTools::interpolate(context.mapping, dof_handler, function, initial, mask);
    make_constraints(context.time.time, false);
    nonzero_constraints.distribute(initial);
    present        = initial;
    old_solution   = initial;
    older_solution = initial;
    steps_done     = 0;
  }



  template <int dim>
  void
  NavierStokes<dim>::set_time_weights()
  {
    const TimeState &t = context.time;
    if (t.steady)
      {
        a0 = a1 = a2 = 0;
        return;
      }
    const double dt = t.dt;
    if (!bdf2 || steps_done == 0 || t.dt_old <= 0)
      {
        a0 = 1 / dt;
        a1 = -1 / dt;
        a2 = 0;
      }
    else
      {
        const double w = dt / t.dt_old;
        a0             = (1 + 2 * w) / ((1 + w) * dt);
        a1             = -(1 + w) / dt;
        a2             = w * w / ((1 + w) * dt);
      }
  }



  template <int dim>
  void
  NavierStokes<dim>::advance(const Stage)
  {
    SectionTimer::Scope scope(context.timer, "fluid");
    if (!context.time.steady)
      {
        older_solution = old_solution;
        old_solution   = present;
      }
    set_time_weights();
    newton_solve();
    solved_dofs = dof_handler.n_dofs();
    compute_force();
    ++steps_done;
  }



  template <int dim>
  double
  NavierStokes<dim>::maximum_time_step() const
  {
    if (max_cfl <= 0 || context.time.steady)
      return std::numeric_limits<double>::max();
    const QGauss<dim>           quadrature(velocity_degree + 1);
    FEValues<dim>               fe_values(context.mapping, *fe, quadrature, update_values);
    std::vector<Tensor<1, dim>> u(quadrature.size());
    double                      rate = 0; // max |u| / h
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values[velocities].get_function_values(present, u);
          double umax = 0;
          for (const auto &v : u)
            umax = std::max(umax, v.norm());
          rate = std::max(rate, umax / cell->minimum_vertex_distance());
        }
    rate      = dealii::Utilities::MPI::max(rate, comm);
    double dt = rate > 0 ? max_cfl / rate : std::numeric_limits<double>::max();
    if (context.time.dt > 0)
      dt = std::min(dt, 1.2 * context.time.dt);
    return dt;
  }



  template <int dim>
  void
  NavierStokes<dim>::prepare_for_mesh_change()
  {
    transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, VectorType>>(dof_handler);
    transfer->prepare_for_coarsening_and_refinement(history());
  }



  template <int dim>
  void
  NavierStokes<dim>::finish_mesh_change()
  {
    setup_dofs();
    std::vector<VectorType>   fresh(3, VectorType(owned, comm));
    std::vector<VectorType *> targets{&fresh[0], &fresh[1], &fresh[2]};
    transfer->interpolate(targets);
    transfer.reset();
    // Hanging nodes take the coarse side's values (the field stays continuous).
    for (auto &v : fresh)
      hanging_constraints.distribute(v);
    set_history(fresh);
  }



  template <int dim>
  void
  NavierStokes<dim>::prepare_for_serialization()
  {
    // A restarted run starts with a fresh Jacobian: so does the unbroken run.
    direct.reset();
    preconditioner_object.reset();
    transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, VectorType>>(dof_handler);
    transfer->prepare_for_serialization(history());
  }



  template <int dim>
  void
  NavierStokes<dim>::deserialize()
  {
    setup_dofs();
    transfer =
      std::make_unique<parallel::distributed::SolutionTransfer<dim, VectorType>>(dof_handler);
    std::vector<VectorType>   fresh(3, VectorType(owned, comm));
    std::vector<VectorType *> targets{&fresh[0], &fresh[1], &fresh[2]};
    transfer->deserialize(targets);
    transfer.reset();
    set_history(fresh);
  }



  template <int dim>
  std::string
  NavierStokes<dim>::save_state() const
  {
    std::ostringstream            s;
    boost::archive::text_oarchive archive(s);
    archive << steps_done << a0 << a1 << a2 << last_newton_iterations << last_linear_iterations
            << last_residual << solved_dofs;
    for (unsigned int d = 0; d < dim; ++d)
      archive << last_force[d];
    return s.str();
  }



  template <int dim>
  void
  NavierStokes<dim>::load_state(const std::string &state)
  {
    std::istringstream            s(state);
    boost::archive::text_iarchive archive(s);
    archive >> steps_done >> a0 >> a1 >> a2 >> last_newton_iterations >> last_linear_iterations >>
      last_residual >> solved_dofs;
    for (unsigned int d = 0; d < dim; ++d)
      archive >> last_force[d];
  }



  template <int dim>
  void
  NavierStokes<dim>::add_data_vectors(DataOut<dim, dim> &data_out) const
  {
    std::vector<std::string> names(dim, "velocity");
    names.emplace_back("p_rgh");
    std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation(
      dim,
      DataComponentInterpretation::component_is_part_of_vector);
    interpretation.push_back(DataComponentInterpretation::component_is_scalar);
    data_out.add_data_vector(dof_handler, present, names, interpretation);
  }



  template <int dim>
  void
  NavierStokes<dim>::velocity_error_estimate(Vector<float> &indicator) const
  {
    KellyErrorEstimator<dim>::estimate(context.mapping,
                                       dof_handler,
                                       QGauss<dim - 1>(velocity_degree + 1),
                                       {},
                                       present,
                                       indicator,
                                       fe->component_mask(velocities));
  }



  template class FluidSolver<2>;
  template class FluidSolver<3>;
  template struct FluidCoefficients<2>;
  template struct FluidCoefficients<3>;
  template class NavierStokes<2>;
  template class NavierStokes<3>;
} // namespace vofdem
