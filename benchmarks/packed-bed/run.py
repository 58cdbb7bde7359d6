#!/usr/bin/env python3
"""Packed bed: pressure gradient against the drag law at the measured void fraction, and Ergun.

Runs prm/bed-column.prm (bed generation, once) and prm/packed-bed.prm at the superficial
velocities U (mm/s), then prints a table of slab_pressure_gradient (the mean of -dp*/dz in the
`Measurement slab` inside the bed) against the Koch-Hill force balance of a uniform bed at
slab_void_fraction (model type II: -dp*/dz = n gamma U / eps^2 with n = (1 - eps) / V_p), and
the deviation from Ergun. The whole-bed drop (pressure_drop, inlet - outlet) is reported too.

Usage (from the project root, Release build in build/):
  benchmarks/packed-bed/run.py [--velocities 1,5,10,20] [--ranks 1] [--vofdem build/vofdem]
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import time

RHO, MU, D, RHO_P, G = 998.2, 1e-3, 2e-3, 2500.0, 9.81


def koch_hill_gamma(eps, slip, d=D, rho=RHO, mu=MU):
    """gamma (kg/s) of include/vofdem/coupling/drag_laws.h, Koch-Hill (eq. 7 of the seed)."""
    eps = min(max(eps, 0.4), 1.0)
    phi = 1 - eps
    if phi < 0.4:
        f0 = (1 + 3 * math.sqrt(phi / 2) + 135 / 64 * phi * math.log(phi) + 16.14 * phi) / (
            1 + 0.681 * phi - 8.48 * phi**2 + 8.16 * phi**3) if phi > 0 else 1.0
    else:
        f0 = 10 * phi / eps**3
    f3 = 0.0673 + 0.212 * phi + 0.0232 / eps**5
    re = eps * rho * slip * d / mu
    return 3 * math.pi * mu * d * eps**2 * (f0 + 0.5 * f3 * re)


def drag_law_gradient(eps, u):
    """-dp*/dz (Pa/m) of a uniform bed at void fraction eps and superficial velocity u."""
    vp = math.pi * D**3 / 6
    n = (1 - eps) / vp
    return n * koch_hill_gamma(eps, u / eps) * u / eps**2


def ergun_gradient(eps, u):
    return 150 * MU * (1 - eps)**2 * u / (eps**3 * D**2) + 1.75 * RHO * (1 - eps) * u**2 / (eps**3 * D)


def last_row(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows[-1]


def run(cmd, log):
    with open(log, "w") as out:
        subprocess.run(cmd, stdout=out, stderr=subprocess.STDOUT, check=True,
                       env=dict(os.environ, DEAL_II_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1",
                                OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1"))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("--velocities", default="1,5,10,20", help="superficial velocities, mm/s")
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--vofdem", default="build/vofdem")
    parser.add_argument("--out", default="output/packed-bed-study")
    args = parser.parse_args()
    launcher = ["mpirun", "-np", str(args.ranks)] if args.ranks > 1 else []
    os.makedirs(args.out, exist_ok=True)
    if not os.path.exists("output/bed-column/bed.data"):
        print("bed generation: prm/bed-column.prm", flush=True)
        run(launcher + [args.vofdem, "prm/bed-column.prm"], os.path.join(args.out, "bed-column.log"))
    rows = []
    for text in args.velocities.split(","):
        u = float(text) * 1e-3
        name = f"U{text}mm-np{args.ranks}"
        prm = os.path.join(args.out, name + ".prm")
        with open(prm, "w") as f:
            f.write(f"""include prm/packed-bed.prm
subsection Boundary conditions
  subsection zmin
    subsection Fluid velocity
      set Function expression = 0; 0; {u} * min(t / 0.05, 1)
    end
  end
  subsection zmax
    subsection Fluid velocity
      set Function expression = 0; 0; {u} * min(t / 0.05, 1)
    end
  end
end
subsection Output
  set Directory = {args.out}/{name}
  set Overwrite = true
  set Format = none
end
""")
        start = time.time()
        run(launcher + [args.vofdem, prm], os.path.join(args.out, name + ".log"))
        r = last_row(os.path.join(args.out, name, "statistics.csv"))
        eps_slab = float(r["slab_void_fraction"])
        eps_bed = float(r["bed_void_fraction"])
        height = float(r["bed_height"])
        sim = float(r["slab_pressure_gradient"])
        law = drag_law_gradient(eps_slab, u)
        erg = ergun_gradient(eps_slab, u)
        whole = float(r["pressure_drop"])
        whole_law = drag_law_gradient(eps_bed, u) * height
        rows.append((text, eps_slab, sim, law, sim / law - 1, erg, sim / erg - 1, eps_bed, height, whole,
                     whole_law, whole / whole_law - 1, float(r["momentum_balance_error"]),
                     float(r["wall_time"]), time.time() - start))
    print()
    print("| U (mm/s) | eps slab | -dp/dz sim (Pa/m) | Koch-Hill at eps (Pa/m) | error | Ergun (Pa/m) | sim vs Ergun "
          "| eps bed | bed height (m) | dP bed sim (Pa) | dP bed law (Pa) | error | momentum balance | wall time (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for t in rows:
        print(f"| {t[0]} | {t[1]:.4f} | {t[2]:.2f} | {t[3]:.2f} | {100*t[4]:+.2f} % | {t[5]:.2f} | {100*t[6]:+.1f} % "
              f"| {t[7]:.4f} | {t[8]:.4f} | {t[9]:.3f} | {t[10]:.3f} | {100*t[11]:+.1f} % | {t[12]:.1e} | {t[13]:.1f} |")
    worst = max(abs(t[4]) for t in rows)
    print(f"\nlargest |error| of the slab gradient against the drag law: {100*worst:.2f} % (target 3 %)")
    return 0 if worst <= 0.03 else 1


if __name__ == "__main__":
    sys.exit(main())
