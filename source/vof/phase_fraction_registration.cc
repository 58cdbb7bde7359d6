// The phase fraction as a physics of the scene: its partners (the fluid, the coupling's
// fluid fraction), what it gives the coupling (the mixture), and its registration.
#include <vofdem/core/input_error.h>
#include <vofdem/core/physics_registry.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/vof/phase_fraction.h>

#include "phase_fraction_data.h"

namespace vofdem
{
  template <int dim>
  void
  PhaseFraction<dim>::connect()
  {
    auto &d   = *data;
    d.coupled = context.template find<FluidFractionSource<dim>>();
    check_input(d.coupled == nullptr || (d.constant_void_fraction && d.void_fraction_value == 1),
                "`subsection Void fraction` in `" + where +
                  "` is given, but `subsection Coupling` computes alpha_f from the grains: "
                  "remove `subsection Void fraction` from `" +
                  where + "` (or disable the coupling).");
    if (auto *fluid = context.template find<FluidSolver<dim>>())
      {
        check_input(!d.use_fluid || fluid->constants().unit_void_fraction,
                    "`subsection Void fraction` in `subsection Fluid` prescribes alpha_f, "
                    "which the phase fraction of `" +
                      where +
                      "` does not see: remove it (alpha_f of grains comes from "
                      "`subsection Coupling`).");
        attach_fluid(*fluid);
      }
  }



  template <int dim>
  const std::vector<double> &
  PhaseFraction<dim>::cell_phase_fraction() const
  {
    return data->alpha;
  }



  template <int dim>
  typename MixtureSource<dim>::Phases
  PhaseFraction<dim>::phases() const
  {
    typename MixtureSource<dim>::Phases p;
    p.rho_water = data->rho_water;
    p.rho_air   = data->rho_air;
    p.mu_water  = data->mu_water;
    p.mu_air    = data->mu_air;
    return p;
  }



  template void
  PhaseFraction<2>::connect();
  template const std::vector<double> &
  PhaseFraction<2>::cell_phase_fraction() const;
  template typename MixtureSource<2>::Phases
  PhaseFraction<2>::phases() const;
  template void
  PhaseFraction<3>::connect();
  template const std::vector<double> &
  PhaseFraction<3>::cell_phase_fraction() const;
  template typename MixtureSource<3>::Phases
  PhaseFraction<3>::phases() const;
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::PhaseFraction, "phase fraction", 30)
