// Soft-sphere contact laws of the DEM (seed Table 1): normal, tangential history, rolling.
// Header-only and inline: the contact loop instantiates one law as a template parameter,
// so there is no virtual call, allocation or lookup per contact.
#pragma once

#include <deal.II/base/tensor.h>

#include <cmath>

namespace vofdem
{
  namespace DEM
  {
    using Vector3 = dealii::Tensor<1, 3>;

    /** Properties of one material (SI units). */
    struct Material
    {
      double youngs_modulus = 5e6;
      double poisson_ratio  = 0.3;
      double density        = 2500;
    };

    /**
     * What two touching materials share: effective moduli and the interaction
     * coefficients of seed Table 1 (restitution, sliding and rolling friction).
     */
    struct MaterialPair
    {
      double effective_youngs = 0; // Y* = 1 / ((1 - nu1^2)/Y1 + (1 - nu2^2)/Y2)
      double effective_shear  = 0; // G* = 1 / (2 (2 - nu1)(1 + nu1)/Y1 + ...)
      double restitution      = 0.9;
      double log_restitution  = std::log(0.9);
      double friction         = 0.5;
      double rolling_friction = 0.01;
      double char_velocity    = 1.5; // for the linear law with LIGGGHTS-style stiffness
      bool   clip_attraction  = false;

      static MaterialPair
      make(const Material &a,
           const Material &b,
           const double    restitution,
           const double    friction,
           const double    rolling_friction,
           const double    characteristic_velocity)
      {
        MaterialPair p;
        p.effective_youngs = 1. / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                                   (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
        p.effective_shear =
          1. / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
        p.restitution      = restitution;
        p.log_restitution  = std::log(restitution);
        p.friction         = friction;
        p.rolling_friction = rolling_friction;
        p.char_velocity    = characteristic_velocity;
        return p;
      }
    };

    /** Spring and dashpot coefficients of one contact at its current overlap. */
    struct Coefficients
    {
      double k_n = 0, gamma_n = 0, k_t = 0, gamma_t = 0;
    };

    /**
     * Hertz-Mindlin (as LIGGGHTS `hertz`): k_n = 4/3 Y* sqrt(R* delta),
     * k_t = 8 G* sqrt(R* delta), damping -2 sqrt(5/6) beta sqrt(S m*) with
     * beta = ln e / sqrt(ln^2 e + pi^2), S_n = 2 Y* sqrt(R* delta), S_t = 8 G* sqrt(R* delta).
     */
    struct HertzMindlin
    {
      /** The coefficients change with the overlap. */
      static constexpr bool constant_coefficients = false;

      static Coefficients
      coefficients(const MaterialPair &p,
                   const double        r_eff,
                   const double        m_eff,
                   const double        overlap)
      {
        const double root = std::sqrt(r_eff * overlap);
        const double beta =
          p.log_restitution / std::sqrt(p.log_restitution * p.log_restitution + M_PI * M_PI);
        const double s_n = 2 * p.effective_youngs * root;
        const double s_t = 8 * p.effective_shear * root;
        Coefficients c;
        c.k_n     = 4. / 3. * p.effective_youngs * root;
        c.k_t     = s_t;
        c.gamma_n = -2 * std::sqrt(5. / 6.) * beta * std::sqrt(s_n * m_eff);
        c.gamma_t = -2 * std::sqrt(5. / 6.) * beta * std::sqrt(s_t * m_eff);
        return c;
      }

      /** Contact duration of an elastic impact at `velocity` (Hertz). */
      static double
      contact_time(const MaterialPair &p,
                   const double        r_eff,
                   const double        m_eff,
                   const double        velocity)
      {
        return 2.868 * std::pow(m_eff * m_eff /
                                  (r_eff * p.effective_youngs * p.effective_youngs * velocity),
                                0.2);
      }
    };

    /**
     * Linear spring-dashpot (seed Table 1) with the stiffness LIGGGHTS's `hooke`
     * derives from Y*, R*, m* and a characteristic velocity v_c:
     * k_n = 16/15 sqrt(R*) Y* (15 m* v_c^2 / (16 sqrt(R*) Y*))^(1/5), k_t = k_n,
     * gamma_n = gamma_t = sqrt(4 m* k_n / (1 + (pi / ln e)^2)): the restitution is e exactly.
     */
    struct LinearSpringDashpot
    {
      /** The coefficients depend on R* and m* only: contact loops may reuse them. */
      static constexpr bool constant_coefficients = true;

      static Coefficients
      coefficients(const MaterialPair &p, const double r_eff, const double m_eff, const double)
      {
        const double root_r = std::sqrt(r_eff);
        Coefficients c;
        c.k_n = 16. / 15. * root_r * p.effective_youngs *
                std::pow(15. * m_eff * p.char_velocity * p.char_velocity /
                           (16. * root_r * p.effective_youngs),
                         0.2);
        c.k_t     = c.k_n;
        c.gamma_n = std::sqrt(4 * m_eff * c.k_n /
                              (1 + M_PI * M_PI / (p.log_restitution * p.log_restitution)));
        c.gamma_t = c.gamma_n;
        return c;
      }

      /** Contact duration pi / sqrt(k/m* - (gamma/2m*)^2). */
      static double
      contact_time(const MaterialPair &p, const double r_eff, const double m_eff, const double)
      {
        const Coefficients c = coefficients(p, r_eff, m_eff, 0);
        const double       w = c.gamma_n / (2 * m_eff);
        return M_PI / std::sqrt(c.k_n / m_eff - w * w);
      }
    };

    /** Forces and torques of one contact. */
    struct ContactForce
    {
      Vector3 force_on_i; // the force on j is -force_on_i
      Vector3 torque_on_i;
      Vector3 torque_on_j;
      double  normal_force = 0; // signed magnitude along -n on i (positive: repulsive)
    };

    /**
     * The force between grains i and j (j may be a wall: radius_j = infinity is
     * handled by the caller through r_eff, m_eff, and arm_j = 0).
     *
     * normal:       unit vector from i to j
     * overlap:      R_i + R_j - |x_j - x_i| (> 0)
     * relative_velocity: v_i - v_j + (arm_i omega_i + arm_j omega_j) x normal, the
     *               velocity of i's surface relative to j's at the contact point
     * omega_rel:    omega_i - omega_j (rolling resistance)
     * history:      the tangential spring, integrated over the contact (updated)
     * arm_i, arm_j: distances of the contact point from the centres
     */
    DEAL_II_ALWAYS_INLINE inline ContactForce
    contact_force(const Coefficients &c,
                  const MaterialPair &p,
                  const double        r_eff,
                  const Vector3      &normal,
                  const double        overlap,
                  const Vector3      &relative_velocity,
                  const Vector3      &omega_rel,
                  Vector3            &history,
                  const double        dt,
                  const double        arm_i,
                  const double        arm_j)
    {
      // Normal: -(k_n delta + gamma_n d(delta)/dt) n on i; d(delta)/dt = u . n.
      const double u_n = relative_velocity * normal;
      double       f_n = c.k_n * overlap + c.gamma_n * u_n;
      if (p.clip_attraction && f_n < 0)
        f_n = 0;
      ContactForce result;
      result.normal_force = f_n;
      result.force_on_i   = -f_n * normal;

      // Tangential history spring, kept in the tangent plane with its length.
      const Vector3 u_t = relative_velocity - u_n * normal;
      {
        const double length = history.norm();
        history -= (history * normal) * normal;
        const double projected = history.norm();
        if (projected > 0)
          history *= length / projected;
      }
      history += dt * u_t;
      Vector3      f_t     = -c.k_t * history - c.gamma_t * u_t;
      const double f_t_abs = f_t.norm();
      const double limit   = p.friction * std::abs(f_n);
      if (f_t_abs > limit)
        {
          // Sliding: scale the force to the Coulomb limit and the spring with it.
          const double ratio = limit / f_t_abs;
          if (c.k_t > 0)
            history = ratio * (history + (c.gamma_t / c.k_t) * u_t) - (c.gamma_t / c.k_t) * u_t;
          f_t *= ratio;
        }
      result.force_on_i += f_t;
      result.torque_on_i = dealii::cross_product_3d(arm_i * normal, f_t);
      result.torque_on_j = dealii::cross_product_3d(arm_j * normal, f_t);

      // Rolling resistance, constant directional torque (seed Table 1):
      // mu_r R* k_n delta opposing the relative rotation.
      const double w = omega_rel.norm();
      if (p.rolling_friction > 0 && w > 0)
        {
          const Vector3 t_r = (-p.rolling_friction * r_eff * c.k_n * overlap / w) * omega_rel;
          result.torque_on_i += t_r;
          result.torque_on_j -= t_r;
        }
      return result;
    }

    /** The same with the coefficients of `Law` at this contact. */
    template <typename Law>
    inline ContactForce
    contact_force(const MaterialPair &p,
                  const double        r_eff,
                  const double        m_eff,
                  const Vector3      &normal,
                  const double        overlap,
                  const Vector3      &relative_velocity,
                  const Vector3      &omega_rel,
                  Vector3            &history,
                  const double        dt,
                  const double        arm_i,
                  const double        arm_j)
    {
      return contact_force(Law::coefficients(p, r_eff, m_eff, overlap),
                           p,
                           r_eff,
                           normal,
                           overlap,
                           relative_velocity,
                           omega_rel,
                           history,
                           dt,
                           arm_i,
                           arm_j);
    }
  } // namespace DEM
} // namespace vofdem
