#!/usr/bin/python3
"""Time averages of prm/weir-flow.prm's columns over the last seconds of a run.

  python3 benchmarks/weir-flow/analyze.py OUTPUT_DIR [--from T0] [--to T1]
Prints the levels (upstream at x = 0.25 m, at the crest, x = 1.0 and 1.6 m), the discharges,
and per jet station (x of the `jet` postprocessor) the mean and the standard deviation of the
largest water velocity and of its height; and the run's wall time per simulated second.
"""
import argparse
import csv
import math
import os


def main():
    p = argparse.ArgumentParser()
    p.add_argument("directory")
    p.add_argument("--from", dest="t0", type=float, default=None)
    p.add_argument("--to", dest="t1", type=float, default=None)
    p.add_argument("--stations", type=float, nargs="+",
                   default=[0.75, 0.85, 0.95, 1.1, 1.3, 1.5],
                   help="x of the jet stations (prm/weir-flow.prm's by default)")
    a = p.parse_args()
    rows = list(csv.DictReader(open(os.path.join(a.directory, "statistics.csv"))))
    t_end = float(rows[-1]["time"])
    t0 = a.t0 if a.t0 is not None else max(0.0, t_end - 4.0)
    t1 = a.t1 if a.t1 is not None else t_end
    window = [r for r in rows if t0 <= float(r["time"]) <= t1]

    def stat(column):
        v = [float(r[column]) for r in window]
        m = sum(v) / len(v)
        return m, math.sqrt(sum((x - m) ** 2 for x in v) / len(v))

    print("window t = %.2f - %.2f s, %d rows" % (t0, t1, len(window)))
    for i, label in enumerate(["upstream x = 0.25 m", "crest x = 0.595 m", "x = 1.0 m",
                               "x = 1.6 m"], 1):
        c = "surface_elevation_%d" % i
        if c in rows[0]:
            print("level %-20s %.4f m  (sd %.4f)" % (label, *stat(c)))
    for c in ("flow_rate_inlet", "flow_rate_outlet"):
        if c in rows[0]:
            print("%-26s %.5f m^2/s" % (c, stat(c)[0]))
    xs = a.stations
    print("| x (m) | x - 0.69 m | u_max (m/s) | sd | height of u_max (mm) | sd |")
    print("|---|---|---|---|---|---|")
    i = 1
    while "jet_velocity_max_%d" % i in rows[0]:
        u, su = stat("jet_velocity_max_%d" % i)
        h, sh = stat("jet_height_%d" % i)
        x = xs[i - 1] if xs and i <= len(xs) else float("nan")
        print("| %.3f | %.3f | %.3f | %.3f | %.1f | %.1f |" % (x, x - 0.69, u, su, 1e3 * h,
                                                           1e3 * sh))
        i += 1
    w = [(float(r["time"]), float(r["wall_time"])) for r in rows]
    print("wall time %.0f s for %.2f s simulated: %.0f s per simulated second"
          % (w[-1][1], w[-1][0], w[-1][1] / w[-1][0]))
    if "eddy_viscosity_max" in rows[0]:
        print("nu_t max %.3g m^2/s, at the surface %.3g m^2/s (means over the window)"
              % (stat("eddy_viscosity_max")[0], stat("eddy_viscosity_surface_max")[0]))


if __name__ == "__main__":
    main()
