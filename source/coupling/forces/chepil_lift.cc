// Chepil's turbulent lift (seed eq. 12): F_L = 0.85 |F_D| e at the bed surface.
#include <deal.II/base/parameter_handler.h>

#include <vofdem/core/input_error.h>
#include <vofdem/coupling/grain_force.h>

namespace vofdem
{
  /**
   * F_L = r |F_D| e (eq. 12, r = 0.85 measured by Chepil 1958 for 47 < Re_p < 5e3), with
   * F_D the grain's drag (fluctuated where `Drag fluctuation = zanke`) and e the bed normal
   * of bed_lift_direction(); on the grains of the bed surface only (batch.bed_surface).
   */
  template <int dim>
  class ChepilLift : public LiftModel<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Chepil lift");
      prm.declare_entry("Lift to drag ratio",
                        "0.85",
                        dealii::Patterns::Double(),
                        "r of F_L = r |F_D| e (>= 0; Chepil 1958: 0.85).");
      prm.leave_subsection();
    }

    void
    parse_parameters(dealii::ParameterHandler &prm) override
    {
      prm.enter_subsection("Chepil lift");
      ratio = prm.get_double("Lift to drag ratio");
      prm.leave_subsection();
      check_input(ratio >= 0,
                  "`Lift to drag ratio` in `subsection Coupling / subsection Chepil lift` "
                  "must not be negative (it is " +
                    std::to_string(ratio) + "); Chepil measured 0.85.");
    }

    GrainForceNeeds
    needs() const override
    {
      GrainForceNeeds n;
      n.fluid_fraction_gradient = true;
      return n;
    }

    void
    compute(const FluidAtGrains<dim> &fluid, const GrainBatch<dim> &b) const override
    {
      for (unsigned int k = 0; k < b.n; ++k)
        {
          const auto e =
            bed_lift_direction(b.fluid_fraction_gradient[k], b.diameter[k], fluid.gravity);
          const double drag =
            bed_parallel_drag(b.drag_coefficient[k], b.fluid_velocity[k] - b.velocity[k], e);
          b.force[k] = (b.bed_surface[k] * ratio * drag) * e;
        }
    }

  private:
    double ratio = 0.85;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::LiftModel,
                      vofdem::ChepilLift,
                      "chepil",
                      "Chepil's turbulent lift F_L = 0.85 |F_D| e (seed eq. 12, `subsection "
                      "Chepil lift`) out of the bed, e = grad alpha_f/|grad alpha_f|.")
