// NavierStokes<dim>, the FluidSolver<dim> of `subsection Fluid`: its class, shared by the
// navier_stokes*.cc files of source/fluid/ that define its members (a private header).
//
// The volume-averaged incompressible Navier-Stokes solver (seed eqs. 4-5, model type II).
//
// Unknowns: velocity u and the reduced pressure p* = p - rho_ref g.(x - x_ref), on one
// FESystem (Taylor-Hood Q(k)/Q(k-1), or equal order Q(k)/Q(k) with SUPG/PSPG/LSIC).
// Strong form, with alpha the fluid fraction alpha_f:
//   alpha rho (du/dt + (grad u) u) - div(alpha tau) + alpha grad p*
//       = alpha (rho - rho_ref) g + f - K (u - u_p),
//   div(alpha u) + d(alpha)/dt = 0,
// tau = mu (grad u + grad u^T) - 2/3 mu (div u) I. Time: BDF1/BDF2 with variable dt, or
// steady. Nonlinearity: Newton (or Picard). doc/models.md argues each choice.

#pragma once

#include <deal.II/base/function_parser.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/distributed/solution_transfer.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <vofdem/core/function.h>
#include <vofdem/core/parameters.h>
#include <vofdem/fluid/fluid_solver.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
  namespace TrilinosWrappers
  {
    class PreconditionBase;
  }
} // namespace dealii

namespace vofdem
{
  class DirectFactorization;

  enum class FluidBoundary
  {
    no_slip,
    weak_no_slip,
    velocity,
    slip,
    outflow,
    pressure,
    superficial,
    periodic
  };

  /**
   * A coefficient given as `Function expression` with `n` components: a
   * plain number per component is kept as a constant (no parser call per
   * quadrature point).
   */
  template <int dim>
  class Coefficient
  {
  public:
    /** `always_parse`: keep a parser even for constants (its gradient is needed). */
    void
    parse(dealii::ParameterHandler &prm,
          const std::string        &subsection,
          const unsigned int        n,
          const std::string        &where,
          const bool                always_parse = false)
    {
      prm.enter_subsection(subsection);
      const auto parts = split_and_trim(prm.get("Function expression"), ';');
      constant_values.clear();
      if (parts.size() == n && !always_parse)
        for (const auto &part : parts)
          {
            double value = 0;
            if (!parse_number(part, value))
              break;
            constant_values.push_back(value);
          }
      if (constant_values.size() != n)
        {
          constant_values.clear();
          function = parse_function<dim>(prm, n, where + " / subsection " + subsection);
        }
      else
        function.reset();
      prm.leave_subsection();
    }

    bool
    is_constant() const
    {
      return !function;
    }

    double
    constant(const unsigned int c = 0) const
    {
      return constant_values[c];
    }

    void
    set_time(const double t) const
    {
      if (function)
        function->set_time(t);
    }

    double
    value(const dealii::Point<dim> &p, const unsigned int c = 0) const
    {
      return function ? function->value(p, c) : constant_values[c];
    }

    dealii::Tensor<1, dim>
    vector_value(const dealii::Point<dim> &p) const
    {
      dealii::Tensor<1, dim> v;
      for (unsigned int d = 0; d < dim; ++d)
        v[d] = value(p, d);
      return v;
    }

    dealii::Tensor<1, dim>
    gradient(const dealii::Point<dim> &p) const
    {
      return function ? function->gradient(p) : dealii::Tensor<1, dim>();
    }

    dealii::FunctionParser<dim> *
    parser() const
    {
      return function.get();
    }

  private:
    std::vector<double>                          constant_values;
    std::unique_ptr<dealii::FunctionParser<dim>> function;
  };



  template <int dim>
  class NavierStokes : public FluidSolver<dim>
  {
  public:
    NavierStokes(const SimulationContext<dim> &context, dealii::ParameterHandler &prm);

    /** Out of line: the solver objects held by pointer are incomplete here. */
    ~NavierStokes() override;

    std::string
    name() const override
    {
      return "fluid";
    }

    void
    add_coefficient_source(std::shared_ptr<const CoefficientSource<dim>> source) override
    {
      sources.push_back(std::move(source));
    }

    void
    setup_dofs() override;

    void
    set_initial_conditions() override;

    double
    maximum_time_step() const override;

    void
    advance(const Stage stage) override;

    typename FluidSolver<dim>::Constants
    constants() const override;

    void
    prepare_for_mesh_change() override;

    void
    finish_mesh_change() override;

    void
    prepare_for_serialization() override;

    void
    deserialize() override;

    std::string
    save_state() const override;

    void
    load_state(const std::string &state) override;

    void
    add_statistics(Statistics &statistics) override;

    void
    add_data_vectors(dealii::DataOut<dim, dim> &data_out) const override;

    dealii::types::global_dof_index
    n_dofs() const override
    {
      return dof_handler.n_dofs();
    }

    void
    velocity_error_estimate(dealii::Vector<float> &indicator) const override;

    const dealii::DoFHandler<dim, dim> &
    get_dof_handler() const override
    {
      return dof_handler;
    }

    const dealii::TrilinosWrappers::MPI::Vector &
    get_solution() const override
    {
      return present;
    }

    void
    measure_force(const dealii::types::boundary_id id, const std::string &where) override;

    dealii::Tensor<1, dim>
    boundary_force() const override
    {
      return last_force;
    }

    std::vector<double>
    pressure_at(const std::vector<dealii::Point<dim>> &points,
                const std::string                     &entry) const override;

    std::vector<double>
    mean_boundary_pressure(const std::vector<dealii::types::boundary_id> &ids) const override;

    std::vector<double>
    flow_rates(const std::vector<dealii::types::boundary_id> &ids) override;

    dealii::Tensor<1, dim>
    body_force_at(const dealii::Point<dim> &point, const double time) const override
    {
      body_force.set_time(time);
      return body_force.vector_value(point);
    }

  private:
    using VectorType = dealii::TrilinosWrappers::MPI::Vector;

    void
    parse_parameters(dealii::ParameterHandler &prm);

    /**
     * The constraints with the boundary values at `time`; the homogeneous set
     * (the pattern of the matrix) depends on the mesh only and is rebuilt only
     * if `homogeneous_too`.
     */
    void
    make_constraints(const double time,
                     const bool   homogeneous_too,
                     const bool   with_void_fraction = false);

    /**
     * The boundary values of a `superficial velocity` boundary into `constraints`: u = U /
     * alpha_f at its velocity dofs, scaled by one factor so that the integral of alpha_f u.n
     * over the boundary is that of U.n (the flux the continuity equation sees).
     */
    void
    add_superficial_velocity(const dealii::types::boundary_id   id,
                             const double                       time,
                             dealii::AffineConstraints<double> &constraints);

    void
    find_force_dofs();

    /** BDF weights a0, a1, a2 of du/dt = a0 u^{n+1} + a1 u^n + a2 u^{n-1} for this step. */
    void
    set_time_weights();

    /** Assemble -F (and the Jacobian if `matrix`) at `present`; returns ||F||. */
    double
    assemble(const bool matrix);

    /** -F (and the Jacobian if `matrix`) at `present`, condensed with `constraints`, into `rhs`. */
    void
    assemble_into(const bool                               matrix,
                  const dealii::AffineConstraints<double> &constraints,
                  VectorType                              &rhs);

    /** The three time levels, for solution transfer. */
    std::vector<const VectorType *>
    history() const
    {
      return {&present, &old_solution, &older_solution};
    }

    /** Set the three time levels from transferred, non-ghosted vectors. */
    void
    set_history(const std::vector<VectorType> &levels)
    {
      present        = levels[0];
      old_solution   = levels[1];
      older_solution = levels[2];
    }

    void
    fill_coefficients(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                      const std::vector<dealii::Point<dim>>                        &points);

    /** The cell's contribution to -F (and to the Jacobian). */
    void
    local_system(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                 dealii::FEValues<dim>                                        &fe_values,
                 dealii::FEFaceValues<dim>                                    &fe_face_values,
                 const bool                                                    matrix,
                 dealii::FullMatrix<double>                                   &local_matrix,
                 dealii::Vector<double>                                       &local_rhs);

    unsigned int
    solve_linear(VectorType &update, const double residual);

    void
    newton_solve();

    void
    normalize_pressure();

    /** Where the first non-finite value of `present` is, for the message. */
    std::string
    locate_non_finite() const;

    void
    compute_force();

    void
    init_vectors();

    SimulationContext<dim> context;
    MPI_Comm               comm;

    // Discretisation.
    bool         equal_order     = false;
    unsigned int velocity_degree = 2;
    bool         bdf2            = true;
    bool         laplacian_form  = false;
    double       max_cfl         = 0;
    double       grad_div        = 0;
    double       nitsche_penalty = 10;
    /** beta of the backflow term on `pressure` and `outflow` boundaries. */
    double backflow       = 0;
    bool   has_weak_walls = false;

    // Physics.
    Coefficient<dim> density, viscosity, void_fraction, exchange, particle_velocity, body_force;
    Coefficient<dim> initial_velocity;
    Coefficient<dim> exact_solution;
    bool             has_exact_solution = false;
    double           reference_density  = 0;
    dealii::Tensor<1, dim>                                     gravity;
    dealii::Point<dim>                                         reference_point;
    std::vector<std::shared_ptr<const CoefficientSource<dim>>> sources;

    // Boundaries.
    std::map<dealii::types::boundary_id, FluidBoundary> boundary_types;
    std::map<dealii::types::boundary_id, std::unique_ptr<dealii::FunctionParser<dim>>>
      boundary_velocity;
    /** p* of `pressure` boundaries, functions of x and t (`Fluid pressure`). */
    std::map<dealii::types::boundary_id, std::unique_ptr<dealii::FunctionParser<dim>>>
         boundary_pressure;
    bool pin_pressure = true;

    // Solvers.
    bool         newton               = true;
    double       newton_tolerance     = 1e-10;
    double       newton_relative      = 0;
    unsigned int newton_max           = 20;
    std::string  linear_method        = "direct";
    std::string  preconditioner       = "ilu";
    std::string  direct_solver        = "mumps";
    double       linear_tolerance     = 1e-8;
    unsigned int linear_max           = 1000;
    double       ilu_fill             = 1;
    bool         reuse_preconditioner = true;
    bool         jacobian_reuse       = true;
    double       reuse_contraction    = 0.1;

    // Postprocessing: the boundary of measure_force(), or none.
    dealii::types::boundary_id force_boundary = dealii::numbers::invalid_boundary_id;

    // State.
    std::unique_ptr<dealii::FESystem<dim>> fe;
    dealii::DoFHandler<dim>                dof_handler;
    dealii::FEValuesExtractors::Vector     velocities{0};
    dealii::FEValuesExtractors::Scalar     pressure{dim};
    dealii::IndexSet                       owned, relevant;
    dealii::AffineConstraints<double>      zero_constraints, nonzero_constraints;
    /** Hanging nodes only (transfer, forces); pressure dofs and force-boundary dofs (owned). */
    dealii::AffineConstraints<double>                                     hanging_constraints;
    dealii::IndexSet                                                      pressure_dofs;
    std::vector<std::pair<dealii::types::global_dof_index, unsigned int>> force_dofs;
    dealii::TrilinosWrappers::SparseMatrix                                system_matrix;
    VectorType                                                            system_rhs;
    VectorType present, old_solution, older_solution; // ghosted
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionBase> preconditioner_object;
    std::unique_ptr<DirectFactorization>                        direct;
    int                                                         mumps_workspace = 20;
    std::unique_ptr<dealii::parallel::distributed::SolutionTransfer<dim, VectorType>> transfer;
    unsigned int steps_done = 0;
    double       a0 = 0, a1 = 0, a2 = 0;
    bool         matrix_pattern_ready = false;

    // Scratch for one cell.
    struct ScratchData
    {
      std::vector<dealii::Tensor<1, dim>> u, u_old, u_older, grad_p, phi, lap_phi, grad_div_phi,
        shape_grad, face_traction;
      std::vector<dealii::Tensor<3, dim>> hess_u;
      std::vector<dealii::Tensor<2, dim>> grad_u, grad_phi;
      std::vector<double>                 p, div_u, shape_value, shape_grad_u, psi;
      dealii::Vector<double>              local_present, local_old, local_older;

      void
      resize(const unsigned int n_q, const unsigned int n_dofs)
      {
        if (u.size() == n_q && phi.size() == n_dofs)
          return;
        for (auto *v : {&u, &u_old, &u_older, &grad_p})
          v->resize(n_q);
        hess_u.resize(n_q);
        grad_u.resize(n_q);
        p.resize(n_q);
        div_u.resize(n_q);
        for (auto *v : {&phi, &lap_phi, &grad_div_phi, &shape_grad, &face_traction})
          v->resize(n_dofs);
        grad_phi.resize(n_dofs);
        shape_value.resize(n_dofs);
        shape_grad_u.resize(n_dofs);
        psi.resize(n_dofs);
        local_present.reinit(n_dofs);
        local_old.reinit(n_dofs);
        local_older.reinit(n_dofs);
      }
    } scratch;
    /** The non-zero component of each shape function (dim for the pressure). */
    std::vector<unsigned int> shape_component;
    FluidCoefficients<dim>    coefficients;
    std::vector<double>       alpha_old, alpha_older;

    // Results of the last step.
    unsigned int                    last_newton_iterations = 0, last_linear_iterations = 0;
    unsigned int                    last_jacobian_updates = 0;
    double                          last_residual         = 0;
    std::vector<double>             residual_history;
    dealii::Tensor<1, dim>          last_force;
    dealii::types::global_dof_index solved_dofs = 0;
  };
} // namespace vofdem
