#!/usr/bin/env python3
"""Independent evaluation of tests/unit/zanke.cc: writes tests/unit/zanke.output.

Zanke (2003) as the seed's eqs. 9-10 state them (with Zanke's B, DESIGN.md), solved for
k_s+ by plain bisection on [0, Re_r / 0.8] to the last bit (the C++ uses a guarded Newton),
in the original form [(1 - P_t)/k^2 + P_t/B^2]^(-1/2) (the C++ uses an equivalent form
without the pole at B = 0); and splitmix64 / Box-Muller re-implemented in Python integers.
Run: python3 tests/unit/zanke_reference.py > tests/unit/zanke.output
"""
import math

NU = 1.0e-3 / 998.2  # water (REFERENCE.md)
H_D = 100.0


def ratio9(k):
    if k <= 0:
        return 0.8
    p = 1 - math.exp(-0.08 * k)
    b = (1 - p) * (2.5 * math.log(k) + 5.25) + 8.5 * p
    return 0.8 + 0.9 * ((1 - p) / k**2 + p / b**2) ** -0.5


def ratio10(k, hd=H_D):
    return 0.31 * k * math.exp(-0.1 * k) + 1.8 * math.exp(-0.88 / hd) * (1 - math.exp(-0.1 * k))


def solve(re):
    lo, hi = 0.0, re / 0.8
    for _ in range(2000):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if mid * ratio9(mid) - re > 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


M64 = (1 << 64) - 1


def splitmix64(x):
    x = (x + 0x9E3779B97F4A7C15) & M64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & M64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & M64
    return x ^ (x >> 31)


def normal(seed, gid, draw):
    h1 = splitmix64(splitmix64(splitmix64(seed) ^ gid) ^ draw)
    h2 = splitmix64(h1)
    u1 = ((h1 >> 11) + 1) * 2.0**-53
    u2 = (h2 >> 11) * 2.0**-53
    return math.sqrt(-2 * math.log(u1)) * math.cos(6.283185307179586 * u2)


print("# Zanke at y = k_s = d in water (nu = %.6e m^2/s), h/d = 100" % NU)
print("# d (mm)  u_r (m/s)  u* (m/s)  k_s+  u_r/u*  u'_rms/u*  u'_rms/u_r")
for d in (0.1e-3, 0.5e-3, 2e-3, 10e-3):
    for ur in (0.01, 0.1, 0.29, 1.0, 5.0):
        k = solve(ur * d / NU)
        print("%g %g %.12e %.12e %.12e %.12e %.12e"
              % (d * 1e3, ur, k * NU / d, k, ratio9(k), ratio10(k), ratio10(k) / ratio9(k)))
print("# eq. 10 at k_s+ = 76 for h/d = 10, 100, 1000")
for hd in (10.0, 100.0, 1000.0):
    print("%g %.12e" % (hd, ratio10(76.0, hd)))
print("# n for seed 7, ids 0..2, draws 0..2")
for gid in range(3):
    print(" ".join("%.12e" % normal(7, gid, k) for k in range(3)))
