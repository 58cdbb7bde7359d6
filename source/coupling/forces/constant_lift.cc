// A constant lift on every grain: the worked example of doc/extending.md, used by a test.
#include <deal.II/base/parameter_handler.h>

#include <vofdem/core/parameters.h>
#include <vofdem/coupling/grain_force.h>

namespace vofdem
{
  /** F_L = a fixed vector (N) on every grain: for tests and as the pattern of a lift model. */
  template <int dim>
  class ConstantLift : public LiftModel<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Constant lift");
      prm.declare_entry("Force",
                        dim == 3 ? "0, 0, 0" : "0, 0",
                        dealii::Patterns::Anything(),
                        "The lift on every grain (N), one value per coordinate.");
      prm.leave_subsection();
    }

    void
    parse_parameters(dealii::ParameterHandler &prm) override
    {
      prm.enter_subsection("Constant lift");
      force = get_point<dim>(prm, "Force", "subsection Coupling / subsection Constant lift");
      prm.leave_subsection();
    }

    void
    compute(const FluidAtGrains<dim> &, const GrainBatch<dim> &b) const override
    {
      for (unsigned int k = 0; k < b.n; ++k)
        b.force[k] = force;
    }

  private:
    dealii::Tensor<1, dim> force;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::LiftModel,
                      vofdem::ConstantLift,
                      "constant",
                      "a fixed force on every grain (`subsection Constant lift`): the "
                      "pattern of a lift model, for tests.")
