// The `kelly` refinement indicator: Kelly's jump estimate of the fluid velocity.
#include <deal.II/lac/vector.h>

#include <vofdem/adaptivity/refinement_indicator.h>
#include <vofdem/core/input_error.h>
#include <vofdem/fluid/fluid_solver.h>

namespace vofdem
{
  template <int dim>
  class KellyIndicator : public RefinementIndicator<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &)
    {}

    void
    check(const SimulationContext<dim> &context) const override
    {
      check_input(context.template find<FluidSolver<dim>>() != nullptr,
                  "`Indicators = kelly` in `subsection Adaptivity` estimates the fluid "
                  "velocity error, but the scene has no fluid: set `Enabled = true` in "
                  "`subsection Fluid`, or choose another indicator.");
    }

    void
    compute(const SimulationContext<dim> &context, dealii::Vector<float> &indicator) const override
    {
      context.template find<FluidSolver<dim>>()->velocity_error_estimate(indicator);
    }
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::RefinementIndicator,
                      vofdem::KellyIndicator,
                      "kelly",
                      "Kelly's estimate of the fluid velocity error (jumps of the velocity "
                      "gradient across faces); needs `subsection Fluid`.")
