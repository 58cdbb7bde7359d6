// Zanke (2003) at the bed (seed eqs. 8-10): the friction velocity u* from the mean velocity
// at a grain (eq. 9 at y = k_s = d), the turbulence ratio u'_rms/u* (eq. 10) and the factor
// (1 + n u'_rms/u_r)^2 of the fluctuated drag (eq. 8); and the counter-based normal random
// numbers n of the fluctuation. Plain inline functions (no deal.II, no state): the coupling
// calls them per grain; tests/unit/zanke.cc checks them.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace vofdem
{
  namespace Zanke
  {
    /** P_t = 1 - exp(-0.08 k_s+) (seed, after eq. 9; Zanke 2003). */
    inline double
    transition(const double ks)
    {
      return -std::expm1(-0.08 * ks);
    }

    /**
     * B = (1 - P_t)(2.5 ln k_s+ + 5.25) + 8.5 P_t: Zanke's own form, the smooth-wall log law
     * at y = k_s blended into the rough-wall 8.5 (the seed prints 2.5 ln(k_s+ + 5.25), a
     * misprint; DESIGN.md). For k_s+ > 0.
     */
    inline double
    log_law_constant(const double ks)
    {
      const double p = transition(ks);
      return (1 - p) * (2.5 * std::log(ks) + 5.25) + 8.5 * p;
    }

    /**
     * u_r/u* of eq. 9 at y = k_s (ln(y/k_s) = 0):
     * 0.8 + 0.9 [(1 - P_t)/k_s+^2 + P_t/B^2]^(-1/2), written as
     * 0.8 + 0.9 k_s+ |B| / sqrt((1 - P_t) B^2 + P_t k_s+^2), which has no singularity where B
     * changes sign (k_s+ = 0.118). Its limit 0.8 at k_s+ = 0. If `derivative` is given, it
     * receives d(u_r/u*)/dk_s+.
     */
    inline double
    velocity_ratio(const double ks, double *derivative = nullptr)
    {
      if (!(ks > 0))
        {
          if (derivative != nullptr)
            *derivative = 0.9; // the limit of d/dks of 0.8 + 0.9 ks
          return 0.8;
        }
      const double e  = std::exp(-0.08 * ks);
      const double p  = 1 - e;
      const double dp = 0.08 * e;
      const double l  = 2.5 * std::log(ks) + 5.25;
      const double b  = e * l + 8.5 * p;
      const double db = -dp * l + e * 2.5 / ks + 8.5 * dp;
      const double q  = e * b * b + p * ks * ks;
      const double sq = std::sqrt(q);
      const double s  = ks * std::abs(b) / sq; // [(1 - P_t)/ks^2 + P_t/B^2]^(-1/2)
      if (derivative != nullptr)
        {
          const double dq = -dp * b * b + 2 * e * b * db + dp * ks * ks + 2 * p * ks;
          const double sb = b >= 0 ? 1. : -1.;
          *derivative     = 0.9 * (sb * (b + ks * db) / sq - 0.5 * s * dq / q);
        }
      return 0.8 + 0.9 * s;
    }

    /** The result of the solve of eq. 9 for k_s+. */
    struct RoughnessReynolds
    {
      double       ks         = 0;
      unsigned int iterations = 0;
      /** Iterations that fell back to bisection. */
      unsigned int bisections = 0;
      bool         converged  = false;
    };

    /**
     * k_s+ = u* d / nu from Re_r = u_r d / nu: the root of H(k) = k (u_r/u*)(k) - Re_r.
     * u_r/u* lies in [0.8, 10.3] (its maximum 10.30 at k_s+ = 10.6), so the root lies in
     * [Re_r/10.5, Re_r/0.8]; Newton's method on H, kept inside that bracket, which shrinks
     * with each evaluation, and bisection where a Newton step would leave the bracket or does
     * not halve |H|. H increases everywhere but in 0.1171 < k_s+ < 0.1186 (where B changes
     * sign and u_r/u* dips by 3 %): there the solve returns one of up to three roots (they
     * differ by at most 1.2 %). Converged when |H| <= 4e-16 Re_r, the Newton step is below
     * 1e-14 k_s+ or the bracket below 1e-13 k_s+.
     */
    inline RoughnessReynolds
    roughness_reynolds(const double re)
    {
      RoughnessReynolds r;
      if (!(re > 0))
        {
          r.converged = true;
          return r;
        }
      double lo = re / 10.5, hi = re / 0.8;
      // First guess: the viscous limit 0.8 k + 0.9 k^2 = Re below, the rough limit 8.45 k above
      double k             = re < 50 ? (-0.8 + std::sqrt(0.64 + 3.6 * re)) / 1.8 : re / 8.45;
      k                    = std::min(std::max(k, lo), hi);
      double last_residual = HUGE_VAL;
      for (r.iterations = 1; r.iterations <= 200; ++r.iterations)
        {
          double       df;
          const double f  = velocity_ratio(k, &df);
          const double h  = k * f - re;
          const double dh = f + k * df;
          if (h > 0)
            hi = k;
          else
            lo = k;
          if (std::abs(h) <= 4e-16 * re || hi - lo <= 1e-13 * k)
            {
              r.converged = true;
              break;
            }
          double next = dh > 0 ? k - h / dh : -1;
          if (!(next > lo && next < hi) || std::abs(h) > 0.5 * last_residual)
            {
              next = 0.5 * (lo + hi);
              ++r.bisections;
            }
          last_residual = std::abs(h);
          if (std::abs(next - k) <= 1e-14 * k)
            {
              k           = next;
              r.converged = true;
              break;
            }
          k = next;
        }
      r.ks = k;
      return r;
    }

    /**
     * u'_rms/u* of eq. 10 at y = k_s, with k_s+ = Re*:
     * 0.31 k_s+ exp(-0.1 k_s+) + 1.8 exp(-0.88 d/h) (1 - exp(-0.1 k_s+)).
     */
    inline double
    rms_ratio(const double ks, const double depth_ratio)
    {
      const double e = std::exp(-0.1 * ks);
      return 0.31 * ks * e + 1.8 * std::exp(-0.88 / depth_ratio) * (1 - e);
    }

    /** What the coupling needs of Zanke's bed turbulence at one grain. */
    struct Turbulence
    {
      /** u* (m/s) */
      double friction_velocity = 0;
      /** u'_rms / u* (eq. 10) */
      double rms_ratio = 0;
      /** u'_rms / u_r = (u'_rms/u*) / (u_r/u*), 0 at u_r = 0 */
      double intensity = 0;
    };

    /** u*, u'_rms/u* and u'_rms/u_r of a grain of diameter d with the mean slip u_r. */
    inline Turbulence
    turbulence(const double slip, const double d, const double nu, const double depth_ratio)
    {
      Turbulence   t;
      const double ks     = roughness_reynolds(slip * d / nu).ks;
      t.friction_velocity = ks * nu / d;
      t.rms_ratio         = rms_ratio(ks, depth_ratio);
      t.intensity         = t.rms_ratio / velocity_ratio(ks);
      return t;
    }

    /** (1 + n u'_rms/u_r)^2 of eq. 8, the factor on the mean drag. */
    inline double
    drag_factor(const double n, const double intensity)
    {
      const double a = 1 + n * intensity;
      return a * a;
    }
  } // namespace Zanke

  /**
   * Counter-based random numbers: the same draw for the same (seed, grain id, draw index)
   * whatever the decomposition, the order of the grains or a restart. splitmix64 (Steele,
   * Lea & Flood 2014, the finaliser of Java's SplittableRandom) applied in a chain to the
   * three keys gives two 53-bit uniforms, and Box-Muller one normal number.
   */
  namespace CounterRandom
  {
    inline std::uint64_t
    splitmix64(std::uint64_t x)
    {
      x += 0x9e3779b97f4a7c15ULL;
      x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
      x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
      return x ^ (x >> 31);
    }

    /** A 64-bit hash of the three keys (each key passes through the mixer in turn). */
    inline std::uint64_t
    hash(const std::uint64_t seed, const std::uint64_t id, const std::uint64_t draw)
    {
      return splitmix64(splitmix64(splitmix64(seed) ^ id) ^ draw);
    }

    /** n ~ N(0, 1): Box-Muller of u1 in (0, 1] and u2 in [0, 1) from the hash. */
    inline double
    normal(const std::uint64_t seed, const std::uint64_t id, const std::uint64_t draw)
    {
      const std::uint64_t h1 = hash(seed, id, draw);
      const std::uint64_t h2 = splitmix64(h1);
      const double        u1 = (static_cast<double>(h1 >> 11) + 1.) * 0x1.0p-53;
      const double        u2 = static_cast<double>(h2 >> 11) * 0x1.0p-53;
      return std::sqrt(-2 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    }
  } // namespace CounterRandom
} // namespace vofdem
