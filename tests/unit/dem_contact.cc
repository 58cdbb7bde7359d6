// DEM contact laws against the analytic impact benchmarks (REFERENCE.md, Chung & Ooi 2011):
// Hertz maximum overlap, maximum force and contact time (tests 1 and 2), the rebound
// velocity ratio against the restitution coefficient (test 3), and the linear law's
// contact time and restitution. Each check prints its relative error and fails above 1 %.
// Newton's third law and the torques: the solver's contact_force() called for (i, j) and
// (j, i) in an oblique impact of two unequal grains (see the last block).
#include <vofdem/dem/contact_laws.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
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

  // Newton's third law through the solver's contact code. The DEM computes a pair that
  // crosses a rank boundary twice, on each rank with its own grain as i and its own
  // tangential history, so the two grains' forces and torques come from two calls of
  // contact_force(): (i, j) and (j, i). Here two unequal grains of two materials meet
  // obliquely with spin, sliding and rolling friction; every step evaluates both calls,
  // with the inputs the DEM loop builds (dem_solver.cc: arms r - overlap/2, relative
  // velocity of the surfaces, MaterialPair::make in table order). Checked at every step:
  // F_ji = -F_ij and the torque on j from (j, i) = torque_on_j of (i, j), bit for bit (every
  // operation is odd in the swapped inputs); the torques balance about the contact point
  // (x_i + arm_i n = x_j - arm_j n) to round-off; and, integrated by velocity Verlet with
  // these forces, linear and angular momentum (about the origin) stay constant to round-off.
  std::printf("Oblique impact of two unequal grains in 3D: the pair (i, j) against (j, i)\n");
  const Material stiff{2e7, 0.25, 2000};
  for (const auto &[law, friction, restitution, rolling] :
       {std::tuple<const char *, double, double, double>{"linear", 0., 1., 0.},
        {"linear", 0.5, 0.9, 0.01},
        {"hertz", 0.3, 0.7, 0.05}})
    {
      const bool         hertz = std::string(law) == "hertz";
      const MaterialPair p_ij =
        MaterialPair::make(soft, stiff, restitution, friction, rolling, 1.5);
      const MaterialPair p_ji =
        MaterialPair::make(stiff, soft, restitution, friction, rolling, 1.5);
      const double R[2] = {1e-3, 1.5e-3};
      const double m[2] = {sphere_mass(soft, R[0]), sphere_mass(stiff, R[1])};
      const double I[2] = {0.4 * m[0] * R[0] * R[0], 0.4 * m[1] * R[1] * R[1]};
      Vector3      x[2] = {Vector3({0., 0., 0.}), Vector3({2.7e-3, 1.1e-3, 0.4e-3})};
      Vector3      v[2] = {Vector3({1., 0., 0.}), Vector3({-0.5, 0., 0.2})};
      Vector3      w[2] = {Vector3({0., 30., -50.}), Vector3({80., 0., 20.})};
      Vector3      history_ij, history_ji, force[2], torque[2];
      const double r_eff = R[0] * R[1] / (R[0] + R[1]), m_eff = m[0] * m[1] / (m[0] + m[1]);
      const double dt        = LinearSpringDashpot::contact_time(p_ij, r_eff, m_eff, 1.) / 2000;
      double       third_law = 0, torque_pair = 0, torque_balance = 0, force_scale = 0;
      unsigned int n_contact_steps = 0;
      const auto   call =
        [&](const MaterialPair &p, const unsigned int a, const unsigned int b, Vector3 &history) {
          const Vector3 d        = x[b] - x[a];
          const double  distance = d.norm();
          const double  overlap  = R[a] + R[b] - distance;
          const Vector3 n        = d / distance;
          const double  arm_a = R[a] - 0.5 * overlap, arm_b = R[b] - 0.5 * overlap;
          const Vector3 u  = v[a] - v[b] + dealii::cross_product_3d(arm_a * w[a] + arm_b * w[b], n);
          const double  re = R[a] * R[b] / (R[a] + R[b]), me = m[a] * m[b] / (m[a] + m[b]);
          return hertz ? contact_force<HertzMindlin>(p,
                                                     re,
                                                     me,
                                                     n,
                                                     overlap,
                                                     u,
                                                     w[a] - w[b],
                                                     history,
                                                     dt,
                                                     arm_a,
                                                     arm_b) :
                         contact_force<LinearSpringDashpot>(p,
                                                            re,
                                                            me,
                                                            n,
                                                            overlap,
                                                            u,
                                                            w[a] - w[b],
                                                            history,
                                                            dt,
                                                            arm_a,
                                                            arm_b);
        };
      const auto momenta = [&] {
        Vector3 linear, angular;
        for (unsigned int k = 0; k < 2; ++k)
          {
            linear += m[k] * v[k];
            angular += m[k] * dealii::cross_product_3d(x[k], v[k]) + I[k] * w[k];
          }
        return std::make_pair(linear, angular);
      };
      const auto forces = [&] {
        force[0] = force[1] = torque[0] = torque[1] = Vector3();
        const Vector3 d                             = x[1] - x[0];
        const double  overlap                       = R[0] + R[1] - d.norm();
        if (overlap <= 0)
          {
            history_ij = history_ji = Vector3();
            return;
          }
        ++n_contact_steps;
        const ContactForce f_ij = call(p_ij, 0, 1, history_ij);
        const ContactForce f_ji = call(p_ji, 1, 0, history_ji);
        force[0]                = f_ij.force_on_i;
        torque[0]               = f_ij.torque_on_i;
        force[1]                = f_ji.force_on_i;
        torque[1]               = f_ji.torque_on_i;
        third_law               = std::max(third_law, (f_ij.force_on_i + f_ji.force_on_i).norm());
        torque_pair             = std::max(torque_pair,
                               (f_ij.torque_on_j - f_ji.torque_on_i).norm() +
                                 (f_ji.torque_on_j - f_ij.torque_on_i).norm());
        force_scale             = std::max(force_scale, f_ij.force_on_i.norm());
        const Vector3 n         = d / d.norm();
        const Vector3 c         = x[0] + (R[0] - 0.5 * overlap) * n; // = x[1] - arm_j n
        const Vector3 total     = dealii::cross_product_3d(x[0] - c, force[0]) +
                              dealii::cross_product_3d(x[1] - c, force[1]) + torque[0] + torque[1];
        torque_balance = std::max(torque_balance, total.norm() / (R[1] * f_ij.force_on_i.norm()));
      };
      const auto energy = [&] {
        return 0.5 *
               (m[0] * v[0] * v[0] + m[1] * v[1] * v[1] + I[0] * w[0] * w[0] + I[1] * w[1] * w[1]);
      };
      const auto [linear_before, angular_before] = momenta();
      const double energy_before                 = energy();
      forces();
      for (unsigned int step = 0; step < 20000; ++step)
        {
          for (unsigned int k = 0; k < 2; ++k)
            {
              v[k] += (0.5 * dt / m[k]) * force[k];
              w[k] += (0.5 * dt / I[k]) * torque[k];
              x[k] += dt * v[k];
            }
          forces();
          for (unsigned int k = 0; k < 2; ++k)
            {
              v[k] += (0.5 * dt / m[k]) * force[k];
              w[k] += (0.5 * dt / I[k]) * torque[k];
            }
        }
      const auto [linear_after, angular_after] = momenta();
      std::printf(" %s law, friction %.1f, restitution %.1f, rolling friction %.2f: "
                  "%u steps in contact\n",
                  law,
                  friction,
                  restitution,
                  rolling,
                  n_contact_steps);
      const auto exact = [&](const char *what, const double value) {
        std::printf("  %-44s %.1e %s\n", what, value, value == 0 ? "ok" : "FAILED");
        n_failed += value == 0 ? 0 : 1;
      };
      const auto small = [&](const char *what, const double value, const double bound) {
        std::printf("  %-44s %s (allowed %.0e) %s\n",
                    what,
                    value <= bound ? "below" : "ABOVE",
                    bound,
                    value <= bound ? "ok" : "FAILED");
        n_failed += value <= bound ? 0 : 1;
      };
      if (n_contact_steps == 0 || force_scale == 0)
        {
          std::printf("  the grains did not touch FAILED\n");
          ++n_failed;
        }
      exact("max |F_ij + F_ji| (N)", third_law);
      exact("max |torque_j of (i,j) - torque_i of (j,i)|", torque_pair);
      // Measured: torque balance 8e-16 (relative to R_j |F|), momentum changes 8e-15 and
      // 1.2e-12 after the 20000 steps (the round-off of the position updates); a torque of
      // the wrong sign or arm changes the angular momentum by O(1).
      small("torque balance about the contact point", torque_balance, 1e-14);
      small("linear momentum change (relative)",
            (linear_after - linear_before).norm() / linear_before.norm(),
            5e-14);
      small("angular momentum change (relative)",
            (angular_after - angular_before).norm() / angular_before.norm(),
            1e-11);
      // The oblique impact's outcome, as a regression of the contact code.
      std::printf("  velocity of i after   %.10e %.10e %.10e\n", v[0][0], v[0][1], v[0][2]);
      std::printf("  spin of j after       %.10e %.10e %.10e\n", w[1][0], w[1][1], w[1][2]);
      std::printf("  kinetic energy after  %.10e J\n", energy());
      if (friction == 0 && restitution == 1)
        check("kinetic energy after / before", energy() / energy_before, 1., 1e-6);
      else
        {
          const bool lost = energy() < energy_before;
          std::printf("  %-44s %s\n", "energy decreases", lost ? "ok" : "FAILED");
          n_failed += lost ? 0 : 1;
        }
    }

  std::printf("%s: %d check(s) failed\n", n_failed == 0 ? "PASSED" : "FAILED", n_failed);
  return n_failed == 0 ? 0 : 1;
}
