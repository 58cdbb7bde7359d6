// DEM contact laws against the analytic impact benchmarks (REFERENCE.md, Chung & Ooi 2011):
// Hertz maximum overlap, maximum force and contact time (tests 1 and 2), the rebound
// velocity ratio against the restitution coefficient (test 3), and the linear law's
// contact time and restitution. Each check prints its relative error and fails above 1 %.
#include <vofdem/dem/contact_laws.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>
#include <utility>

using namespace vofdem::DEM;

namespace
{
  struct Impact
  {
    double max_overlap  = 0;
    double max_force    = 0;
    double contact_time = 0;
    double rebound      = 0;
  };

  // A normal impact in the relative coordinate: m* d2(delta)/dt2 = -F_n, from
  // delta = 0 at the approach speed v0 until the grains separate. Velocity Verlet
  // with the damping evaluated at the half-step velocity, as in the DEM loop.
  template <typename Law>
  Impact
  impact(const MaterialPair &p, const double r_eff, const double m_eff, const double v0)
  {
    const double  dt = Law::contact_time(p, r_eff, m_eff, v0) / 20000;
    const Vector3 normal({1., 0., 0.});
    const Vector3 no_rotation;
    Vector3       history;
    Impact        result;
    double        overlap = 0, speed = v0, t = 0, acceleration = 0;
    while (true)
      {
        const double half = speed + 0.5 * dt * acceleration;
        const double next = overlap + dt * half;
        if (next <= 0 && t > 0)
          {
            result.contact_time = t + dt * overlap / (overlap - next);
            result.rebound      = -half / v0;
            return result;
          }
        overlap = next;
        t += dt;
        const ContactForce f = contact_force<
          Law>(p, r_eff, m_eff, normal, overlap, half * normal, no_rotation, history, dt, 0., 0.);
        acceleration       = -f.normal_force / m_eff;
        speed              = half + 0.5 * dt * acceleration;
        result.max_overlap = std::max(result.max_overlap, overlap);
        result.max_force   = std::max(result.max_force, f.normal_force);
      }
  }

  int n_failed = 0;

  void
  check(const char *what, const double value, const double reference, const double tolerance)
  {
    const double error = std::abs(value - reference) / std::abs(reference);
    const bool   ok    = error <= tolerance;
    n_failed += ok ? 0 : 1;
    std::printf("  %-34s %.4e (reference %.4e), relative error %.1e %s\n",
                what,
                value,
                reference,
                error,
                ok ? "ok" : "FAILED");
  }

  double
  sphere_mass(const Material &m, const double radius)
  {
    return m.density * 4. / 3. * M_PI * radius * radius * radius;
  }
} // namespace

int
main()
{
  const Material rigid{1e300, 0., 1e300};

  std::printf("Chung & Ooi test 1: two equal spheres R = 0.01 m at 10 m/s each (e = 1)\n");
  for (const auto &[name, material, d_ref, f_ref, t_ref] :
       {std::tuple<const char *, Material, double, double, double>{"glass",
                                                                   {48e9, 0.20, 2800},
                                                                   274.1e-6,
                                                                   10.70e3,
                                                                   40.34e-6},
        {"limestone", {20e9, 0.25, 2500}, 368.3e-6, 7.11e3, 54.20e-6}})
    {
      const MaterialPair p = MaterialPair::make(material, material, 1., 0., 0., 0.);
      const double       m = sphere_mass(material, 0.01);
      const Impact       i = impact<HertzMindlin>(p, 0.005, 0.5 * m, 20.);
      std::printf(" %s\n", name);
      check("maximum overlap (m)", i.max_overlap, d_ref, 0.01);
      check("maximum force (N)", i.max_force, f_ref, 0.01);
      check("contact time (s)", i.contact_time, t_ref, 0.01);
    }

  std::printf("Chung & Ooi test 2: sphere R = 0.1 m at 0.2 m/s on a rigid plane (e = 1)\n");
  for (const auto &[name, material, d_ref, f_ref, t_ref] :
       {std::tuple<const char *, Material, double, double, double>{"Al alloy",
                                                                   {70e9, 0.30, 2699},
                                                                   49.72e-6,
                                                                   11.37e3,
                                                                   731.6e-6},
        {"Mg alloy", {40e9, 0.35, 1800}, 52.12e-6, 7.23e3, 767.0e-6}})
    {
      const MaterialPair p = MaterialPair::make(material, rigid, 1., 0., 0., 0.);
      const Impact       i = impact<HertzMindlin>(p, 0.1, sphere_mass(material, 0.1), 0.2);
      std::printf(" %s\n", name);
      check("maximum overlap (m)", i.max_overlap, d_ref, 0.01);
      check("maximum force (N)", i.max_force, f_ref, 0.01);
      check("contact time (s)", i.contact_time, t_ref, 0.01);
    }

  std::printf("Chung & Ooi test 3: R = 2.5 mm glass sphere at 3.9 m/s on a rigid plane\n");
  const Material glass{48e9, 0.20, 2800};
  for (const double e : {0.2, 0.4, 0.6, 0.8, 1.0})
    {
      const MaterialPair p = MaterialPair::make(glass, rigid, e, 0., 0., 0.);
      const double       m = sphere_mass(glass, 2.5e-3);
      std::printf(" e = %.1f\n", e);
      check("Hertz rebound velocity ratio",
            impact<HertzMindlin>(p, 2.5e-3, m, 3.9).rebound,
            e,
            0.01);
    }

  std::printf(
    "Linear law with LIGGGHTS hooke stiffness (Y = 5e6 Pa, nu = 0.3, d = 2 mm, v_c = 1.5 m/s)\n");
  const Material soft{5e6, 0.3, 2500};
  for (const double e : {0.2, 0.5, 0.9, 1.0})
    {
      const MaterialPair p  = MaterialPair::make(soft, soft, e, 0., 0., 1.5);
      const double       m  = sphere_mass(soft, 1e-3);
      const Impact       i  = impact<LinearSpringDashpot>(p, 0.5e-3, 0.5 * m, 1.0);
      const double       tc = LinearSpringDashpot::contact_time(p, 0.5e-3, 0.5 * m, 1.0);
      std::printf(" e = %.1f\n", e);
      check("rebound velocity ratio", i.rebound, e, 0.01);
      check("contact time (s)", i.contact_time, tc, 0.01);
    }

  {
    // With the force clipped at zero the grains separate when k delta + c d(delta)/dt
    // reaches 0, before the overlap closes, so the effective restitution exceeds the
    // nominal one (REFERENCE.md: about 0.33 at 0.2). Analytic: delta = A e^{-a t}
    // sin(w t) with a = c / 2m*, separating at tan(w t*) = -c w / (k - c a) with
    // e_eff = e^{-a t*} |cos(w t*) - (a / w) sin(w t*)|.
    MaterialPair p       = MaterialPair::make(soft, soft, 0.2, 0., 0., 1.5);
    p.clip_attraction    = true;
    const double       m = sphere_mass(soft, 1e-3);
    const Coefficients c = LinearSpringDashpot::coefficients(p, 0.5e-3, 0.5 * m, 0);
    const double       a = c.gamma_n / m; // c / (2 m*) with m* = m / 2
    const double       w = std::sqrt(c.k_n / (0.5 * m) - a * a);
    const double       t = (M_PI + std::atan(-c.gamma_n * w / (c.k_n - c.gamma_n * a))) / w;
    const double e_ef    = std::exp(-a * t) * std::abs(std::cos(w * t) - a / w * std::sin(w * t));
    std::printf(" e = 0.2 with the normal force clipped at zero\n");
    check("effective rebound velocity ratio",
          impact<LinearSpringDashpot>(p, 0.5e-3, 0.5 * m, 1.0).rebound,
          e_ef,
          0.01);
  }

  std::printf("Oblique impact of two grains in 3D, with rotation\n");
  for (const auto &[friction, restitution] : {std::pair<double, double>{0., 1.}, {0.5, 0.9}})
    {
      const MaterialPair p = MaterialPair::make(soft, soft, restitution, friction, 0., 1.5);
      const double       R = 1e-3, m = sphere_mass(soft, R), I = 0.4 * m * R * R;
      Vector3            x[2] = {Vector3({0., 0., 0.}), Vector3({2.2e-3, 1.0e-3, 0.})};
      Vector3            v[2] = {Vector3({1., 0., 0.}), Vector3({-0.5, 0., 0.2})};
      Vector3            w[2];
      Vector3            history, force[2], torque[2];
      const double       dt     = LinearSpringDashpot::contact_time(p, 0.5 * R, 0.5 * m, 1.) / 2000;
      const auto         energy = [&] {
        return 0.5 * m * (v[0] * v[0] + v[1] * v[1]) + 0.5 * I * (w[0] * w[0] + w[1] * w[1]);
      };
      const Vector3 momentum_before = m * (v[0] + v[1]);
      const double  energy_before   = energy();
      const auto    forces          = [&] {
        force[0] = force[1] = torque[0] = torque[1] = Vector3();
        const Vector3 d                             = x[1] - x[0];
        const double  overlap                       = 2 * R - d.norm();
        if (overlap <= 0)
          {
            history = Vector3();
            return;
          }
        const Vector3      n   = d / d.norm();
        const double       arm = R - 0.5 * overlap;
        const Vector3      u   = v[0] - v[1] + dealii::cross_product_3d(arm * (w[0] + w[1]), n);
        const ContactForce f   = contact_force<LinearSpringDashpot>(p,
                                                                  0.5 * R,
                                                                  0.5 * m,
                                                                  n,
                                                                  overlap,
                                                                  u,
                                                                  w[0] - w[1],
                                                                  history,
                                                                  dt,
                                                                  arm,
                                                                  arm);
        force[0]               = f.force_on_i;
        force[1]               = -f.force_on_i;
        torque[0]              = f.torque_on_i;
        torque[1]              = f.torque_on_j;
      };
      forces();
      for (unsigned int step = 0; step < 20000; ++step)
        {
          for (unsigned int k = 0; k < 2; ++k)
            {
              v[k] += (0.5 * dt / m) * force[k];
              w[k] += (0.5 * dt / I) * torque[k];
              x[k] += dt * v[k];
            }
          forces();
          for (unsigned int k = 0; k < 2; ++k)
            {
              v[k] += (0.5 * dt / m) * force[k];
              w[k] += (0.5 * dt / I) * torque[k];
            }
        }
      const Vector3 momentum_after = m * (v[0] + v[1]);
      std::printf(" friction %.1f, restitution %.1f: spin after %.3e rad/s\n",
                  friction,
                  restitution,
                  w[0].norm());
      const double change = (momentum_after - momentum_before).norm() / momentum_before.norm();
      std::printf("  %-34s %.1e %s\n",
                  "momentum change (relative)",
                  change,
                  change < 1e-14 ? "ok" : "FAILED");
      n_failed += change < 1e-14 ? 0 : 1;
      if (friction == 0 && restitution == 1)
        check("kinetic energy after / before", energy() / energy_before, 1., 1e-6);
      else
        {
          const bool lost = energy() < energy_before;
          std::printf("  %-34s %s\n", "energy decreases", lost ? "ok" : "FAILED");
          n_failed += lost ? 0 : 1;
        }
    }

  std::printf("%s: %d check(s) failed\n", n_failed == 0 ? "PASSED" : "FAILED", n_failed);
  return n_failed == 0 ? 0 : 1;
}
