// Schiller-Naumann drag of a single sphere (no void fraction).
#include <vofdem/coupling/drag_laws.h>
#include <vofdem/coupling/grain_force.h>

namespace vofdem
{
  template <int dim>
  class SchillerNaumannDrag : public DragLaw<dim, &Drag::schiller_naumann>
  {};
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::DragModel,
                      vofdem::SchillerNaumannDrag,
                      "schiller-naumann",
                      "Schiller & Naumann (1933), a single sphere (no void fraction).")
