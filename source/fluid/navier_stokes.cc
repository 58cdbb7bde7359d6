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
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/error_estimator.h>
#include <deal.II/numerics/vector_tools.h>

#include <vofdem/core/exact_sum.h>
#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>
#include <vofdem/core/section_timer.h>
#include <vofdem/core/statistics.h>
#include <vofdem/fluid/fluid_solver.h>

#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Amesos_Mumps.h>
#include <Epetra_LinearProblem.h>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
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

  namespace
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
      /** Factorizes `matrix`; false if the package failed (every rank agrees). */
      bool
      factorize(const TrilinosWrappers::SparseMatrix &matrix,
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
            int error =
              dealii::Utilities::MPI::max(solver->SymbolicFactorization() != 0 ? 1 : 0, comm);
            if (error == 0)
              error =
                dealii::Utilities::MPI::max(solver->NumericFactorization() != 0 ? 1 : 0, comm);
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

      /**
       * Factorizes the matrix of the last `factorize()` again, whose values changed but
       * not its sparsity pattern: the numeric phase only, on the analysis (ordering,
       * symbolic structure) of the first. Falls back to `factorize()` if that fails.
       */
      bool
      refactorize(const TrilinosWrappers::SparseMatrix &matrix,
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
      solve(TrilinosWrappers::MPI::Vector &x, const TrilinosWrappers::MPI::Vector &b)
      {
        problem->SetLHS(&x.trilinos_vector());
        problem->SetRHS(const_cast<Epetra_MultiVector *>(
          static_cast<const Epetra_MultiVector *>(&b.trilinos_vector())));
        AssertThrow(solver->Solve() == 0, ExcMessage("The direct solve failed."));
      }

    private:
      std::unique_ptr<Epetra_LinearProblem> problem;
      std::unique_ptr<Amesos_BaseSolver>    solver;
      std::string                           factorized_package;
    };

    enum class FluidBoundary
    {
      no_slip,
      weak_no_slip,
      velocity,
      slip,
      outflow,
      pressure,
      superficial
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
      parse(ParameterHandler  &prm,
            const std::string &subsection,
            const unsigned int n,
            const std::string &where,
            const bool         always_parse = false)
      {
        prm.enter_subsection(subsection);
        const auto parts = split_and_trim(prm.get("Function expression"), ';');
        constant_values.clear();
        if (parts.size() == n && !always_parse)
          for (const auto &part : parts)
            {
              char        *end   = nullptr;
              const double value = std::strtod(part.c_str(), &end);
              if (part.empty() || *end != '\0')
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
      value(const Point<dim> &p, const unsigned int c = 0) const
      {
        return function ? function->value(p, c) : constant_values[c];
      }

      Tensor<1, dim>
      vector_value(const Point<dim> &p) const
      {
        Tensor<1, dim> v;
        for (unsigned int d = 0; d < dim; ++d)
          v[d] = value(p, d);
        return v;
      }

      Tensor<1, dim>
      gradient(const Point<dim> &p) const
      {
        return function ? function->gradient(p) : Tensor<1, dim>();
      }

      FunctionParser<dim> *
      parser() const
      {
        return function.get();
      }

    private:
      std::vector<double>                  constant_values;
      std::unique_ptr<FunctionParser<dim>> function;
    };

    /** The velocity of a boundary, as a (dim + 1)-component function for the FESystem. */
    template <int dim>
    class BoundaryVelocity : public Function<dim>
    {
    public:
      BoundaryVelocity(FunctionParser<dim> &velocity, const double time)
          : Function<dim>(dim + 1)
          , velocity(velocity)
      {
        velocity.set_time(time);
      }

      double
      value(const Point<dim> &p, const unsigned int component) const override
      {
        return component < dim ? velocity.value(p, component) : 0.;
      }

    private:
      FunctionParser<dim> &velocity;
    };

    /** Diameter of the circle/sphere of the cell's measure, divided by the degree. */
    template <int dim>
    double
    element_size(const double measure, const unsigned int degree)
    {
      const double d = dim == 2 ? std::sqrt(4. * measure / M_PI) : std::cbrt(6. * measure / M_PI);
      return d / degree;
    }
  } // namespace



  template <int dim>
  class NavierStokes : public FluidSolver<dim>
  {
  public:
    NavierStokes(const SimulationContext<dim> &context, ParameterHandler &prm);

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
    add_data_vectors(DataOut<dim, dim> &data_out) const override;

    types::global_dof_index
    n_dofs() const override
    {
      return dof_handler.n_dofs();
    }

    void
    velocity_error_estimate(Vector<float> &indicator) const override;

    const DoFHandler<dim, dim> &
    get_dof_handler() const override
    {
      return dof_handler;
    }

    const TrilinosWrappers::MPI::Vector &
    get_solution() const override
    {
      return present;
    }

  private:
    using VectorType = TrilinosWrappers::MPI::Vector;

    void
    parse_parameters(ParameterHandler &prm);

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
    add_superficial_velocity(const types::boundary_id   id,
                             const double               time,
                             AffineConstraints<double> &constraints);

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
    assemble_into(const bool matrix, const AffineConstraints<double> &constraints, VectorType &rhs);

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
    fill_coefficients(const typename DoFHandler<dim>::active_cell_iterator &cell,
                      const std::vector<Point<dim>>                        &points);

    /** The cell's contribution to -F (and to the Jacobian). */
    void
    local_system(const typename DoFHandler<dim>::active_cell_iterator &cell,
                 FEValues<dim>                                        &fe_values,
                 FEFaceValues<dim>                                    &fe_face_values,
                 const bool                                            matrix,
                 FullMatrix<double>                                   &local_matrix,
                 Vector<double>                                       &local_rhs);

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
    bool         has_weak_walls  = false;

    // Physics.
    Coefficient<dim> density, viscosity, void_fraction, exchange, particle_velocity, body_force;
    Coefficient<dim> initial_velocity;
    Coefficient<dim> exact_solution;
    bool             has_exact_solution = false;
    double           reference_density  = 0;
    Tensor<1, dim>   gravity;
    Point<dim>       reference_point;
    std::vector<std::shared_ptr<const CoefficientSource<dim>>> sources;

    // Boundaries.
    std::map<types::boundary_id, FluidBoundary>                        boundary_types;
    std::map<types::boundary_id, std::unique_ptr<FunctionParser<dim>>> boundary_velocity;
    std::map<types::boundary_id, double>                               boundary_pressure;
    bool                                                               pin_pressure = true;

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

    // Postprocessing.
    types::boundary_id              force_boundary = numbers::invalid_boundary_id;
    double                          force_velocity = 1, force_length = 1;
    std::vector<Point<dim>>         pressure_points;
    std::vector<types::boundary_id> flow_rate_boundaries;
    /** `Pressure drop boundaries`: the two boundaries of pressure_drop, or empty. */
    std::vector<types::boundary_id> pressure_drop_boundaries;

    // State.
    std::unique_ptr<FESystem<dim>> fe;
    DoFHandler<dim>                dof_handler;
    FEValuesExtractors::Vector     velocities{0};
    FEValuesExtractors::Scalar     pressure{dim};
    IndexSet                       owned, relevant;
    AffineConstraints<double>      zero_constraints, nonzero_constraints;
    /** Hanging nodes only (transfer, forces); pressure dofs and force-boundary dofs (owned). */
    AffineConstraints<double>                                     hanging_constraints;
    IndexSet                                                      pressure_dofs;
    std::vector<std::pair<types::global_dof_index, unsigned int>> force_dofs;
    TrilinosWrappers::SparseMatrix                                system_matrix;
    VectorType                                                    system_rhs;
    VectorType present, old_solution, older_solution; // ghosted
    std::unique_ptr<TrilinosWrappers::PreconditionBase>                       preconditioner_object;
    std::unique_ptr<DirectFactorization>                                      direct;
    int                                                                       mumps_workspace = 20;
    std::unique_ptr<parallel::distributed::SolutionTransfer<dim, VectorType>> transfer;
    unsigned int                                                              steps_done = 0;
    double a0 = 0, a1 = 0, a2 = 0;
    bool   matrix_pattern_ready = false;

    // Scratch for one cell.
    struct ScratchData
    {
      std::vector<Tensor<1, dim>> u, u_old, u_older, grad_p, phi, lap_phi, grad_div_phi, shape_grad,
        face_traction;
      std::vector<Tensor<3, dim>> hess_u;
      std::vector<Tensor<2, dim>> grad_u, grad_phi;
      std::vector<double>         p, div_u, shape_value, shape_grad_u, psi;
      Vector<double>              local_present, local_old, local_older;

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
    unsigned int            last_newton_iterations = 0, last_linear_iterations = 0;
    unsigned int            last_jacobian_updates = 0;
    double                  last_residual         = 0;
    std::vector<double>     residual_history;
    Tensor<1, dim>          last_force;
    types::global_dof_index solved_dofs = 0;
  };



  template <int dim>
  NavierStokes<dim>::NavierStokes(const SimulationContext<dim> &context, ParameterHandler &prm)
      : context(context)
      , comm(context.mpi_communicator)
      , dof_handler(context.triangulation)
  {
    parse_parameters(prm);
  }



  template <int dim>
  void
  FluidSolver<dim>::declare_parameters(ParameterHandler &prm)
  {
    const std::string zeros   = dim == 2 ? "0; 0" : "0; 0; 0";
    const std::string zeros_c = dim == 2 ? "0, 0" : "0, 0, 0";
    prm.enter_subsection("Fluid");
    prm.declare_entry("Enabled", "false", Patterns::Bool(), "Solve the Navier-Stokes equations?");
    prm.declare_entry("Element",
                      "taylor-hood",
                      Patterns::Selection("taylor-hood|equal-order"),
                      "`taylor-hood`: velocity Q(k), pressure Q(k-1), inf-sup stable, "
                      "optional grad-div (`Grad-div coefficient`); needs k >= 2. "
                      "`equal-order`: Q(k)/Q(k) with SUPG/PSPG/LSIC stabilisation; k = 1 "
                      "or more.");
    prm.declare_entry("Velocity degree",
                      "2",
                      Patterns::Integer(1, 4),
                      "Polynomial degree k of the velocity.");
    prm.declare_entry("Time scheme",
                      "bdf2",
                      Patterns::Selection("bdf1|bdf2"),
                      "Implicit time integration with variable dt (the first step of BDF2 "
                      "is BDF1). Ignored when `Method = steady` in `subsection "
                      "Simulation control`.");
    prm.declare_entry("Maximum CFL",
                      "0",
                      Patterns::Double(0),
                      "If > 0, each dt is chosen so that max |u| dt / h = this value "
                      "(h the smallest vertex distance of a cell), never above `Time "
                      "step` in `subsection Simulation control` and growing at most "
                      "20 % a step.");
    prm.declare_entry("Viscous term",
                      "stress",
                      Patterns::Selection("stress|laplacian"),
                      "`stress`: div(alpha tau) with the symmetric stress (variable mu "
                      "and alpha allowed; outflow condition alpha (tau - p* I) n = 0). "
                      "`laplacian`: mu laplace(u), for constant mu and alpha only; the "
                      "outflow condition is then the classical do-nothing mu du/dn - p* n "
                      "= 0 of the DFG reference values.");
    prm.declare_entry("Grad-div coefficient",
                      "0",
                      Patterns::Double(0),
                      "gamma (Pa s) of the grad-div term gamma (div(alpha u) + d alpha/dt, "
                      "div v) for Taylor-Hood elements (equal order has its own LSIC term).");
    prm.declare_entry("Weak no-slip penalty",
                      "10",
                      Patterns::Double(),
                      "gamma > 0 of the symmetric Nitsche terms of `weak no-slip` "
                      "boundaries: the penalty gamma k^2 alpha mu / h_n (u.t) (v.t), h_n the "
                      "cell's extent normal to the face, k the velocity degree. Larger is "
                      "closer to `no-slip` on a given mesh; the symmetric form needs gamma "
                      "above an inverse-inequality constant of order one (k^2 is in the "
                      "penalty already): 10 is safe.");
    prm.declare_entry("Reference density",
                      "auto",
                      Patterns::Anything(),
                      "rho_ref (kg/m^3) of p* = p - rho_ref g.(x - x_ref); `auto` takes the "
                      "density if it is a constant. With rho_ref the water density the "
                      "outlet condition p* = 0 is hydrostatic.");
    prm.declare_entry("Reference point",
                      zeros_c,
                      Patterns::Anything(),
                      "x_ref of p* (e.g. a point on the outlet water level).");
    prm.declare_entry("Gravity", zeros_c, Patterns::Anything(), "g (m/s^2).");

    const auto function =
      [&](const std::string &name, const std::string &default_value, const std::string &doc) {
        prm.enter_subsection(name);
        declare_function(prm, default_value, doc);
        prm.leave_subsection();
      };
    function("Density", "1", "Density rho(x, t) (kg/m^3).");
    function("Viscosity", "1e-3", "Dynamic viscosity mu(x, t) (Pa s).");
    function("Void fraction",
             "1",
             "Fluid volume fraction alpha_f(x, t) in (0, 1]; 1 without grains. Its "
             "time derivative is taken with the time scheme's own weights.");
    function("Exchange coefficient",
             "0",
             "Implicit momentum-exchange coefficient K_pf(x, t) of eq. 6 (kg/m^3/s).");
    function("Particle velocity", zeros, "Grain velocity <u_p>(x, t) of eq. 6 (m/s).");
    function("Body force",
             zeros,
             "Explicit force per volume f(x, t) (N/m^3), e.g. a manufactured-solution "
             "source or the explicit part of R_pf.");
    function("Initial velocity", zeros, "u at t = 0 (m/s).");
    function("Exact solution",
             "",
             "If set (dim velocity components and p*), the errors against it are "
             "written (velocity_error_l2, velocity_error_h1, pressure_error_l2).");

    prm.enter_subsection("Nonlinear solver");
    prm.declare_entry("Method",
                      "newton",
                      Patterns::Selection("newton|picard"),
                      "`newton`: full Jacobian (quadratic convergence); `picard`: the "
                      "convection linearised with the last velocity.");
    prm.declare_entry("Tolerance",
                      "1e-10",
                      Patterns::Double(0),
                      "Converged when the l2 norm of the residual is below this.");
    prm.declare_entry("Relative tolerance",
                      "0",
                      Patterns::Double(0),
                      "... or below this fraction of the step's first residual.");
    prm.declare_entry("Maximum iterations",
                      "20",
                      Patterns::Integer(1),
                      "More is an error (message with the residual history).");
    prm.declare_entry("Jacobian reuse",
                      "true",
                      Patterns::Bool(),
                      "Keep the factorized Jacobian (direct solver) or the preconditioner "
                      "(GMRES) over iterations and steps while the residual falls by "
                      "`Reuse contraction` per iteration; refresh it otherwise. Steps "
                      "then cost a residual assembly and a triangular solve.");
    prm.declare_entry("Reuse contraction",
                      "0.1",
                      Patterns::Double(0, 1),
                      "Required residual reduction per iteration with a reused Jacobian.");
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    prm.declare_entry("Method",
                      "direct",
                      Patterns::Selection("direct|gmres"),
                      "`direct`: a sparse direct solver (`Direct solver`; for 2D and small 3D). "
                      "`gmres`: GMRES with `Preconditioner` (equal-order only).");
    prm.declare_entry("Direct solver",
                      "mumps",
                      Patterns::Selection("mumps|klu"),
                      "Amesos package of `Method = direct`: MUMPS (multifrontal, several "
                      "times faster in 3D) or KLU.");
    prm.declare_entry("Preconditioner",
                      "ilu",
                      Patterns::Selection("ilu|amg"),
                      "Preconditioner of the monolithic matrix for GMRES: Trilinos ILU(k) "
                      "(block Jacobi across ranks) or Trilinos ML AMG.");
    prm.declare_entry("Relative tolerance",
                      "1e-8",
                      Patterns::Double(0),
                      "GMRES stops at this fraction of the nonlinear residual.");
    prm.declare_entry("Maximum iterations", "1000", Patterns::Integer(1), "GMRES iterations.");
    prm.declare_entry("ILU fill", "1", Patterns::Double(0), "Fill level k of ILU(k).");
    prm.declare_entry("Reuse preconditioner",
                      "true",
                      Patterns::Bool(),
                      "Keep the preconditioner over the Newton iterations of a step while "
                      "GMRES needs fewer than 100 iterations.");
    prm.leave_subsection();

    prm.enter_subsection("Forces");
    prm.declare_entry("Boundary",
                      "",
                      Patterns::Anything(),
                      "Name of the boundary whose force is written (force_x, force_y(, "
                      "force_z), drag_coefficient, lift_coefficient); empty for none. The "
                      "force is the weak residual tested with the boundary's shape "
                      "functions (a volume integral, accurate to the solution's order).");
    prm.declare_entry("Reference velocity",
                      "1",
                      Patterns::Double(0),
                      "U of c = 2 F / (rho_ref U^2 L).");
    prm.declare_entry("Reference length",
                      "1",
                      Patterns::Double(0),
                      "L of c = 2 F / (rho_ref U^2 L): a length in 2D, an area in 3D.");
    prm.leave_subsection();
    prm.declare_entry("Pressure points",
                      "",
                      Patterns::Anything(),
                      "Points, separated by ';', where p* is written (pressure_1, "
                      "pressure_2, ...); with two points also pressure_difference = "
                      "p*(1) - p*(2).");
    prm.declare_entry("Flow rate boundaries",
                      "",
                      Patterns::Anything(),
                      "Boundary names, comma separated: flow_rate_<name> = integral of "
                      "alpha u.n (m^3/s, per unit depth in 2D).");
    prm.declare_entry("Pressure drop boundaries",
                      "",
                      Patterns::Anything(),
                      "Two boundary names 'a, b': pressure_drop = mean p* over a minus mean "
                      "p* over b (Pa), for example the inlet and the outlet of a bed; empty "
                      "for none.");
    prm.leave_subsection();
  }



  template <int dim>
  void
  FluidSolver<dim>::declare_boundary_parameters(ParameterHandler &prm)
  {
    prm.declare_entry(
      "Fluid",
      "unset",
      Patterns::Selection(
        "unset|no-slip|weak no-slip|velocity|superficial velocity|slip|outflow|pressure"),
      "The fluid condition: `no-slip` u = 0; `weak no-slip` u.n = 0 with "
      "the tangential u = 0 imposed weakly (Nitsche, `Weak no-slip "
      "penalty` of `subsection Fluid`): on a mesh that does not resolve the "
      "boundary layer it acts as a wall function, and it tends to `no-slip` "
      "as h -> 0; `velocity` u = `Fluid "
      "velocity`; `superficial velocity` alpha_f u = `Fluid velocity` (an "
      "inlet into a bed of grains that starts at the boundary: u = U / "
      "alpha_f, scaled so that the flux of alpha_f u is that of U); `slip` u.n = 0 "
      "with no tangential stress (symmetry); "
      "`outflow` do-nothing (zero traction, p* = 0 on average, "
      "hydrostatic when rho = rho_ref); `pressure` traction -p* n with p* = "
      "`Fluid pressure`. Must be set on every boundary when `subsection "
      "Fluid` is enabled.");
    prm.declare_entry("Fluid pressure",
                      "0",
                      Patterns::Double(),
                      "p* of a `pressure` boundary (Pa).");
    prm.enter_subsection("Fluid velocity");
    declare_function(prm,
                     dim == 2 ? "0; 0" : "0; 0; 0",
                     "Velocity of a `velocity` boundary, superficial velocity alpha_f u of a "
                     "`superficial velocity` one.");
    prm.leave_subsection();
  }



  template <int dim>
  bool
  FluidSolver<dim>::enabled(ParameterHandler &prm)
  {
    return subsection_enabled(prm, "Fluid");
  }



  template <int dim>
  std::unique_ptr<FluidSolver<dim>>
  FluidSolver<dim>::create(const SimulationContext<dim> &context, ParameterHandler &prm)
  {
    return std::make_unique<NavierStokes<dim>>(context, prm);
  }



  template <int dim>
  void
  NavierStokes<dim>::parse_parameters(ParameterHandler &prm)
  {
    const std::string where = "subsection Fluid";
    prm.enter_subsection("Fluid");
    equal_order     = prm.get("Element") == "equal-order";
    velocity_degree = prm.get_integer("Velocity degree");
    check_input(equal_order || velocity_degree >= 2,
                "`Element = taylor-hood` in `subsection Fluid` needs `Velocity degree` >= 2 "
                "(Q2/Q1 or higher); for linear velocity set `Element = equal-order`.");
    bdf2            = prm.get("Time scheme") == "bdf2";
    max_cfl         = prm.get_double("Maximum CFL");
    laplacian_form  = prm.get("Viscous term") == "laplacian";
    grad_div        = prm.get_double("Grad-div coefficient");
    nitsche_penalty = prm.get_double("Weak no-slip penalty");
    check_input(nitsche_penalty > 0,
                "`Weak no-slip penalty` in `subsection Fluid` must be > 0 (it is " +
                  prm.get("Weak no-slip penalty") + "); 10 is a safe value.");
    gravity         = get_point<dim>(prm, "Gravity", where);
    reference_point = get_point<dim>(prm, "Reference point", where);

    density.parse(prm, "Density", 1, where);
    viscosity.parse(prm, "Viscosity", 1, where);
    void_fraction.parse(prm, "Void fraction", 1, where);
    exchange.parse(prm, "Exchange coefficient", 1, where);
    particle_velocity.parse(prm, "Particle velocity", dim, where);
    body_force.parse(prm, "Body force", dim, where);
    initial_velocity.parse(prm, "Initial velocity", dim, where);
    prm.enter_subsection("Exact solution");
    has_exact_solution = !trim(prm.get("Function expression")).empty();
    prm.leave_subsection();
    if (has_exact_solution)
      exact_solution.parse(prm, "Exact solution", dim + 1, where, true);

    if (density.is_constant())
      check_input(density.constant() > 0,
                  "`Function expression` in `subsection Fluid / subsection Density` must be "
                  "> 0.");
    if (viscosity.is_constant())
      check_input(viscosity.constant() > 0,
                  "`Function expression` in `subsection Fluid / subsection Viscosity` must "
                  "be > 0.");
    if (void_fraction.is_constant())
      check_input(void_fraction.constant() > 0 && void_fraction.constant() <= 1,
                  "`Function expression` in `subsection Fluid / subsection Void fraction` "
                  "must lie in (0, 1].");
    check_input(!laplacian_form || (viscosity.is_constant() && void_fraction.is_constant()),
                "`Viscous term = laplacian` in `subsection Fluid` needs a constant viscosity "
                "and void fraction; use `Viscous term = stress`.");

    const std::string rho_ref = trim(prm.get("Reference density"));
    if (rho_ref == "auto")
      {
        check_input(density.is_constant(),
                    "`Reference density = auto` in `subsection Fluid` needs a constant "
                    "density; give rho_ref (e.g. the water density) as a number.");
        reference_density = density.constant();
      }
    else
      {
        char *end         = nullptr;
        reference_density = std::strtod(rho_ref.c_str(), &end);
        check_input(*end == '\0' && reference_density >= 0,
                    "`Reference density` in `subsection Fluid` must be `auto` or a number "
                    ">= 0 (it is '" +
                      rho_ref + "').");
      }

    prm.enter_subsection("Nonlinear solver");
    newton            = prm.get("Method") == "newton";
    newton_tolerance  = prm.get_double("Tolerance");
    newton_relative   = prm.get_double("Relative tolerance");
    newton_max        = prm.get_integer("Maximum iterations");
    jacobian_reuse    = prm.get_bool("Jacobian reuse");
    reuse_contraction = prm.get_double("Reuse contraction");
    check_input(newton_tolerance > 0 || newton_relative > 0,
                "`Tolerance` or `Relative tolerance` in `subsection Fluid / subsection "
                "Nonlinear solver` must be > 0.");
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    linear_method        = prm.get("Method");
    preconditioner       = prm.get("Preconditioner");
    direct_solver        = prm.get("Direct solver");
    linear_tolerance     = prm.get_double("Relative tolerance");
    linear_max           = prm.get_integer("Maximum iterations");
    ilu_fill             = prm.get_double("ILU fill");
    reuse_preconditioner = prm.get_bool("Reuse preconditioner");
    prm.leave_subsection();
    check_input(linear_method == "direct" || equal_order,
                "`Method = gmres` in `subsection Fluid / subsection Linear solver` works on the "
                "monolithic matrix, whose pressure block is zero for Taylor-Hood elements: "
                "use `Method = direct`, or `Element = equal-order`.");

    prm.enter_subsection("Forces");
    const std::string force_name = trim(prm.get("Boundary"));
    if (!force_name.empty())
      {
        force_boundary =
          context.boundaries.id(force_name, "Boundary` in `subsection Fluid / subsection Forces");
        check_input(reference_density > 0,
                    "The force coefficients of `subsection Fluid / subsection Forces` divide by "
                    "`Reference density`, which is 0: set it > 0 in `subsection Fluid`.");
      }
    force_velocity = get_positive(prm, "Reference velocity", where + " / subsection Forces");
    force_length   = get_positive(prm, "Reference length", where + " / subsection Forces");
    prm.leave_subsection();

    for (const auto &item : split_and_trim(prm.get("Pressure points"), ';'))
      {
        const auto numbers = split_and_trim(item, ',');
        check_input(numbers.size() == dim,
                    "`Pressure points` in `subsection Fluid`: '" + item + "' needs " +
                      std::to_string(dim) + " comma-separated coordinates.");
        Point<dim> p;
        for (unsigned int d = 0; d < dim; ++d)
          {
            char *end = nullptr;
            p[d]      = std::strtod(numbers[d].c_str(), &end);
            check_input(*end == '\0',
                        "`Pressure points` in `subsection Fluid`: '" + numbers[d] +
                          "' is not a number.");
          }
        pressure_points.push_back(p);
      }
    for (const auto &name : split_and_trim(prm.get("Flow rate boundaries"), ','))
      flow_rate_boundaries.push_back(
        context.boundaries.id(name, "Flow rate boundaries` in `subsection Fluid"));
    pressure_drop_boundaries.clear();
    const auto drop_names = split_and_trim(prm.get("Pressure drop boundaries"), ',');
    check_input(drop_names.empty() || drop_names.size() == 2,
                "`Pressure drop boundaries` in `subsection Fluid` needs two boundary names "
                "'a, b' (or nothing).");
    for (const auto &name : drop_names)
      pressure_drop_boundaries.push_back(
        context.boundaries.id(name, "Pressure drop boundaries` in `subsection Fluid"));
    prm.leave_subsection();

    // Boundary conditions, by name.
    pin_pressure = true;
    prm.enter_subsection("Boundary conditions");
    for (const auto &[id, boundary_name] : context.boundaries.names)
      {
        const std::string here = "subsection Boundary conditions / subsection " + boundary_name;
        prm.enter_subsection(boundary_name);
        const std::string type = prm.get("Fluid");
        check_input(
          type != "unset",
          "Boundary '" + boundary_name +
            "' has no fluid condition: set `Fluid = no-slip|weak no-slip|velocity|superficial "
            "velocity|slip|outflow|pressure` in `" +
            here + "`.");
        FluidBoundary t    = type == "no-slip"      ? FluidBoundary::no_slip :
                             type == "weak no-slip" ? FluidBoundary::weak_no_slip :
                             type == "velocity"     ? FluidBoundary::velocity :
                             type == "slip"         ? FluidBoundary::slip :
                             type == "outflow"      ? FluidBoundary::outflow :
                             type == "pressure"     ? FluidBoundary::pressure :
                                                      FluidBoundary::superficial;
        boundary_types[id] = t;
        if (t == FluidBoundary::velocity || t == FluidBoundary::superficial)
          {
            prm.enter_subsection("Fluid velocity");
            boundary_velocity[id] =
              parse_function<dim>(prm, dim, here + " / subsection Fluid velocity");
            prm.leave_subsection();
          }
        if (t == FluidBoundary::pressure)
          boundary_pressure[id] = prm.get_double("Fluid pressure");
        if (t == FluidBoundary::outflow || t == FluidBoundary::pressure)
          pin_pressure = false;
        if (t == FluidBoundary::weak_no_slip)
          {
            has_weak_walls = true;
            // The force is the residual at the boundary's velocity dofs, which a weakly
            // imposed tangential velocity leaves zero.
            check_input(id != force_boundary,
                        "`Boundary = " + boundary_name +
                          "` in `subsection Fluid / subsection Forces` has `Fluid = weak "
                          "no-slip`: forces are measured on `no-slip` boundaries only; set "
                          "`Fluid = no-slip` in `" +
                          here + "`.");
          }
        prm.leave_subsection();
      }
    prm.leave_subsection();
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
  NavierStokes<dim>::find_force_dofs()
  {
    // The owned, unconstrained velocity dofs on the force boundary, with their component.
    // Faces of ghost cells count too: an owned dof may lie on a face only a ghost has.
    force_dofs.clear();
    if (force_boundary == numbers::invalid_boundary_id)
      return;
    std::map<types::global_dof_index, unsigned int> found;
    std::vector<types::global_dof_index>            face_dofs(fe->n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if ((cell->is_locally_owned() || cell->is_ghost()) && cell->at_boundary())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == force_boundary)
            {
              cell->face(f)->get_dof_indices(face_dofs);
              for (unsigned int i = 0; i < face_dofs.size(); ++i)
                {
                  const unsigned int c = fe->face_system_to_component_index(i).first;
                  if (c < dim && owned.is_element(face_dofs[i]) &&
                      !hanging_constraints.is_constrained(face_dofs[i]))
                    found[face_dofs[i]] = c;
                }
            }
    force_dofs.assign(found.begin(), found.end());
  }



  template <int dim>
  void
  NavierStokes<dim>::make_constraints(const double time,
                                      const bool   homogeneous_too,
                                      const bool   with_void_fraction)
  {
    // A `superficial velocity` boundary divides by alpha_f, which the coefficient sources
    // (the grains) give only once they are set up: before the first solve (setup,
    // initial conditions) it takes alpha_f = 1.
    const ComponentMask velocity_mask = fe->component_mask(velocities);
    for (const bool homogeneous : {true, false})
      {
        if (homogeneous && !homogeneous_too)
          continue;
        AffineConstraints<double> &c = homogeneous ? zero_constraints : nonzero_constraints;
        c.clear();
        c.reinit(relevant);
        DoFTools::make_hanging_node_constraints(dof_handler, c);
        std::set<types::boundary_id> slip;
        for (const auto &[id, type] : boundary_types)
          {
            const bool prescribed =
              type == FluidBoundary::velocity || type == FluidBoundary::superficial;
            if (type == FluidBoundary::no_slip || (prescribed && homogeneous))
              VectorTools::interpolate_boundary_values(context.mapping,
                                                       dof_handler,
                                                       id,
                                                       Functions::ZeroFunction<dim>(dim + 1),
                                                       c,
                                                       velocity_mask);
            else if (type == FluidBoundary::superficial && with_void_fraction)
              add_superficial_velocity(id, time, c);
            else if (prescribed)
              VectorTools::interpolate_boundary_values(
                context.mapping,
                dof_handler,
                id,
                BoundaryVelocity<dim>(*boundary_velocity.at(id), time),
                c,
                velocity_mask);
            else if (type == FluidBoundary::slip || type == FluidBoundary::weak_no_slip)
              slip.insert(id);
          }
        if (!slip.empty())
          VectorTools::compute_no_normal_flux_constraints(dof_handler, 0, slip, c, context.mapping);
        if (pin_pressure)
          {
            // Enclosed flow: p* is fixed at one pressure dof (and its mean set to zero
            // after each solve).
            types::global_dof_index pin = numbers::invalid_dof_index;
            for (const auto i : pressure_dofs)
              if (!c.is_constrained(i))
                {
                  pin = i;
                  break;
                }
            pin = dealii::Utilities::MPI::min(pin, comm);
            if (relevant.is_element(pin) && !c.is_constrained(pin))
              c.add_line(pin);
          }
        c.close();
      }
  }



  template <int dim>
  void
  NavierStokes<dim>::add_superficial_velocity(const types::boundary_id   id,
                                              const double               time,
                                              AffineConstraints<double> &constraints)
  {
    // Seed eq. 4 carries the flux alpha_f u: an inlet into a bed that starts at the boundary
    // prescribes the superficial velocity U = alpha_f u, i.e. the interstitial u = U / alpha_f
    // at each velocity dof. The product of the two interpolants differs from U between the
    // dofs; one factor per boundary makes the discrete inflow exactly that of U (else the
    // continuity equation, with all other boundaries prescribed, would be incompatible).
    FunctionParser<dim> &velocity = *boundary_velocity.at(id);
    velocity.set_time(time);
    const Quadrature<dim> at_support(fe->get_unit_support_points());
    FEValues<dim> support_values(context.mapping, *fe, at_support, update_quadrature_points);
    const QGauss<dim - 1>                     q_face(velocity_degree + 1);
    FEFaceValues<dim>                         face_values(context.mapping,
                                  *fe,
                                  q_face,
                                  update_values | update_normal_vectors | update_quadrature_points |
                                    update_JxW_values);
    const unsigned int                        n_dofs = fe->n_dofs_per_cell();
    std::vector<types::global_dof_index>      dofs(n_dofs);
    std::vector<double>                       alpha(n_dofs), local(n_dofs);
    std::map<types::global_dof_index, double> values;
    ExactSum                                  wanted, carried;
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        if (!(cell->is_locally_owned() || cell->is_ghost()) || !cell->at_boundary())
          continue;
        bool on_boundary = false;
        for (const auto f : cell->face_indices())
          on_boundary |= cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id;
        if (!on_boundary)
          continue;
        support_values.reinit(cell);
        fill_coefficients(cell, support_values.get_quadrature_points());
        alpha = coefficients.void_fraction;
        cell->get_dof_indices(dofs);
        for (const auto f : cell->face_indices())
          {
            if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != id)
              continue;
            std::fill(local.begin(), local.end(), 0.);
            for (unsigned int i = 0; i < n_dofs; ++i)
              if (shape_component[i] < dim && fe->has_support_on_face(i, f))
                {
                  AssertThrow(alpha[i] > 0, ExcInternalError());
                  local[i] =
                    velocity.value(support_values.quadrature_point(i), shape_component[i]) /
                    alpha[i];
                  values[dofs[i]] = local[i];
                }
            if (!cell->is_locally_owned())
              continue;
            face_values.reinit(cell, f);
            fill_coefficients(cell, face_values.get_quadrature_points());
            for (unsigned int q = 0; q < q_face.size(); ++q)
              {
                const Point<dim>     &x   = face_values.quadrature_point(q);
                const Tensor<1, dim> &n   = face_values.normal_vector(q);
                double                u_n = 0, big_u_n = 0;
                for (unsigned int i = 0; i < n_dofs; ++i)
                  if (local[i] != 0)
                    u_n += local[i] * face_values.shape_value(i, q) * n[shape_component[i]];
                for (unsigned int c = 0; c < dim; ++c)
                  big_u_n += velocity.value(x, c) * n[c];
                wanted += big_u_n * face_values.JxW(q);
                carried += coefficients.void_fraction[q] * u_n * face_values.JxW(q);
              }
          }
      }
    std::vector<ExactSum> sums{wanted, carried};
    ExactSum::reduce(sums, comm);
    const double factor = sums[1].value() != 0 ? sums[0].value() / sums[1].value() : 1.;
    for (const auto &[dof, value] : values)
      if (!constraints.is_constrained(dof))
        {
          constraints.add_line(dof);
          constraints.set_inhomogeneity(dof, factor * value);
        }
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
  NavierStokes<dim>::fill_coefficients(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                       const std::vector<Point<dim>>                        &points)
  {
    const unsigned int n = points.size();
    coefficients.resize(n);
    const TimeState &t           = context.time;
    const double     t_new       = t.time;
    const bool       alpha_fixed = void_fraction.is_constant();
    density.set_time(t_new);
    viscosity.set_time(t_new);
    exchange.set_time(t_new);
    particle_velocity.set_time(t_new);
    body_force.set_time(t_new);
    void_fraction.set_time(t_new);
    for (unsigned int q = 0; q < n; ++q)
      {
        const Point<dim> &p                    = points[q];
        coefficients.density[q]                = density.value(p);
        coefficients.viscosity[q]              = viscosity.value(p);
        coefficients.viscosity_gradient[q]     = viscosity.gradient(p);
        coefficients.void_fraction[q]          = void_fraction.value(p);
        coefficients.void_fraction_gradient[q] = void_fraction.gradient(p);
        coefficients.exchange_coefficient[q]   = exchange.value(p);
        coefficients.particle_velocity[q]      = particle_velocity.vector_value(p);
        coefficients.force[q]                  = body_force.vector_value(p);
        coefficients.void_fraction_rate[q]     = 0;
      }
    if (!alpha_fixed && !t.steady)
      {
        // d(alpha)/dt with the weights of the time scheme, so that the discrete
        // continuity equation matches the discrete momentum equation.
        alpha_old.resize(n);
        alpha_older.resize(n);
        void_fraction.set_time(t_new - t.dt);
        for (unsigned int q = 0; q < n; ++q)
          alpha_old[q] = void_fraction.value(points[q]);
        if (a2 != 0)
          {
            void_fraction.set_time(t_new - t.dt - t.dt_old);
            for (unsigned int q = 0; q < n; ++q)
              alpha_older[q] = void_fraction.value(points[q]);
          }
        for (unsigned int q = 0; q < n; ++q)
          coefficients.void_fraction_rate[q] = a0 * coefficients.void_fraction[q] +
                                               a1 * alpha_old[q] +
                                               (a2 != 0 ? a2 * alpha_older[q] : 0.);
        void_fraction.set_time(t_new);
      }
    for (const auto &source : sources)
      source->fill(cell->active_cell_index(), points, coefficients);
  }



  template <int dim>
  void
  NavierStokes<dim>::local_system(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                  FEValues<dim>                                        &fe_values,
                                  FEFaceValues<dim>  &fe_face_values,
                                  const bool          matrix,
                                  FullMatrix<double> &local_matrix,
                                  Vector<double>     &local_rhs)
  {
    const unsigned int n_dofs             = fe->n_dofs_per_cell();
    const unsigned int n_q                = fe_values.n_quadrature_points;
    const bool         second_derivatives = equal_order && velocity_degree > 1;
    fe_values.reinit(cell);
    fill_coefficients(cell, fe_values.get_quadrature_points());

    // Present state and history at the quadrature points (scratch kept between cells:
    // no allocation in the cell loop).
    ScratchData &sd = scratch;
    sd.resize(n_q, n_dofs);
    auto &u = sd.u, &u_old = sd.u_old, &u_older = sd.u_older, &grad_p = sd.grad_p;
    auto &hess_u = sd.hess_u;
    auto &grad_u = sd.grad_u;
    auto &p = sd.p, &div_u = sd.div_u;
    // The cell's dof values, read once per vector, and the fields at the quadrature
    // points summed over the shape functions (one component each).
    const bool transient = !context.time.steady;
    cell->get_dof_values(present, sd.local_present);
    if (transient)
      {
        cell->get_dof_values(old_solution, sd.local_old);
        if (a2 != 0)
          cell->get_dof_values(older_solution, sd.local_older);
      }
    for (unsigned int q = 0; q < n_q; ++q)
      {
        u[q]       = 0;
        u_old[q]   = 0;
        u_older[q] = 0;
        grad_u[q]  = 0;
        grad_p[q]  = 0;
        p[q]       = 0;
        hess_u[q]  = 0;
        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            const unsigned int    c  = shape_component[i];
            const double          N  = fe_values.shape_value(i, q);
            const Tensor<1, dim> &gN = fe_values.shape_grad(i, q);
            const double          U  = sd.local_present(i);
            if (c < dim)
              {
                u[q][c] += U * N;
                grad_u[q][c] += U * gN;
                if (transient)
                  {
                    u_old[q][c] += sd.local_old(i) * N;
                    if (a2 != 0)
                      u_older[q][c] += sd.local_older(i) * N;
                  }
                if (second_derivatives)
                  hess_u[q][c] += U * fe_values.shape_hessian(i, q);
              }
            else
              {
                p[q] += U * N;
                grad_p[q] += U * gN;
              }
          }
        div_u[q] = trace(grad_u[q]);
      }

    // (the Jacobian's per-shape-function values: N_i, grad N_i, grad N_i . u, and the
    // Laplacian and grad div of a velocity function)
    auto &lap_phi = sd.lap_phi, &grad_div_phi = sd.grad_div_phi;
    auto &shape_value = sd.shape_value, &shape_grad_u = sd.shape_grad_u;
    auto &shape_grad = sd.shape_grad;

    const double h  = element_size<dim>(cell->measure(), velocity_degree);
    const double dt = context.time.dt;
    local_matrix    = 0;
    local_rhs       = 0;

    for (unsigned int q = 0; q < n_q; ++q)
      {
        const double          rho    = coefficients.density[q];
        const double          mu     = coefficients.viscosity[q];
        const double          alpha  = coefficients.void_fraction[q];
        const Tensor<1, dim> &galpha = coefficients.void_fraction_gradient[q];
        const double          K      = coefficients.exchange_coefficient[q];
        const Tensor<1, dim> &gmu    = coefficients.viscosity_gradient[q];
        const double          JxW    = fe_values.JxW(q);

        Tensor<1, dim> u_t;
        if (transient)
          u_t = a0 * u[q] + a1 * u_old[q] + (a2 != 0 ? a2 * u_older[q] : Tensor<1, dim>());
        const Tensor<1, dim> convection = grad_u[q] * u[q];
        const Tensor<1, dim> f          = alpha * (rho - reference_density) * gravity +
                                 coefficients.force[q] + K * coefficients.particle_velocity[q];
        const Tensor<2, dim> sym_grad = grad_u[q] + transpose(grad_u[q]);
        Tensor<2, dim>       tau      = laplacian_form ? mu * grad_u[q] : mu * sym_grad;
        if (!laplacian_form)
          for (unsigned int d = 0; d < dim; ++d)
            tau[d][d] -= 2. / 3. * mu * div_u[q];

        // div(alpha tau(v)) in strong form, from the Laplacian, grad div, gradient and
        // divergence of v (equal order: SUPG/PSPG need the whole strong residual to be
        // consistent, with variable mu and alpha too).
        const auto div_alpha_tau = [&](const Tensor<1, dim> &lap,
                                       const Tensor<1, dim> &grad_div,
                                       const Tensor<2, dim> &g,
                                       const double          div) {
          if (laplacian_form)
            return Tensor<1, dim>(alpha * mu * lap);
          const Tensor<2, dim> S = g + transpose(g);
          Tensor<2, dim>       t = mu * S;
          for (unsigned int d = 0; d < dim; ++d)
            t[d][d] -= 2. / 3. * mu * div;
          return Tensor<1, dim>(
            alpha * (mu * (lap + grad_div) + S * gmu - 2. / 3. * (mu * grad_div + div * gmu)) +
            t * galpha);
        };

        // Strong residuals (momentum per volume, continuity).
        const Tensor<1, dim> inertia = alpha * rho * (u_t + convection);
        Tensor<1, dim>       R_m     = inertia + alpha * grad_p[q] + K * u[q] - f;
        if (equal_order)
          {
            Tensor<1, dim> lap, grad_div;
            if (second_derivatives)
              for (unsigned int c = 0; c < dim; ++c)
                for (unsigned int i = 0; i < dim; ++i)
                  {
                    lap[c] += hess_u[q][c][i][i];
                    grad_div[i] += hess_u[q][c][i][c];
                  }
            R_m -= div_alpha_tau(lap, grad_div, grad_u[q], div_u[q]);
          }
        const double R_c = alpha * div_u[q] + galpha * u[q] + coefficients.void_fraction_rate[q];

        // Stabilisation parameters.
        double tau_m = 0, tau_c = grad_div;
        if (equal_order)
          {
            const double nu = mu / rho;
            const double U  = u[q].norm();
            tau_m = 1. / std::sqrt((transient ? 4. / (dt * dt) : 0.) + 4. * U * U / (h * h) +
                                   9. * 16. * nu * nu / (h * h * h * h));
            tau_c += rho * U * h / 2.;
          }

        // The residual: each shape function of the FESystem has one non-zero
        // component c (N e_c for the velocity, N for the pressure).
        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            const unsigned int    c  = shape_component[i];
            const double          N  = fe_values.shape_value(i, q);
            const Tensor<1, dim> &gN = fe_values.shape_grad(i, q);
            double                r;
            if (c < dim)
              {
                r = (inertia[c] + K * u[q][c] - f[c] - p[q] * galpha[c]) * N +
                    alpha * (tau[c] * gN) + (tau_c * R_c - p[q] * alpha) * gN[c];
                if (equal_order)
                  r += tau_m * (gN * u[q]) * R_m[c];
              }
            else
              {
                r = N * R_c;
                if (equal_order)
                  r += tau_m / rho * (gN * R_m);
              }
            local_rhs(i) -= r * JxW;
          }

        if (!matrix)
          continue;
        // The Jacobian. Each shape function i of the FESystem has one non-zero component
        // c_i: a velocity function is phi_i = N_i e_c, grad phi_i = e_c (x) grad N_i; a
        // pressure function is psi_i = N_i. The j side is built as tensors (the strong
        // residuals' derivatives); the i side is written out per component, which
        // leaves out the products with zeros of the tensor forms.
        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            const unsigned int c = shape_component[i];
            shape_value[i]       = fe_values.shape_value(i, q);
            shape_grad[i]        = fe_values.shape_grad(i, q);
            shape_grad_u[i]      = shape_grad[i] * u[q];
            if (second_derivatives && c < dim)
              {
                const Tensor<2, dim> hess = fe_values.shape_hessian(i, q);
                lap_phi[i]                = Tensor<1, dim>();
                grad_div_phi[i]           = Tensor<1, dim>();
                lap_phi[i][c]             = trace(hess);
                for (unsigned int d = 0; d < dim; ++d)
                  grad_div_phi[i][d] = hess[d][c];
              }
          }

        for (unsigned int j = 0; j < n_dofs; ++j)
          {
            // Derivatives of the strong residuals in direction of shape function j.
            const unsigned int    cj  = shape_component[j];
            const bool            vj  = cj < dim;
            const double          Nj  = shape_value[j];
            const Tensor<1, dim> &gNj = shape_grad[j];
            Tensor<1, dim>        phi_j;
            Tensor<2, dim>        grad_phi_j;
            double                div_phi_j = 0, psi_j = 0;
            Tensor<1, dim>        grad_psi_j;
            if (vj)
              {
                phi_j[cj]      = Nj;
                grad_phi_j[cj] = gNj;
                div_phi_j      = gNj[cj];
              }
            else
              {
                psi_j      = Nj;
                grad_psi_j = gNj;
              }
            Tensor<1, dim> dinertia = alpha * rho * (a0 * phi_j + grad_phi_j * u[q]);
            if (newton)
              dinertia += alpha * rho * (grad_u[q] * phi_j);
            Tensor<2, dim> dtau;
            if (laplacian_form)
              dtau = mu * grad_phi_j;
            else
              {
                dtau = mu * (grad_phi_j + transpose(grad_phi_j));
                for (unsigned int d = 0; d < dim; ++d)
                  dtau[d][d] -= 2. / 3. * mu * div_phi_j;
              }
            const double   dR_c = alpha * div_phi_j + galpha * phi_j;
            Tensor<1, dim> dR_m;
            if (equal_order)
              {
                const Tensor<1, dim> zero;
                dR_m = dinertia -
                       div_alpha_tau(vj ? lap_phi[j] : zero,
                                     vj ? grad_div_phi[j] : zero,
                                     grad_phi_j,
                                     div_phi_j) +
                       alpha * grad_psi_j + K * phi_j;
              }
            const double KN_j = K * Nj;
            for (unsigned int i = 0; i < n_dofs; ++i)
              {
                const unsigned int    c  = shape_component[i];
                const double          N  = shape_value[i];
                const Tensor<1, dim> &gN = shape_grad[i];
                double                a;
                if (c < dim)
                  {
                    a = dinertia[c] * N + alpha * (dtau[c] * gN) -
                        psi_j * (alpha * gN[c] + galpha[c] * N) + (c == cj ? KN_j * N : 0.) +
                        tau_c * dR_c * gN[c];
                    if (equal_order)
                      {
                        a += tau_m * shape_grad_u[i] * dR_m[c];
                        if (newton && vj)
                          a += tau_m * gN[cj] * Nj * R_m[c];
                      }
                  }
                else
                  {
                    a = N * dR_c;
                    if (equal_order)
                      a += tau_m / rho * (gN * dR_m);
                  }
                local_matrix(i, j) += a * JxW;
              }
          }
      }

    // Traction of `pressure` boundaries: alpha (tau - p* I) n = -p0 alpha n.
    if (!boundary_pressure.empty() && cell->at_boundary())
      for (const auto face : cell->face_indices())
        if (cell->face(face)->at_boundary() &&
            boundary_pressure.count(cell->face(face)->boundary_id()) == 1)
          {
            const double p0 = boundary_pressure.at(cell->face(face)->boundary_id());
            fe_face_values.reinit(cell, face);
            void_fraction.set_time(context.time.time);
            for (unsigned int q = 0; q < fe_face_values.n_quadrature_points; ++q)
              {
                const double alpha = void_fraction.value(fe_face_values.quadrature_point(q));
                for (unsigned int i = 0; i < n_dofs; ++i)
                  local_rhs(i) -=
                    p0 * alpha *
                    (fe_face_values[velocities].value(i, q) * fe_face_values.normal_vector(q)) *
                    fe_face_values.JxW(q);
              }
          }

    // `weak no-slip` faces (Nitsche): u.n = 0 is a constraint, so the test functions are
    // tangential there and the terms act on the tangential velocity. Residual
    //   - alpha (tau(u) - p* I) n . v  - alpha (tau(v) n) . u  + beta u . v,
    // beta = gamma k^2 alpha mu / h_n: consistent (the exact u = 0 makes the last two
    // vanish and the first is the boundary term of the integration by parts) and
    // symmetric, so the Jacobian below is exact (the terms are linear in u and p*).
    if (has_weak_walls && cell->at_boundary())
      for (const auto face : cell->face_indices())
        {
          if (!cell->face(face)->at_boundary())
            continue;
          const auto type = boundary_types.find(cell->face(face)->boundary_id());
          if (type == boundary_types.end() || type->second != FluidBoundary::weak_no_slip)
            continue;
          fe_face_values.reinit(cell, face);
          fill_coefficients(cell, fe_face_values.get_quadrature_points());
          const double h_n  = cell->measure() / cell->face(face)->measure();
          const double k2   = double(velocity_degree) * velocity_degree;
          auto        &phi  = sd.phi;
          auto        &gphi = sd.grad_phi;
          auto        &psi  = sd.psi;
          for (unsigned int q = 0; q < fe_face_values.n_quadrature_points; ++q)
            {
              const double          mu    = coefficients.viscosity[q];
              const double          alpha = coefficients.void_fraction[q];
              const Tensor<1, dim> &n     = fe_face_values.normal_vector(q);
              const double          beta  = nitsche_penalty * k2 * alpha * mu / h_n;
              const double          JxW   = fe_face_values.JxW(q);
              // Viscous traction tau(w) n of a velocity field w with gradient g.
              const auto traction = [&](const Tensor<2, dim> &g) {
                if (laplacian_form)
                  return Tensor<1, dim>(mu * (g * n));
                Tensor<1, dim> t = mu * ((g + transpose(g)) * n);
                t -= 2. / 3. * mu * trace(g) * n;
                return t;
              };
              Tensor<1, dim> uq;
              Tensor<2, dim> gu;
              double         pq = 0;
              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  phi[i]  = fe_face_values[velocities].value(i, q);
                  gphi[i] = fe_face_values[velocities].gradient(i, q);
                  psi[i]  = fe_face_values[pressure].value(i, q);
                  uq += sd.local_present(i) * phi[i];
                  gu += sd.local_present(i) * gphi[i];
                  pq += sd.local_present(i) * psi[i];
                }
              const Tensor<1, dim> t_u = alpha * (traction(gu) - pq * n);
              // tau(phi_j) n once per shape function (not per pair in the Jacobian)
              auto &tr = sd.face_traction;
              for (unsigned int j = 0; j < n_dofs; ++j)
                tr[j] = traction(gphi[j]);
              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  const Tensor<1, dim> t_v = alpha * tr[i];
                  local_rhs(i) -= (-(t_u * phi[i]) - t_v * uq + beta * (uq * phi[i])) * JxW;
                  if (!matrix)
                    continue;
                  for (unsigned int j = 0; j < n_dofs; ++j)
                    {
                      const Tensor<1, dim> t_w = alpha * (tr[j] - psi[j] * n);
                      local_matrix(i, j) +=
                        (-(t_w * phi[i]) - t_v * phi[j] + beta * (phi[j] * phi[i])) * JxW;
                    }
                }
            }
        }
  }



  template <int dim>
  double
  NavierStokes<dim>::assemble(const bool matrix)
  {
    SectionTimer::Scope scope(context.timer, matrix ? "fluid assembly" : "fluid residual");
    assemble_into(matrix, zero_constraints, system_rhs);
    return system_rhs.l2_norm();
  }



  template <int dim>
  void
  NavierStokes<dim>::assemble_into(const bool                       matrix,
                                   const AffineConstraints<double> &constraints,
                                   VectorType                      &rhs)
  {
    const QGauss<dim>     quadrature(velocity_degree + 1);
    const QGauss<dim - 1> face_quadrature(velocity_degree + 1);
    UpdateFlags           flags =
      update_values | update_gradients | update_quadrature_points | update_JxW_values;
    if (equal_order && velocity_degree > 1)
      flags |= update_hessians;
    FEValues<dim>                        fe_values(context.mapping, *fe, quadrature, flags);
    FEFaceValues<dim>                    fe_face_values(context.mapping,
                                     *fe,
                                     face_quadrature,
                                     update_values | update_normal_vectors |
                                       update_quadrature_points | update_JxW_values |
                                       (has_weak_walls ? update_gradients : update_default));
    const unsigned int                   n_dofs = fe->n_dofs_per_cell();
    FullMatrix<double>                   local_matrix(n_dofs, n_dofs);
    Vector<double>                       local_rhs(n_dofs);
    std::vector<types::global_dof_index> dof_indices(n_dofs);
    if (matrix)
      system_matrix = 0;
    rhs = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          local_system(cell, fe_values, fe_face_values, matrix, local_matrix, local_rhs);
          cell->get_dof_indices(dof_indices);
          if (matrix)
            constraints.distribute_local_to_global(local_matrix,
                                                   local_rhs,
                                                   dof_indices,
                                                   system_matrix,
                                                   rhs);
          else
            constraints.distribute_local_to_global(local_rhs, dof_indices, rhs);
        }
    if (matrix)
      system_matrix.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);
  }



  template <int dim>
  unsigned int
  NavierStokes<dim>::solve_linear(VectorType &update, const double residual)
  {
    SectionTimer::Scope scope(context.timer, "fluid linear solve");
    update = 0;
    if (linear_method == "direct")
      {
        direct->solve(update, system_rhs);
        return 1;
      }

    if (!preconditioner_object)
      {
        SectionTimer::Scope inner(context.timer, "fluid preconditioner");
        if (preconditioner == "ilu")
          {
            auto ilu = std::make_unique<TrilinosWrappers::PreconditionILU>();
            ilu->initialize(
              system_matrix,
              TrilinosWrappers::PreconditionILU::AdditionalData(static_cast<unsigned int>(ilu_fill),
                                                                1e-12,
                                                                1.0,
                                                                0));
            preconditioner_object = std::move(ilu);
          }
        else
          {
            auto amg = std::make_unique<TrilinosWrappers::PreconditionAMG>();
            TrilinosWrappers::PreconditionAMG::AdditionalData data;
            data.elliptic              = false;
            data.higher_order_elements = velocity_degree > 1;
            data.n_cycles              = 1;
            data.w_cycle               = false;
            data.aggregation_threshold = 1e-14;
            data.smoother_sweeps       = 2;
            data.smoother_type         = "ILU";
            data.coarse_type           = "Amesos-KLU";
            DoFTools::extract_constant_modes(dof_handler,
                                             ComponentMask(dim + 1, true),
                                             data.constant_modes);
            amg->initialize(system_matrix, data);
            preconditioner_object = std::move(amg);
          }
      }
    SolverControl control(linear_max, std::max(linear_tolerance * residual, 1e-15), false, false);
    SolverGMRES<VectorType> solver(control, SolverGMRES<VectorType>::AdditionalData(200, true));
    try
      {
        solver.solve(system_matrix, update, system_rhs, *preconditioner_object);
      }
    catch (const SolverControl::NoConvergence &e)
      {
        std::ostringstream message;
        message << "The fluid's GMRES did not converge at step " << context.time.step
                << " (t = " << context.time.time << " s): residual " << e.last_residual << " after "
                << e.last_step << " iterations (target " << control.tolerance()
                << "). Raise `Maximum iterations` or use `Preconditioner = "
                   "amg` in `subsection Fluid / subsection Linear solver`, or reduce `Time step`.";
        throw RunError(message.str());
      }
    if (!reuse_preconditioner || control.last_step() > 100)
      preconditioner_object.reset();
    return control.last_step();
  }



  template <int dim>
  std::string
  NavierStokes<dim>::locate_non_finite() const
  {
    std::vector<types::global_dof_index> dofs(fe->n_dofs_per_cell());
    Point<dim>                           where;
    int                                  found = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && !found)
        {
          cell->get_dof_indices(dofs);
          for (const auto i : dofs)
            if (!std::isfinite(present[i]) ||
                (system_rhs.in_local_range(i) && !std::isfinite(system_rhs[i])))
              {
                where = cell->center();
                found = 1;
                break;
              }
        }
    const int rank =
      dealii::Utilities::MPI::min(found ? static_cast<int>(
                                            dealii::Utilities::MPI::this_mpi_process(comm)) :
                                          std::numeric_limits<int>::max(),
                                  comm);
    if (rank == std::numeric_limits<int>::max())
      return "somewhere in the residual";
    where = dealii::Utilities::MPI::broadcast(comm, where, rank);
    std::ostringstream s;
    s << "first in the cell at (" << where << ") (solution or residual)";
    return s.str();
  }



  template <int dim>
  void
  NavierStokes<dim>::newton_solve()
  {
    make_constraints(context.time.time, false, true);
    // Initial guess: the last solution, extrapolated linearly in time when there is
    // a history (halves the Newton iterations of smooth transients), with this
    // step's boundary values.
    VectorType guess(owned, comm);
    guess = present;
    if (!context.time.steady && steps_done > 0 && context.time.dt_old > 0)
      {
        VectorType older(owned, comm);
        older          = older_solution;
        const double w = context.time.dt / context.time.dt_old;
        guess.sadd(1 + w, -w, older);
      }
    nonzero_constraints.distribute(guess);
    present = guess;

    VectorType update(owned, comm);
    residual_history.clear();
    last_linear_iterations = 0;
    last_jacobian_updates  = 0;
    if (!jacobian_reuse)
      {
        preconditioner_object.reset();
        direct.reset();
      }
    // The factorization of a new Jacobian at `present` (the residual too).
    const auto refresh_jacobian = [&]() {
      assemble(true);
      ++last_jacobian_updates;
      if (linear_method == "direct")
        {
          SectionTimer::Scope scope(context.timer, "fluid factorization");
          // The same pattern as the last factorization's (`direct` is reset with the
          // mesh): its analysis is kept, only the numeric phase is repeated.
          if (!direct)
            direct = std::make_unique<DirectFactorization>();
          if (direct_solver == "mumps")
            {
              // The workspace grows on INFOG(1) = -9 (DirectFactorization); if
              // MUMPS still fails, KLU for the rest of the run.
              if (!direct->refactorize(system_matrix, "Amesos_Mumps", comm, mumps_workspace))
                {
                  direct_solver = "klu";
                  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
                    std::cerr << "vofdem: MUMPS could not factorize the fluid's Jacobian "
                                 "at step "
                              << context.time.step << "; continuing with `Direct solver = klu`."
                              << std::endl;
                }
            }
          if (direct_solver == "klu")
            AssertThrow(direct->refactorize(system_matrix, "Amesos_Klu", comm, mumps_workspace),
                        ExcMessage("KLU could not factorize the fluid's Jacobian at "
                                   "step " +
                                   std::to_string(context.time.step) + "."));
        }
    };

    double     first    = 0;
    double     residual = assemble(false);
    double     trial    = 0;
    VectorType base(owned, comm);
    for (unsigned int it = 0;; ++it)
      {
        residual_history.push_back(residual);
        if (it == 0)
          first = residual;
        if (!std::isfinite(residual))
          {
            std::ostringstream message;
            message << "The fluid solution is not finite at step " << context.time.step
                    << " (t = " << context.time.time << " s), " << locate_non_finite()
                    << ". Reduce `Time step` in `subsection Simulation control` or set `Maximum "
                       "CFL` in `subsection Fluid`; the last good checkpoint is kept.";
            throw RunError(message.str());
          }
        if (residual <= std::max(newton_tolerance, newton_relative * first))
          {
            last_newton_iterations = it;
            last_residual          = residual;
            break;
          }
        if (it == newton_max)
          {
            std::ostringstream message;
            message << "The fluid's " << (newton ? "Newton" : "Picard")
                    << " iteration did not converge at step " << context.time.step
                    << " (t = " << context.time.time << " s) in " << newton_max
                    << " iterations; residuals:";
            for (const double r : residual_history)
              message << ' ' << std::setprecision(3) << r;
            message << " (tolerance " << newton_tolerance
                    << "). Reduce `Time step`, or raise `Maximum iterations` in `subsection "
                       "Fluid / subsection Nonlinear solver`; the last good checkpoint is kept.";
            throw RunError(message.str());
          }
        // A direct solver keeps its factorization while it contracts the residual
        // by `Reuse contraction` per iteration (also into the next step);
        // otherwise the Jacobian is assembled (and factorized) anew.
        const bool contracting =
          it == 0 || residual <= reuse_contraction * residual_history[residual_history.size() - 2];
        const bool reuse = linear_method == "direct" && jacobian_reuse && direct && contracting;
        if (!reuse)
          refresh_jacobian();
        last_linear_iterations += solve_linear(update, residual);
        zero_constraints.distribute(update);

        // Globalisation: the step is kept if it lowers the residual. If not, and the
        // Jacobian was an old one, the step is computed again with the Jacobian of
        // this iterate; then the step is halved (down to 1/64, which is kept whatever
        // its residual, for the iteration limit to decide).
        base         = present;
        bool   stale = reuse;
        double step  = 1;
        for (;;)
          {
            guess = base;
            guess.add(step, update);
            present = guess;
            trial   = assemble(false);
            if (std::isfinite(trial) &&
                (trial < residual || trial <= std::max(newton_tolerance, newton_relative * first)))
              break;
            if (stale)
              {
                present = base;
                refresh_jacobian();
                last_linear_iterations += solve_linear(update, residual);
                zero_constraints.distribute(update);
                stale = false;
                continue;
              }
            if (step <= 1. / 64)
              break;
            step /= 2;
          }
        residual = trial;
      }
    normalize_pressure();
  }



  template <int dim>
  void
  NavierStokes<dim>::normalize_pressure()
  {
    if (!pin_pressure)
      return;
    const double mean = VectorTools::compute_mean_value(context.mapping,
                                                        dof_handler,
                                                        QGauss<dim>(velocity_degree + 1),
                                                        present,
                                                        dim);
    VectorType   owned_vector(owned, comm);
    owned_vector = present;
    for (const auto i : pressure_dofs)
      owned_vector[i] -= mean;
    owned_vector.compress(VectorOperation::insert);
    present = owned_vector;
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
  NavierStokes<dim>::compute_force()
  {
    // Force on a boundary: minus the weak momentum residual tested with the
    // boundary's shape functions (a volume integral that converges at the order
    // of the solution, unlike surface quadrature of gradients).
    last_force = 0;
    if (force_boundary == numbers::invalid_boundary_id)
      return;
    SectionTimer::Scope scope(context.timer, "fluid postprocessing");
    // The residual condensed with the hanging-node constraints only: the sum over the
    // boundary's unconstrained dofs is then the residual of a conforming v_Gamma (whose
    // value at a hanging node next to the boundary interpolates its masters).
    VectorType residual(owned, comm);
    assemble_into(false, hanging_constraints, residual);
    // residual = -F: the force on the body is -F(v), v = e_c on the boundary.
    std::vector<ExactSum> f(dim);
    for (const auto &[dof, component] : force_dofs)
      f[component] += residual[dof];
    ExactSum::reduce(f, comm);
    for (unsigned int d = 0; d < dim; ++d)
      last_force[d] = f[d].value();
  }



  template <int dim>
  void
  NavierStokes<dim>::add_statistics(Statistics &statistics)
  {
    SectionTimer::Scope scope(context.timer, "fluid postprocessing");
    const TimeState    &t = context.time;
    statistics.add_integer("newton_iterations", last_newton_iterations);
    statistics.add_integer("linear_iterations", last_linear_iterations);
    statistics.add_integer("jacobian_updates", last_jacobian_updates);
    statistics.add("fluid_residual", last_residual);
    statistics.add_integer("fluid_dofs", solved_dofs);

    // Volume integrals: kinetic energy, divergence, max |u|, CFL, errors.
    const QGauss<dim>           quadrature(velocity_degree + 2);
    FEValues<dim>               fe_values(context.mapping,
                            *fe,
                            quadrature,
                            update_values | update_gradients | update_quadrature_points |
                              update_JxW_values);
    const unsigned int          n_q = quadrature.size();
    std::vector<Tensor<1, dim>> u(n_q);
    std::vector<Tensor<2, dim>> grad_u(n_q);
    std::vector<double>         div_u(n_q), p(n_q);
    std::vector<ExactSum>       sums(6); // energy, div^2, e_u^2, e_gradu^2, e_p, p_exact (mean)
    double                      max_u = 0, rate = 0;
    ExactSum                    volume;
    if (has_exact_solution)
      exact_solution.set_time(t.time);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fill_coefficients(cell, fe_values.get_quadrature_points());
          fe_values[velocities].get_function_values(present, u);
          fe_values[velocities].get_function_gradients(present, grad_u);
          fe_values[velocities].get_function_divergences(present, div_u);
          fe_values[pressure].get_function_values(present, p);
          double umax = 0;
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double JxW   = fe_values.JxW(q);
              const double alpha = coefficients.void_fraction[q];
              sums[0] += 0.5 * coefficients.density[q] * alpha * u[q].norm_square() * JxW;
              const double R_c = alpha * div_u[q] + coefficients.void_fraction_gradient[q] * u[q] +
                                 coefficients.void_fraction_rate[q];
              sums[1] += R_c * R_c * JxW;
              umax = std::max(umax, u[q].norm());
              if (has_exact_solution)
                {
                  const Point<dim> &x = fe_values.quadrature_point(q);
                  Tensor<1, dim>    e;
                  Tensor<2, dim>    ge;
                  for (unsigned int d = 0; d < dim; ++d)
                    {
                      e[d]  = u[q][d] - exact_solution.value(x, d);
                      ge[d] = grad_u[q][d] - exact_solution.parser()->gradient(x, d);
                    }
                  sums[2] += e.norm_square() * JxW;
                  sums[3] += ge.norm_square() * JxW;
                  sums[4] += (p[q] - exact_solution.value(x, dim)) * JxW;
                  sums[5] += std::pow(p[q] - exact_solution.value(x, dim), 2) * JxW;
                  volume += JxW;
                }
            }
          max_u = std::max(max_u, umax);
          rate  = std::max(rate, umax / cell->minimum_vertex_distance());
        }
    ExactSum::reduce(sums, comm);
    statistics.add("fluid_kinetic_energy", sums[0].value());
    statistics.add("divergence_l2", std::sqrt(sums[1].value()));
    statistics.add("max_velocity", dealii::Utilities::MPI::max(max_u, comm));
    statistics.add("cfl", t.steady ? 0. : dealii::Utilities::MPI::max(rate, comm) * t.dt);
    if (has_exact_solution)
      {
        std::vector<ExactSum> v{volume};
        ExactSum::reduce(v, comm);
        // || p - p_exact - c ||^2 = int (p - p_exact)^2 - (int (p - p_exact))^2 / |Omega|, with c
        // the mean difference when p* is only fixed up to a constant.
        double e_p2 = sums[5].value();
        if (pin_pressure)
          e_p2 -= sums[4].value() * sums[4].value() / v[0].value();
        statistics.add("velocity_error_l2", std::sqrt(sums[2].value()));
        statistics.add("velocity_error_h1", std::sqrt(sums[3].value()));
        statistics.add("pressure_error_l2", std::sqrt(std::max(e_p2, 0.)));
      }

    if (force_boundary != numbers::invalid_boundary_id)
      {
        const char *axis = "xyz";
        for (unsigned int d = 0; d < dim; ++d)
          statistics.add(std::string("force_") + axis[d], last_force[d]);
        const double scale =
          2. / (reference_density * force_velocity * force_velocity * force_length);
        statistics.add("drag_coefficient", scale * last_force[0]);
        statistics.add("lift_coefficient", scale * last_force[1]);
      }

    // p* at points: found by the rank that owns the cell around the point.
    if (!pressure_points.empty())
      {
        std::vector<double> values;
        for (const auto &point : pressure_points)
          {
            double value = 0;
            int    found = 0;
            try
              {
                const auto cell_and_point =
                  GridTools::find_active_cell_around_point(context.mapping, dof_handler, point);
                if (cell_and_point.first.state() == IteratorState::valid &&
                    cell_and_point.first->is_locally_owned())
                  {
                    const Quadrature<dim> unit(
                      GeometryInfo<dim>::project_to_unit_cell(cell_and_point.second));
                    FEValues<dim>       point_values(context.mapping, *fe, unit, update_values);
                    std::vector<double> pv(1);
                    point_values.reinit(cell_and_point.first);
                    point_values[pressure].get_function_values(present, pv);
                    value = pv[0];
                    found = 1;
                  }
              }
            catch (...)
              {}
            const unsigned int me = dealii::Utilities::MPI::this_mpi_process(comm);
            const unsigned int owner =
              dealii::Utilities::MPI::min(found ? me : std::numeric_limits<unsigned int>::max(),
                                          comm);
            check_input(owner != std::numeric_limits<unsigned int>::max(),
                        "A point of `Pressure points` in `subsection Fluid` lies outside the "
                        "mesh; give points inside the domain.");
            value = dealii::Utilities::MPI::broadcast(comm, value, owner);
            values.push_back(value);
          }
        for (unsigned int i = 0; i < values.size(); ++i)
          statistics.add("pressure_" + std::to_string(i + 1), values[i]);
        if (values.size() == 2)
          statistics.add("pressure_difference", values[0] - values[1]);
      }

    // The drop of the mean p* between two boundaries.
    if (pressure_drop_boundaries.size() == 2)
      {
        const QGauss<dim - 1> q_face(velocity_degree + 1);
        FEFaceValues<dim>     face_values(context.mapping,
                                      *fe,
                                      q_face,
                                      update_values | update_JxW_values);
        std::vector<double>   pf(q_face.size());
        std::vector<ExactSum> sums(4); // int p* and area, of each boundary
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() && cell->at_boundary())
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary())
                for (unsigned int b = 0; b < 2; ++b)
                  if (cell->face(f)->boundary_id() == pressure_drop_boundaries[b])
                    {
                      face_values.reinit(cell, f);
                      face_values[pressure].get_function_values(present, pf);
                      for (unsigned int q = 0; q < q_face.size(); ++q)
                        {
                          sums[2 * b] += pf[q] * face_values.JxW(q);
                          sums[2 * b + 1] += face_values.JxW(q);
                        }
                    }
        ExactSum::reduce(sums, comm);
        const double a = sums[1].value(), b = sums[3].value();
        statistics.add("pressure_drop",
                       (a > 0 ? sums[0].value() / a : 0.) - (b > 0 ? sums[2].value() / b : 0.));
      }

    // Flow rates through boundaries.
    if (!flow_rate_boundaries.empty())
      {
        const QGauss<dim - 1>       q_face(velocity_degree + 1);
        FEFaceValues<dim>           face_values(context.mapping,
                                      *fe,
                                      q_face,
                                      update_values | update_normal_vectors |
                                        update_quadrature_points | update_JxW_values);
        std::vector<Tensor<1, dim>> uf(q_face.size());
        std::vector<ExactSum>       rates(flow_rate_boundaries.size());
        void_fraction.set_time(t.time);
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() && cell->at_boundary())
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary())
                for (unsigned int b = 0; b < flow_rate_boundaries.size(); ++b)
                  if (cell->face(f)->boundary_id() == flow_rate_boundaries[b])
                    {
                      face_values.reinit(cell, f);
                      face_values[velocities].get_function_values(present, uf);
                      // alpha_f of the prm and of the grains
                      fill_coefficients(cell, face_values.get_quadrature_points());
                      for (unsigned int q = 0; q < q_face.size(); ++q)
                        rates[b] += coefficients.void_fraction[q] *
                                    (uf[q] * face_values.normal_vector(q)) * face_values.JxW(q);
                    }
        ExactSum::reduce(rates, comm);
        for (unsigned int b = 0; b < flow_rate_boundaries.size(); ++b)
          statistics.add("flow_rate_" + context.boundaries.names.at(flow_rate_boundaries[b]),
                         rates[b].value());
      }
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
} // namespace vofdem
