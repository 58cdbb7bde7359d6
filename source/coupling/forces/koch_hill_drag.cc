// Koch-Hill drag (seed eq. 7): gamma from the void fraction and the slip Reynolds number.
#include <vofdem/coupling/drag_laws.h>
#include <vofdem/coupling/grain_force.h>

namespace vofdem
{
  template <int dim>
  class KochHillDrag : public DragModel<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &)
    {}

    void
    drag_coefficients(const FluidAtGrains<dim> &fluid, const GrainBatch<dim> &b) const override
    {
      for (unsigned int k = 0; k < b.n; ++k)
        b.drag_coefficient[k] = Drag::koch_hill(b.void_fraction[k],
                                                (b.fluid_velocity[k] - b.velocity[k]).norm(),
                                                b.diameter[k],
                                                fluid.density,
                                                fluid.viscosity);
    }
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::DragModel,
                      vofdem::KochHillDrag,
                      "koch-hill",
                      "Koch & Hill (2001), the seed's eq. 7, for dense beds and dilute "
                      "suspensions alike (void fraction clamped to [0.4, 1]).")
