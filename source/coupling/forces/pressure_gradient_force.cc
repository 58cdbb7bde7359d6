// The pressure-gradient force -V_p grad p on a grain, buoyancy included (seed Table 1).
#include <vofdem/coupling/grain_force.h>

namespace vofdem
{
  /**
   * -V_p grad p with p = p* + rho_ref g.(x - x_ref): the fluid solves for the reduced
   * pressure p*, so the hydrostatic part -V_p rho_ref g (buoyancy) is added back here
   * (DESIGN.md: Table 1's F_p,p is used in this form, not its Bernoulli one).
   */
  template <int dim>
  class PressureGradientForce : public GrainForce<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &)
    {}

    GrainForceNeeds
    needs() const override
    {
      GrainForceNeeds n;
      n.pressure_gradient = true;
      return n;
    }

    std::string
    statistics_column() const override
    {
      return "total_pressure_force";
    }

    void
    compute(const FluidAtGrains<dim> &fluid, const GrainBatch<dim> &b) const override
    {
      for (unsigned int k = 0; k < b.n; ++k)
        b.force[k] =
          -b.volume[k] * (b.pressure_gradient[k] + fluid.reference_density * fluid.gravity);
    }
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::GrainForce,
                      vofdem::PressureGradientForce,
                      "pressure gradient",
                      "-V_p grad p, the buoyancy included (seed Table 1).")
