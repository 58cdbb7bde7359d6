// Koch-Hill drag (seed eq. 7): gamma from the void fraction and the slip Reynolds number.
#include <vofdem/coupling/drag_laws.h>
#include <vofdem/coupling/grain_force.h>

namespace vofdem
{
  template <int dim>
  class KochHillDrag : public DragLaw<dim, &Drag::koch_hill>
  {};
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::DragModel,
                      vofdem::KochHillDrag,
                      "koch-hill",
                      "Koch & Hill (2001), the seed's eq. 7, for dense beds and dilute "
                      "suspensions alike (void fraction clamped to [0.4, 1]).")
