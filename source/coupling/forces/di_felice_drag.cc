// Di Felice drag: the Dallavalle sphere with the void-fraction exponent chi(Re).
#include <vofdem/coupling/drag_laws.h>
#include <vofdem/coupling/grain_force.h>

namespace vofdem
{
  template <int dim>
  class DiFeliceDrag : public DragLaw<dim, &Drag::di_felice>
  {};
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::DragModel,
                      vofdem::DiFeliceDrag,
                      "di-felice",
                      "Di Felice (1994): Dallavalle's sphere drag times eps^(2 - chi(Re)).")
