// The phase fraction as a physics of the scene: its partner (the fluid) and its registration.
#include <vofdem/core/physics_registry.h>
#include <vofdem/fluid/fluid_solver.h>
#include <vofdem/vof/phase_fraction.h>

namespace vofdem
{
  template <int dim>
  void
  PhaseFraction<dim>::connect()
  {
    if (auto *fluid = context.template find<FluidSolver<dim>>())
      attach_fluid(*fluid);
  }



  template void
  PhaseFraction<2>::connect();
  template void
  PhaseFraction<3>::connect();
} // namespace vofdem

VOFDEM_REGISTER_PHYSICS(vofdem::PhaseFraction, "phase fraction", 30)
