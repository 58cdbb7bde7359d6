// Zanke's turbulent lift (seed eq. 13): F_L = c_L (n u'_rms/u*)^2 |F_D| e at the bed surface.
#include <deal.II/base/parameter_handler.h>

#include <vofdem/core/input_error.h>
#include <vofdem/coupling/grain_force.h>

namespace vofdem
{
  /**
   * F_L = c_L (n u'_rms/u*)^2 |F_D| e (eq. 13), with n and u'_rms/u* (eq. 10) of the grain's
   * Zanke turbulence (the same n as its drag fluctuation, eq. 8), F_D its drag (fluctuated
   * where `Drag fluctuation = zanke`) and e the bed normal. The seed prints the prefactor as
   * 1/c with c = 0.4, i.e. 2.5; Zanke (2003) multiplies by c = 0.4: `Prefactor` c_L,
   * 0.4 by default (doc/models.md).
   */
  template <int dim>
  class ZankeLift : public LiftModel<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Zanke lift");
      prm.declare_entry("Prefactor",
                        "0.4",
                        dealii::Patterns::Double(),
                        "c_L of F_L = c_L (n u'_rms/u*)^2 |F_D| e (>= 0): Zanke's 0.4 by "
                        "default; the seed's eq. 13 reads 1/c = 2.5.");
      prm.leave_subsection();
    }

    void
    parse_parameters(dealii::ParameterHandler &prm) override
    {
      prm.enter_subsection("Zanke lift");
      prefactor = prm.get_double("Prefactor");
      prm.leave_subsection();
      check_input(prefactor >= 0,
                  "`Prefactor` in `subsection Coupling / subsection Zanke lift` must not be "
                  "negative (it is " +
                    std::to_string(prefactor) + "): Zanke's c_L is 0.4 (the seed's 1/c is 2.5).");
    }

    GrainForceNeeds
    needs() const override
    {
      GrainForceNeeds n;
      n.fluid_fraction_gradient = true;
      n.bed_turbulence          = true;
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
          const double r = b.random_normal[k] * b.rms_ratio[k];
          b.force[k]     = (b.bed_surface[k] * prefactor * r * r * drag) * e;
        }
    }

  private:
    double prefactor = 0.4;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::LiftModel,
                      vofdem::ZankeLift,
                      "zanke",
                      "Zanke's turbulent lift F_L = c_L (n u'_rms/u*)^2 |F_D| e (seed eq. 13, "
                      "c_L in `subsection Zanke lift`), with the n and u'_rms/u* of `subsection "
                      "Zanke turbulence`.")
