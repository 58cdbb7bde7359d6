// The viscous force V_p div tau on a grain (seed Table 1).
#include <vofdem/coupling/grain_force.h>

namespace vofdem
{
  /** V_p div tau, with div tau reconstructed on the coupling's Q1 field (weak form, with
      the boundary traction, lumped mass) and averaged with the grain's kernel. */
  template <int dim>
  class ViscousForce : public GrainForce<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &)
    {}

    GrainForceNeeds
    needs() const override
    {
      GrainForceNeeds n;
      n.stress_divergence = true;
      return n;
    }

    std::string
    statistics_column() const override
    {
      return "total_viscous_force";
    }

    void
    compute(const FluidAtGrains<dim> &, const GrainBatch<dim> &b) const override
    {
      for (unsigned int k = 0; k < b.n; ++k)
        b.force[k] = b.volume[k] * b.stress_divergence[k];
    }
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::GrainForce,
                      vofdem::ViscousForce,
                      "viscous",
                      "V_p div tau (seed Table 1), div tau reconstructed on the Q1 field and "
                      "filtered with the grain's kernel.")
