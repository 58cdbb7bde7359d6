// Drag laws of the unresolved CFD-DEM coupling (seed eq. 7, Table 1; REFERENCE.md): the force
// of the fluid on one grain, F_D = gamma (u_f - u_p), with gamma in kg/s from the local void
// fraction eps, the slip speed |u_f - u_p|, the diameter d and the fluid's rho and mu.
// Plain inline functions (no deal.II): the coupling's force loop calls them per grain.
#pragma once

#include <vofdem/particles/grain_geometry.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace vofdem
{
  namespace Drag
  {
    /** Reynolds number of the slip as the laws define it: eps rho |u_r| d / mu. */
    inline double
    reynolds(const double eps, const double slip, const double d, const double rho, const double mu)
    {
      return eps * rho * slip * d / mu;
    }

    /**
     * Koch & Hill (2001) as in CFDEMcoupling and Lethe (REFERENCE.md), phi = 1 - eps:
     * F0 for phi < 0.4 (the dilute fit) and 10 phi / eps^3 above.
     */
    inline double
    koch_hill_f0(const double phi)
    {
      const double eps = 1 - phi;
      if (phi >= 0.4)
        return 10 * phi / (eps * eps * eps);
      const double log_term = phi > 0 ? 135. / 64. * phi * std::log(phi) : 0.;
      return (1 + 3 * std::sqrt(0.5 * phi) + log_term + 16.14 * phi) /
             (1 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi);
    }

    inline double
    koch_hill_f3(const double phi)
    {
      const double eps = 1 - phi;
      return 0.0673 + 0.212 * phi + 0.0232 / std::pow(eps, 5);
    }

    /**
     * Koch-Hill: F_D = 3 pi mu d eps^2 (F0 + F3 Re_p / 2) (u_f - u_p), Re_p = eps |u_r| d / nu;
     * the seed's eq. 7 with beta = 18 mu eps^2 phi (F0 + F3 Re_p / 2) / d^2 and
     * F_D = V_p beta / phi (u_f - u_p). eps is clamped to [0.4, 1] as in CFDEM.
     */
    inline double
    koch_hill(const double eps_in,
              const double slip,
              const double d,
              const double rho,
              const double mu)
    {
      const double eps = std::clamp(eps_in, 0.4, 1.0);
      const double phi = 1 - eps;
      const double re  = reynolds(eps, slip, d, rho, mu);
      return 3 * M_PI * mu * d * eps * eps * (koch_hill_f0(phi) + 0.5 * koch_hill_f3(phi) * re);
    }

    /**
     * Schiller & Naumann (1933), a single sphere: F_D = 1/2 rho C_D (pi d^2 / 4) |u_r| u_r with
     * C_D = 24 / Re (1 + 0.15 Re^0.687) below Re = 1000 and 0.44 above; Re = rho |u_r| d / mu
     * (no void fraction).
     */
    inline double
    schiller_naumann(const double,
                     const double slip,
                     const double d,
                     const double rho,
                     const double mu)
    {
      const double re = reynolds(1., slip, d, rho, mu);
      if (re < 1e-12)
        return 3 * M_PI * mu * d; // the Stokes limit of C_D Re / 24 = 1
      const double cd = re < 1000 ? 24 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
      return 0.5 * rho * cd * 0.25 * M_PI * d * d * slip;
    }

    /**
     * Di Felice (1994): F_D = 1/2 rho C_D (pi d^2 / 4) eps^2 |u_r| u_r eps^(-chi) with the
     * Dallavalle C_D = (0.63 + 4.8 / sqrt(Re))^2, Re = eps rho |u_r| d / mu, and
     * chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2). At eps = 1 it is Dallavalle's single sphere.
     */
    inline double
    di_felice(const double eps,
              const double slip,
              const double d,
              const double rho,
              const double mu)
    {
      const double re  = std::max(reynolds(eps, slip, d, rho, mu), 1e-12);
      const double cd  = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
      const double lg  = 1.5 - std::log10(re);
      const double chi = 3.7 - 0.65 * std::exp(-0.5 * lg * lg);
      // 1/2 rho C_D A eps^2 |u_r| with C_D Re finite as |u_r| -> 0: write C_D |u_r| via Re.
      return 0.5 * rho * cd * 0.25 * M_PI * d * d * eps * eps * slip * std::pow(eps, -chi);
    }

    /** A drag law: gamma(eps, |u_f - u_p|, d, rho, mu). */
    using Law = double (*)(double, double, double, double, double);

    /**
     * Terminal velocity of a single grain (density rho_p) settling under gravity g in fluid at
     * void fraction eps: the root of gamma(v) v = (rho_p - rho) g pi d^3 / 6 (bisection).
     */
    inline double
    terminal_velocity(const Law    law,
                      const double eps,
                      const double d,
                      const double rho_p,
                      const double rho,
                      const double mu,
                      const double g)
    {
      const double weight = (rho_p - rho) * g * grain::sphere_volume(d);
      double       lo = 0, hi = 100;
      for (int k = 0; k < 200; ++k)
        {
          const double v                                   = 0.5 * (lo + hi);
          (law(eps, v, d, rho, mu) * v < weight ? lo : hi) = v;
        }
      return 0.5 * (lo + hi);
    }
  } // namespace Drag
} // namespace vofdem
