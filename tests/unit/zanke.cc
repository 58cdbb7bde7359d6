// Zanke at the bed (include/vofdem/coupling/zanke.h, seed eqs. 9-10): u*, k_s+, u_r/u*,
// u'_rms/u* and u'_rms/u_r for several u_r and d in water, eq. 10's h/d, and the first counter-
// based normal numbers n. zanke.output is the independent evaluation of zanke_reference.py
// (bisection in Python on the original form of eq. 9, splitmix64 in Python integers); the
// C++ solves eq. 9 by its guarded Newton. Compared to -r 1e-11 (both solve to ~1e-15).
#include <vofdem/coupling/zanke.h>

#include <cstdio>

using namespace vofdem;

int
main()
{
  const double nu = 1.0e-3 / 998.2, h_d = 100;
  std::printf("# Zanke at y = k_s = d in water (nu = %.6e m^2/s), h/d = 100\n", nu);
  std::printf("# d (mm)  u_r (m/s)  u* (m/s)  k_s+  u_r/u*  u'_rms/u*  u'_rms/u_r\n");
  for (const double d : {0.1e-3, 0.5e-3, 2e-3, 10e-3})
    for (const double ur : {0.01, 0.1, 0.29, 1.0, 5.0})
      {
        const auto   solve = Zanke::roughness_reynolds(ur * d / nu);
        const double k     = solve.ks;
        const auto   t     = Zanke::turbulence(ur, d, nu, h_d);
        std::printf("%g %g %.12e %.12e %.12e %.12e %.12e\n",
                    d * 1e3,
                    ur,
                    t.friction_velocity,
                    k,
                    Zanke::velocity_ratio(k),
                    t.rms_ratio,
                    t.intensity);
      }
  std::printf("# eq. 10 at k_s+ = 76 for h/d = 10, 100, 1000\n");
  for (const double hd : {10., 100., 1000.})
    std::printf("%g %.12e\n", hd, Zanke::rms_ratio(76., hd));
  std::printf("# n for seed 7, ids 0..2, draws 0..2\n");
  for (unsigned int id = 0; id < 3; ++id)
    std::printf("%.12e %.12e %.12e\n",
                CounterRandom::normal(7, id, 0),
                CounterRandom::normal(7, id, 1),
                CounterRandom::normal(7, id, 2));
}
