// The virtual (added) mass force C rho V_p (Du_f/Dt - du_p/dt) on a grain.
#include <deal.II/base/parameter_handler.h>

#include <vofdem/coupling/grain_force.h>
#include <vofdem/particles/slots.h>

#include <algorithm>

namespace vofdem
{
  /**
   * The force C rho V_p du_f/dt along the grain's path, from u_f of two coupling updates
   * (its slot `previous_fluid_velocity` holds the last one and its time); the -du_p/dt part
   * is the DEM's: it takes m + C rho V_p (slot `added_mass`) as the grain's inertia.
   * Nothing in the first update of a grain.
   */
  template <int dim>
  class VirtualMassForce : public GrainForce<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Virtual mass");
      prm.declare_entry("Coefficient",
                        "0.5",
                        dealii::Patterns::Double(0.),
                        "C of C rho V_p: 0.5 for a sphere (20 % of a glass grain's mass in "
                        "water).");
      prm.leave_subsection();
    }

    void
    parse_parameters(dealii::ParameterHandler &prm) override
    {
      prm.enter_subsection("Virtual mass");
      coefficient = prm.get_double("Coefficient");
      prm.leave_subsection();
    }

    void
    set_slots(const unsigned int added_mass, const unsigned int previous_fluid_velocity) override
    {
      added_mass_slot = added_mass;
      previous_slot   = previous_fluid_velocity;
    }

    void
    compute(const FluidAtGrains<dim> &fluid, const GrainBatch<dim> &b) const override
    {
      const double t = fluid.time;
      for (unsigned int k = 0; k < b.n; ++k)
        {
          double *const          props    = b.properties[k];
          const double           rho      = b.density ? b.density[k] : fluid.density;
          const double           m_added  = coefficient * rho * b.volume[k];
          const double           t_before = props[previous_slot + dim];
          const auto            &u        = b.fluid_velocity[k];
          dealii::Tensor<1, dim> f;
          if (t_before > 0 && t > t_before)
            for (unsigned int c = 0; c < dim; ++c)
              f[c] = m_added * (u[c] - props[previous_slot + c]) / (t - t_before);
          props[added_mass_slot] = m_added;
          if (t != t_before)
            {
              for (unsigned int c = 0; c < dim; ++c)
                props[previous_slot + c] = u[c];
              props[previous_slot + dim] = std::max(t, 1e-300); // > 0 marks "set"
            }
          b.force[k] = f;
        }
    }

  private:
    double       coefficient     = 0.5;
    unsigned int added_mass_slot = 0, previous_slot = 0;
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::GrainForce,
                      vofdem::VirtualMassForce,
                      "virtual mass",
                      "C rho V_p (Du_f/Dt - du_p/dt), C in `subsection Virtual mass`; the DEM "
                      "takes m + C rho V_p as the grain's inertia (the seed leaves it out).")
