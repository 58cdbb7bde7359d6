#!/usr/bin/env python3
"""Fluidised bed: the defluidisation branch of prm/fluidized-bed.prm, level by level.

Reads statistics.csv of a prm/fluidized-bed.prm run, averages each velocity level over its
last `--average` seconds, and prints:
  - the whole-bed pressure drop against the buoyant weight per area W/A (the plateau);
  - the slab pressure gradient normalised by (1 - eps_slab)(rho_p - rho) g;
  - U_mf where the packed-bed curve (a U + b U^2 fitted to the packed levels) meets the plateau,
    against the drag law's own U_mf at the measured eps_mf and against Wen & Yu (21.7 mm/s);
  - the bed expansion against Richardson-Zaki and against the drag law's own balance.
With --plot it writes the Delta P - U curve as a PNG.

Usage: benchmarks/fluidized-bed/analyze.py output/fluidized-bed/statistics.csv [--plot doc/images/fluidized-bed.png]
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "packed-bed"))
from run import drag_law_gradient, koch_hill_gamma, RHO, MU, D, RHO_P, G  # noqa: E402

# The schedule of prm/fluidized-bed.prm: (U in mm/s, start, end)
LEVELS = [50, 45, 40, 35, 30, 25, 20, 15, 10, 5]
FIRST, EACH = 1.0, 0.6
AREA = 0.025 * 0.025


def schedule():
    t = 0.0
    for k, u in enumerate(LEVELS):
        dur = FIRST if k == 0 else EACH
        yield u, t, t + dur
        t += dur


def balance_void_fraction(u):
    """The void fraction at which the law's drag at superficial velocity u carries a uniform
    bed: the expansion the drag law itself predicts."""
    lo, hi = 0.4, 0.99
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if drag_law_gradient(mid, u) > (1 - mid) * (RHO_P - RHO) * G:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def drag_law_umf(eps):
    """The superficial velocity at which the law's drag carries a uniform bed at eps."""
    target = (1 - eps) * (RHO_P - RHO) * G
    lo, hi = 1e-5, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if drag_law_gradient(eps, mid) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def terminal_velocity():
    w = (RHO_P - RHO) * G * math.pi * D**3 / 6
    lo, hi = 1e-6, 10.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if koch_hill_gamma(1.0, mid) * mid < w:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def fit_through_origin(us, ys):
    """Least squares y = a u + b u^2."""
    s11 = sum(u * u for u in us); s12 = sum(u**3 for u in us); s22 = sum(u**4 for u in us)
    r1 = sum(u * y for u, y in zip(us, ys)); r2 = sum(u * u * y for u, y in zip(us, ys))
    det = s11 * s22 - s12 * s12
    return (r1 * s22 - r2 * s12) / det, (s11 * r2 - s12 * r1) / det


def crossing(a, b, level):
    """u > 0 with a u + b u^2 = level."""
    if abs(b) < 1e-30:
        return level / a
    return (-a + math.sqrt(a * a + 4 * b * level)) / (2 * b)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("statistics")
    p.add_argument("--average", type=float, default=0.3, help="seconds at the end of each level")
    p.add_argument("--plot", default="")
    a = p.parse_args()
    with open(a.statistics) as f:
        rows = list(csv.DictReader(f))
    cols = ["pressure_drop", "slab_pressure_gradient", "slab_void_fraction", "bed_height", "bed_void_fraction",
            "momentum_balance_error", "particles"]
    grain_volume = float(rows[-1]["grain_volume"])
    weight = grain_volume * (RHO_P - RHO) * G / AREA
    levels = []
    for u, t0, t1 in schedule():
        sel = [r for r in rows if t1 - a.average <= float(r["time"]) <= t1 + 1e-9]
        if len(sel) < 5:
            continue
        m = {c: sum(float(r[c]) for r in sel) / len(sel) for c in cols}
        m["momentum_balance_error"] = max(float(r["momentum_balance_error"]) for r in sel)
        m["U"] = u * 1e-3
        m["normalised"] = m["slab_pressure_gradient"] / ((1 - m["slab_void_fraction"]) * (RHO_P - RHO) * G)
        levels.append(m)
    if not levels:
        print("no complete level in", a.statistics)
        return 1
    print(f"buoyant weight per area W/A = {weight:.2f} Pa (grain volume {grain_volume:.6e} m^3, A = {AREA} m^2)")
    print()
    print("| U (mm/s) | dP (Pa) | dP / (W/A) | slab -dp/dz / ((1-eps) drho g) | eps slab | bed height (m) | eps bed |")
    print("|---|---|---|---|---|---|---|")
    for m in levels:
        print(f"| {1e3*m['U']:.0f} | {m['pressure_drop']:.2f} | {m['pressure_drop']/weight:.4f} | {m['normalised']:.4f} "
              f"| {m['slab_void_fraction']:.4f} | {m['bed_height']:.4f} | {m['bed_void_fraction']:.4f} |")
    # Fluidised: the bed has expanded by more than 3 mm over its lowest height; packed: by
    # less than 0.5 mm (the levels in between are partly fluidised).
    lowest = min(m["bed_height"] for m in levels)
    fluid = [m for m in levels if m["bed_height"] > lowest + 3e-3]
    packed = [m for m in levels if m["bed_height"] < lowest + 0.5e-3]
    if fluid:
        plateau = sum(m["pressure_drop"] for m in fluid) / len(fluid)
        worst = max(abs(m["pressure_drop"] / weight - 1) for m in fluid)
        slab_worst = max(abs(m["normalised"] - 1) for m in fluid)
        listed = ", ".join("%.0f" % (1e3 * m["U"]) for m in fluid)
        print(f"\nfluidised levels (bed expanded by > 3 mm): {listed} mm/s")
        print(f"whole bed: plateau {plateau:.2f} Pa = {100*(plateau/weight-1):+.2f} % of W/A; worst level "
              f"{100*worst:.2f} % (target 3 %)")
        print(f"slab: -dp/dz against (1 - eps) drho g: worst level {100*slab_worst:.2f} %")
    eps_mf = None
    if len(packed) >= 2 and fluid:
        # whole bed
        aa, bb = fit_through_origin([m["U"] for m in packed], [m["pressure_drop"] for m in packed])
        umf_bed = crossing(aa, bb, weight)
        eps_mf_bed = sum(m["bed_void_fraction"] for m in packed) / len(packed)
        # slab: gradient against its own plateau (1 - eps) drho g
        eps_mf = sum(m["slab_void_fraction"] for m in packed) / len(packed)
        a2, b2 = fit_through_origin([m["U"] for m in packed], [m["slab_pressure_gradient"] for m in packed])
        umf_slab = crossing(a2, b2, (1 - eps_mf) * (RHO_P - RHO) * G)
        law = drag_law_umf(eps_mf)
        law_bed = drag_law_umf(eps_mf_bed)
        listed = ", ".join("%.0f" % (1e3 * m["U"]) for m in packed)
        print(f"\npacked levels: {listed} mm/s")
        print(f"slab:  eps_mf = {eps_mf:.4f}, U_mf = {1e3*umf_slab:.2f} mm/s; Koch-Hill's own U_mf at eps_mf "
              f"{1e3*law:.2f} mm/s ({100*(umf_slab/law-1):+.2f} %, target 5 %); Wen & Yu 21.7 mm/s "
              f"({100*(umf_slab/0.0217-1):+.1f} %)")
        print(f"whole bed: eps_mf = {eps_mf_bed:.4f}, U_mf = {1e3*umf_bed:.2f} mm/s; Koch-Hill's own at eps_mf "
              f"{1e3*law_bed:.2f} mm/s ({100*(umf_bed/law_bed-1):+.2f} %); Wen & Yu ({100*(umf_bed/0.0217-1):+.1f} %)")
    ut = terminal_velocity()
    ret = RHO * ut * D / MU
    n = (4.7 + 0.41 * ret**0.75) / (1 + 0.175 * ret**0.75)
    print(f"\nRichardson-Zaki: U_t = {ut:.4f} m/s (Koch-Hill, single grain), Re_t = {ret:.1f}, n = {n:.3f} (Rowe)")
    print("| U (mm/s) | eps bed | eps slab | eps R-Z = (U/U_t)^(1/n) | eps of the Koch-Hill balance |")
    print("|---|---|---|---|---|")
    for m in fluid:
        print(f"| {1e3*m['U']:.0f} | {m['bed_void_fraction']:.4f} | {m['slab_void_fraction']:.4f} | "
              f"{(m['U']/ut)**(1/n):.4f} | {balance_void_fraction(m['U']):.4f} |")
    print(f"\nlargest momentum balance error: {max(m['momentum_balance_error'] for m in levels):.1e}; "
          f"grains at the end: {levels[-1]['particles']:.0f}")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        us = [1e3 * m["U"] for m in levels]
        ax[0].plot(us, [m["pressure_drop"] for m in levels], "o-", label="vofdem, whole bed")
        ax[0].axhline(weight, color="k", ls="--", label="buoyant weight / area")
        ax[0].axvline(21.7, color="gray", ls=":", label="Wen & Yu $U_{mf}$")
        ax[0].set_xlabel("superficial velocity U (mm/s)")
        ax[0].set_ylabel(r"$\Delta p$ inlet - outlet (Pa)")
        ax[0].legend(fontsize=8)
        ax[1].plot(us, [m["normalised"] for m in levels], "o-", label="vofdem, slab inside the bed")
        if eps_mf is not None:
            import numpy as np
            uu = np.linspace(1, 50, 100) * 1e-3
            ax[1].plot(1e3 * uu, [drag_law_gradient(eps_mf, u) / ((1 - eps_mf) * (RHO_P - RHO) * G) for u in uu],
                       "--", label=f"Koch-Hill, uniform bed at $\\epsilon$ = {eps_mf:.3f}")
        ax[1].axhline(1, color="k", ls="--")
        ax[1].set_ylim(0, 1.5)
        ax[1].set_xlabel("superficial velocity U (mm/s)")
        ax[1].set_ylabel(r"$-\partial_z p^* / ((1-\epsilon)(\rho_p-\rho) g)$")
        ax[1].legend(fontsize=8)
        fig.suptitle("Fluidised bed of 4800 glass grains (2 mm), defluidisation branch")
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)
        print("wrote", a.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
