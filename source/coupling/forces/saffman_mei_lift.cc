// The Saffman-Mei shear lift on a grain in a velocity gradient (Saffman 1965, Mei 1992).
#include <deal.II/base/parameter_handler.h>

#include <vofdem/coupling/grain_force.h>

#include <cmath>

namespace vofdem
{
  namespace
  {
    /** omega = curl u_f from G[i][j] = du_i/dx_j; in 2D (0, 0, omega_z) as a 3-vector. */
    template <int dim>
    dealii::Tensor<1, 3>
    vorticity(const dealii::Tensor<2, dim> &G)
    {
      dealii::Tensor<1, 3> w;
      if constexpr (dim == 3)
        {
          w[0] = G[2][1] - G[1][2];
          w[1] = G[0][2] - G[2][0];
        }
      w[2] = G[1][0] - G[0][1];
      return w;
    }
  } // namespace

  /**
   * F = 1.615 d^2 (rho mu / |omega|)^(1/2) C(Re_p, beta) (u_f - u_p) x omega, omega = curl u_f
   * at the grain: Saffman's (1965) lift of a sphere in a linear shear flow (1.615 d^2 =
   * 6.46 a^2) with Mei's (1992) fit of its finite-Reynolds-number correction
   * C = (1 - 0.3314 beta^(1/2)) exp(-Re_p/10) + 0.3314 beta^(1/2) for Re_p <= 40,
   * C = 0.0524 (beta Re_p)^(1/2) above, Re_p = rho d |u_f - u_p| / mu,
   * Re_s = rho d^2 |omega| / mu, beta = Re_s / (2 Re_p). On every grain (the shear lift of
   * grains the flow carries; the bed's turbulent lift is `Lift model`). Its reaction goes
   * into the fluid's exchange, as the lift of eq. 6.
   */
  template <int dim>
  class SaffmanMeiLift : public GrainForce<dim>
  {
  public:
    static void
    declare_parameters(dealii::ParameterHandler &)
    {}

    GrainForceNeeds
    needs() const override
    {
      GrainForceNeeds n;
      n.velocity_gradient = true;
      return n;
    }

    bool
    reacts_on_fluid() const override
    {
      return true;
    }

    std::string
    statistics_column() const override
    {
      return "total_shear_lift_force";
    }

    void
    compute(const FluidAtGrains<dim> &fluid, const GrainBatch<dim> &b) const override
    {
      for (unsigned int k = 0; k < b.n; ++k)
        {
          // the constant fluid, or the mixture at the grain (three phases)
          const double               rho    = b.density ? b.density[k] : fluid.density;
          const double               mu     = b.viscosity ? b.viscosity[k] : fluid.viscosity;
          const dealii::Tensor<1, 3> w      = vorticity<dim>(b.velocity_gradient[k]);
          const double               w_norm = w.norm();
          dealii::Tensor<1, 3>       ur;
          for (unsigned int c = 0; c < dim; ++c)
            ur[c] = b.fluid_velocity[k][c] - b.velocity[k][c];
          const double ur_norm = ur.norm();
          b.force[k]           = dealii::Tensor<1, dim>();
          if (!(w_norm > 0 && ur_norm > 0))
            continue;
          const double d    = b.diameter[k];
          const double re_p = rho * d * ur_norm / mu;
          const double re_s = rho * d * d * w_norm / mu;
          const double beta = 0.5 * re_s / re_p;
          const double c    = re_p <= 40 ? (1 - 0.3314 * std::sqrt(beta)) * std::exp(-0.1 * re_p) +
                                          0.3314 * std::sqrt(beta) :
                                           0.0524 * std::sqrt(beta * re_p);
          const dealii::Tensor<1, 3> f =
            (1.615 * d * d * std::sqrt(rho * mu / w_norm) * c) * dealii::cross_product_3d(ur, w);
          for (unsigned int i = 0; i < dim; ++i)
            b.force[k][i] = f[i];
        }
    }
  };
} // namespace vofdem

VOFDEM_REGISTER_MODEL(vofdem::GrainForce,
                      vofdem::SaffmanMeiLift,
                      "saffman-mei",
                      "the shear lift 1.615 d^2 (rho mu/|omega|)^(1/2) C (u_f - u_p) x omega "
                      "of Saffman (1965) with Mei's (1992) correction C, on every grain; its "
                      "reaction is in the exchange (a lift of eq. 6).")
