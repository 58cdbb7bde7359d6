// The entries of `subsection Fluid` and of the fluid's boundary conditions: their
// declaration (FluidSolver<dim>) and their parsing and checks (NavierStokes<dim>).

#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>

#include "navier_stokes.h"
#include <cstdlib>

namespace vofdem
{
  using namespace dealii;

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
    prm.declare_entry("Backflow stabilization",
                      "0",
                      Patterns::Double(0.),
                      "beta >= 0 of the backflow term on `pressure` and `outflow` boundaries "
                      "(Esmaily-Moghadam et al. 2011): the traction gets beta rho alpha "
                      "min(u.n, 0) u, which takes out the kinetic energy that fluid entering "
                      "through the boundary brings in (beta >= 1/2 bounds it; 1 is usual). "
                      "Zero where the flow leaves, so outflows stay consistent. For flows that "
                      "come back in through an open boundary (the air above a free-surface "
                      "outlet); 0 turns it off.");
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
        "unset|no-slip|weak no-slip|velocity|superficial velocity|slip|outflow|pressure|"
        "periodic"),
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
      "`Fluid pressure`; `periodic` the fluid leaves through it into its partner of "
      "`Periodic boundaries` in `subsection Mesh` (`unset` there means the same). Must be set on "
      "every other "
      "boundary when `subsection Fluid` is enabled.");
    prm.declare_entry("Fluid pressure",
                      "0",
                      Patterns::Anything(),
                      "p* of a `pressure` boundary (Pa): a number, or an expression in x, y(, z) "
                      "and t (pi predefined), e.g. the hydrostatic outlet of a free surface at "
                      "level h with rho_ref = rho_water, x_ref on the outlet at y = h: `y > h ? "
                      "(rho_water - rho_air) g (y - h) : 0` written with numbers.");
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
    backflow        = prm.get_double("Backflow stabilization");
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
        check_input(parse_number(rho_ref, reference_density) && reference_density >= 0,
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

    prm.leave_subsection();

    // Boundary conditions, by name.
    pin_pressure = true;
    prm.enter_subsection("Boundary conditions");
    for (const auto &[id, boundary_name] : context.boundaries.names)
      {
        const std::string here = "subsection Boundary conditions / subsection " + boundary_name;
        prm.enter_subsection(boundary_name);
        std::string type     = prm.get("Fluid");
        const bool  periodic = context.boundaries.is_periodic(id);
        check_input(periodic == (type == "periodic" || (periodic && type == "unset")),
                    periodic ? "Boundary '" + boundary_name +
                                 "' is periodic (`Periodic boundaries` in `subsection Mesh`): "
                                 "remove `Fluid = " +
                                 type + "` from `" + here + "`." :
                               "`Fluid = periodic` in `" + here +
                                 "` needs the boundary in "
                                 "a pair of `Periodic boundaries` in `subsection Mesh`.");
        if (periodic)
          {
            boundary_types[id] = FluidBoundary::periodic;
            prm.leave_subsection();
            continue;
          }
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
          boundary_pressure[id] =
            parse_expression<dim>(prm.get("Fluid pressure"), "`Fluid pressure` in `" + here + "`");
        if (t == FluidBoundary::outflow || t == FluidBoundary::pressure)
          pin_pressure = false;
        if (t == FluidBoundary::weak_no_slip)
          has_weak_walls = true;
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }



  template <int dim>
  typename FluidSolver<dim>::Constants
  NavierStokes<dim>::constants() const
  {
    typename FluidSolver<dim>::Constants c;
    c.has_constant_density   = density.is_constant();
    c.has_constant_viscosity = viscosity.is_constant();
    c.density                = c.has_constant_density ? density.constant() : 0.;
    c.viscosity              = c.has_constant_viscosity ? viscosity.constant() : 0.;
    c.reference_density      = reference_density;
    c.gravity                = gravity;
    c.stress_form            = !laplacian_form;
    c.unit_void_fraction     = void_fraction.is_constant() && void_fraction.constant() == 1;
    for (const auto &[id, type] : boundary_types)
      if (type == FluidBoundary::no_slip || type == FluidBoundary::weak_no_slip)
        c.walls.push_back(id);
      else if (type == FluidBoundary::velocity || type == FluidBoundary::superficial)
        c.inflows.push_back(id);
    return c;
  }



  template typename FluidSolver<2>::Constants
  NavierStokes<2>::constants() const;
  template typename FluidSolver<3>::Constants
  NavierStokes<3>::constants() const;
  template void
  FluidSolver<2>::declare_parameters(ParameterHandler &);
  template void
  FluidSolver<2>::declare_boundary_parameters(ParameterHandler &);
  template bool
  FluidSolver<2>::enabled(ParameterHandler &);
  template void
  NavierStokes<2>::parse_parameters(ParameterHandler &);
  template void
  FluidSolver<3>::declare_parameters(ParameterHandler &);
  template void
  FluidSolver<3>::declare_boundary_parameters(ParameterHandler &);
  template bool
  FluidSolver<3>::enabled(ParameterHandler &);
  template void
  NavierStokes<3>::parse_parameters(ParameterHandler &);
} // namespace vofdem
