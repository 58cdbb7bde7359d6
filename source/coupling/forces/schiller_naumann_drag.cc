// Schiller-Naumann drag of a single sphere (no void fraction).
#include <vofdem/coupling/drag_laws.h>
#include <vofdem/coupling/grain_force.h>

namespace vofdem
{
  template <int dim>
  class SchillerNaumannDrag : public DragModel<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &)
    {}

    void
    drag_coefficients(const FluidAtGrains<dim> &fluid, const GrainBatch<dim> &b) const override
    {
      for (unsigned int k = 0; k < b.n; ++k)
        b.drag_coefficient[k] = Drag::schiller_naumann(b.void_fraction[k],
                                                       (b.fluid_velocity[k] - b.velocity[k]).norm(),
                                                       b.diameter[k],
                                                       fluid.density,
                                                       fluid.viscosity);
    }
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::DragModel,
                      vofdem::SchillerNaumannDrag,
                      "schiller-naumann",
                      "Schiller & Naumann (1933), a single sphere (no void fraction).")
