// The entries of `subsection VOF` and the `Phase fraction` of a boundary: declared, parsed
// and checked (PhaseFraction<dim>).

#include <vofdem/core/function.h>
#include <vofdem/core/input_error.h>
#include <vofdem/core/mesh.h>
#include <vofdem/core/parameters.h>

#include "phase_fraction_data.h"
#include <cstdlib>

namespace vofdem
{
  using namespace dealii;



  template <int dim>
  void
  PhaseFraction<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("VOF");
    prm.declare_entry("Enabled",
                      "false",
                      Patterns::Bool(),
                      "Transport the water phase fraction alpha_1 (seed eq. 3) and give the "
                      "fluid the mixture density and viscosity (doc/models.md).");
    prm.declare_entry("Velocity",
                      "fluid",
                      Patterns::Selection("fluid|function"),
                      "`fluid`: transport with the velocity of `subsection Fluid`; "
                      "`function`: with `subsection Velocity` (tests of the transport alone).");
    prm.declare_entry("Water density", "1000", Patterns::Double(), "rho_w (kg/m^3), > 0.");
    prm.declare_entry("Air density", "1", Patterns::Double(), "rho_a (kg/m^3), > 0.");
    prm.declare_entry("Water viscosity", "1e-3", Patterns::Double(), "mu_w (Pa s), > 0.");
    prm.declare_entry("Air viscosity", "1.8e-5", Patterns::Double(), "mu_a (Pa s), > 0.");
    prm.declare_entry("Compression coefficient",
                      "1",
                      Patterns::Double(),
                      "c_alpha >= 0 of the compression velocity u_c = c_alpha |u| n (seed "
                      "eq. 3); 0 switches the sharpening off.");
    prm.declare_entry("Maximum Courant number",
                      "0.5",
                      Patterns::Double(),
                      "Courant number dt sum(outflux) / fluid volume of a cell, in (0, 1): "
                      "a fluid step above it is split into equal VOF sub-steps.");
    prm.declare_entry("Surface tension coefficient",
                      "0",
                      Patterns::Double(),
                      "sigma (N/m) >= 0 of the continuum surface force sigma kappa grad(alpha) "
                      "(Brackbill et al. 1992); 0: none. Adds the capillary time-step limit "
                      "dt <= sqrt((rho_w + rho_a) h^3 / (4 pi sigma)).");
    prm.declare_entry("Curvature smoothing",
                      "1",
                      Patterns::Integer(1, 10),
                      "Passes of cell average -> lumped Q1 projection that smooth alpha_1 "
                      "before its normal and curvature are taken.");
    prm.declare_entry("Continuity tolerance",
                      "1e-12",
                      Patterns::Double(),
                      "Relative tolerance of the CG solve that makes the face fluxes satisfy "
                      "continuity cell by cell (the water volume is conserved to about it).");
    prm.enter_subsection("Initial phase fraction");
    declare_function(prm, "0", "alpha_1 at t = 0, in [0, 1] (1 water, 0 air).");
    prm.leave_subsection();
    prm.declare_entry("Compare with exact",
                      "false",
                      Patterns::Bool(),
                      "Report `phase_fraction_error_l1`, the L1 distance int |alpha_1 - "
                      "alpha_exact| of the cell averages to `subsection Exact phase fraction`.");
    prm.enter_subsection("Exact phase fraction");
    declare_function(prm, "0", "alpha_1(x, t) exact, for `Compare with exact`.");
    prm.leave_subsection();
    prm.enter_subsection("Velocity");
    declare_function(prm, dim == 2 ? "0; 0" : "0; 0; 0", "u(x, t) of `Velocity = function`.");
    prm.leave_subsection();
    prm.enter_subsection("Void fraction");
    declare_function(prm,
                     "1",
                     "alpha_f(x, t) of `Velocity = function` (the pair must satisfy "
                     "d alpha_f/dt + div(alpha_f u) = 0 for alpha_1 to stay in [0, 1]).");
    prm.leave_subsection();
    prm.leave_subsection();
  }



  template <int dim>
  void
  PhaseFraction<dim>::declare_boundary_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Phase fraction");
    declare_function(prm,
                     "0",
                     "alpha_1 of what flows in through this boundary (1 water, 0 air; e.g. "
                     "`if(y < 0.157, 1, 0)` for an inlet water level).");
    prm.leave_subsection();
  }



  template <int dim>
  bool
  PhaseFraction<dim>::enabled(ParameterHandler &prm)
  {
    return subsection_enabled(prm, "VOF");
  }



  template <int dim>
  void
  PhaseFraction<dim>::parse_parameters(ParameterHandler &prm)
  {
    auto &d = *data;
    check_input(context.boundaries.periodic.empty(),
                "`subsection VOF` does not take periodic boundaries yet: remove `Periodic "
                "boundaries` from `subsection Mesh` (or disable the VOF).");
    prm.enter_subsection("VOF");
    d.use_fluid         = prm.get("Velocity") == "fluid";
    const auto positive = [&](const std::string &entry) {
      return get_positive(prm, entry, where);
    };
    d.rho_water   = positive("Water density");
    d.rho_air     = positive("Air density");
    d.mu_water    = positive("Water viscosity");
    d.mu_air      = positive("Air viscosity");
    d.compression = prm.get_double("Compression coefficient");
    check_input(d.compression >= 0,
                "`Compression coefficient` in `" + where + "` is " +
                  prm.get("Compression coefficient") +
                  ": it must be >= 0 (0 switches the interface compression off; 1 is usual).");
    d.max_courant = prm.get_double("Maximum Courant number");
    check_input(d.max_courant > 0 && d.max_courant < 1,
                "`Maximum Courant number` in `" + where +
                  "` must lie in (0, 1) for the "
                  "phase fraction to stay bounded; 0.5 is usual.");
    d.tolerance = positive("Continuity tolerance");
    d.sigma     = prm.get_double("Surface tension coefficient");
    check_input(d.sigma >= 0,
                "`Surface tension coefficient` in `" + where + "` is " +
                  prm.get("Surface tension coefficient") + ": it must be >= 0 (N/m).");
    d.smoothing = prm.get_integer("Curvature smoothing");
    prm.enter_subsection("Initial phase fraction");
    d.initial = parse_function<dim>(prm, 1, where + " / subsection Initial phase fraction");
    prm.leave_subsection();
    if (prm.get_bool("Compare with exact"))
      {
        prm.enter_subsection("Exact phase fraction");
        d.exact = parse_function<dim>(prm, 1, where + " / subsection Exact phase fraction");
        const std::string expression = " " + prm.get("Function expression") + " ";
        d.exact_steady               = true;
        for (std::size_t i = 1; i + 1 < expression.size(); ++i)
          if (expression[i] == 't' && !std::isalnum(expression[i - 1]) &&
              expression[i - 1] != '_' && !std::isalnum(expression[i + 1]) &&
              expression[i + 1] != '_')
            d.exact_steady = false;
        prm.leave_subsection();
      }
    prm.enter_subsection("Velocity");
    d.velocity = parse_function<dim>(prm, dim, where + " / subsection Velocity");
    prm.leave_subsection();
    prm.enter_subsection("Void fraction");
    d.void_fraction          = parse_function<dim>(prm, 1, where + " / subsection Void fraction");
    d.constant_void_fraction = parse_number(prm.get("Function expression"), d.void_fraction_value);
    check_input(!d.use_fluid || (d.constant_void_fraction && d.void_fraction_value == 1),
                "`subsection Void fraction` in `" + where +
                  "` is for `Velocity = "
                  "function`; with the fluid's velocity alpha_f comes from the fluid (and "
                  "from the grains of `subsection Coupling`): remove it.");
    check_input(!d.constant_void_fraction || d.void_fraction_value > 0,
                "`subsection Void fraction` in `" + where + "` must be > 0.");
    prm.leave_subsection();
    prm.leave_subsection();

    // Boundaries: the kind of flux from the `Fluid` condition, the inflow phase fraction.
    prm.enter_subsection("Boundary conditions");
    for (const auto &[id, boundary_name] : context.boundaries.names)
      {
        const std::string here = "subsection Boundary conditions / subsection " + boundary_name;
        prm.enter_subsection(boundary_name);
        const std::string type = prm.get("Fluid");
        check_input(type != "unset",
                    "Boundary '" + boundary_name +
                      "' has no fluid condition, which the phase fraction needs to know "
                      "whether water can cross it: set `Fluid = no-slip|weak no-slip|velocity|"
                      "slip|outflow|pressure` in `" +
                      here + "`.");
        d.boundary_kind[id] = (type == "no-slip" || type == "weak no-slip" || type == "slip") ?
                                FaceKind::wall :
                              type == "velocity" ? FaceKind::fixed :
                                                   FaceKind::open;
        prm.enter_subsection("Phase fraction");
        d.boundary_alpha[id] = parse_function<dim>(prm, 1, here + " / subsection Phase fraction");
        prm.leave_subsection();
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }



  template void
  PhaseFraction<2>::declare_parameters(ParameterHandler &);
  template void
  PhaseFraction<2>::declare_boundary_parameters(ParameterHandler &);
  template bool
  PhaseFraction<2>::enabled(ParameterHandler &);
  template void
  PhaseFraction<2>::parse_parameters(ParameterHandler &);
  template void
  PhaseFraction<3>::declare_parameters(ParameterHandler &);
  template void
  PhaseFraction<3>::declare_boundary_parameters(ParameterHandler &);
  template bool
  PhaseFraction<3>::enabled(ParameterHandler &);
  template void
  PhaseFraction<3>::parse_parameters(ParameterHandler &);
} // namespace vofdem
