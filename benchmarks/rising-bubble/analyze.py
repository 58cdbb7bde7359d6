#!/usr/bin/env python3
"""Hysing et al. (2009) test case 1: key values of a run against the reference
(REFERENCE.md): maximum rise velocity and its time, minimum circularity and its time,
centre of mass at t = 3. usage: analyze.py statistics.csv [more.csv ...]
"""
import csv
import sys

REFERENCE = {"v_max": 0.2417, "t_v_max": 0.92, "c_min": 0.9013, "t_c_min": 1.90, "y_c3": 1.0813}


def key_values(path):
    rows = [r for r in csv.DictReader(open(path))]
    t = [float(r["time"]) for r in rows]
    v = [float(r["rise_velocity"]) for r in rows]
    c = [float(r["circularity"]) for r in rows]
    y = [float(r["bubble_center_y"]) for r in rows]
    iv = max(range(len(v)), key=lambda i: v[i])
    # The minimum of the circularity's dip (t <= 2.5, the reference's is at 1.90): at coarse
    # resolutions the measured value falls again late, when the contour counts the thin air
    # filaments shed by the bubble's skirt.
    ic = min((i for i in range(1, len(c)) if t[i] <= 2.5), key=lambda i: c[i])
    return rows, {"v_max": v[iv], "t_v_max": t[iv], "c_min": c[ic], "t_c_min": t[ic],
                  "y_c3": y[-1] if abs(t[-1] - 3) < 1e-9 else float("nan")}


def main():
    print("%-34s %7s %7s " % ("file", "cells", "wall_s") +
          " ".join("%16s" % k for k in REFERENCE))
    print("%-34s %7s %7s " % ("reference", "", "") +
          " ".join("%16.4f" % REFERENCE[k] for k in REFERENCE))
    for path in sys.argv[1:]:
        rows, values = key_values(path)
        print("%-34s %7s %7.0f " % (path[-34:], rows[-1]["cells"], float(rows[-1]["wall_time"])) +
              " ".join("%8.4f (%+5.1f%%)" % (values[k], 100 * (values[k] / REFERENCE[k] - 1))
                       for k in REFERENCE))


if __name__ == "__main__":
    main()
