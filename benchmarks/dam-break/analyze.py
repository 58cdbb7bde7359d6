#!/usr/bin/env python3
"""Martin & Moyce dam break: RMS of Z = x_front / a against the experiment, as is and with
the simulation shifted by the gate's release time (Z_sim(tau_i - 0.175)), for tau <= 3.

usage: analyze.py [--reference finest.csv] statistics.csv [more.csv ...]
(prints one line per file; with --reference also the largest |Z - Z_ref| for tau <= 3,
Z_ref interpolated linearly in time: how far a run's front is from the finest run's)
"""
import csv
import math
import sys

A = 0.05715
G = 9.81
SHIFT = 0.175
# REFERENCE.md: the two series of Martin & Moyce (1952), n^2 = 2, points with tau <= 3 used.
SERIES = {
    "a=1.125in": [(0.849, 1.245), (1.212, 1.443), (1.602, 1.884), (2.283, 2.689),
                  (2.950, 3.728), (3.598, 4.528)],
    "a=2.25in": [(0.832, 1.217), (1.219, 1.474), (1.997, 2.292), (2.547, 2.995),
                 (3.345, 4.134)],
}


def load(path):
    taus, zs, rows = [], [], []
    with open(path) as f:
        for r in csv.DictReader(f):
            rows.append(r)
            taus.append(float(r["time"]) * math.sqrt(2 * G / A))
            zs.append(float(r["front_position"]) / A)
    return taus, zs, rows


def interpolate(taus, zs, tau):
    if tau <= taus[0]:
        return zs[0]
    for i in range(1, len(taus)):
        if taus[i] >= tau:
            w = (tau - taus[i - 1]) / (taus[i] - taus[i - 1])
            return (1 - w) * zs[i - 1] + w * zs[i]
    return float("nan")


def rms(taus, zs, points, shift):
    errors = [interpolate(taus, zs, t - shift) - z for t, z in points if t <= 3.0]
    return math.sqrt(sum(e * e for e in errors) / len(errors))


def max_difference(taus, zs, reference):
    """Largest |Z - Z_ref| over the run's rows with tau <= 3 (Z_ref interpolated)."""
    ref_taus, ref_zs = reference
    return max(abs(z - interpolate(ref_taus, ref_zs, t))
               for t, z in zip(taus, zs) if ref_taus[0] <= t <= 3.0)


def main():
    args = sys.argv[1:]
    reference = None
    if args and args[0] == "--reference":
        ref_taus, ref_zs, _ = load(args[1])
        reference = (ref_taus, ref_zs)
        args = args[2:]
    print("%-40s %8s %8s %10s %10s %10s %10s %12s%s" % (
        "file", "cells", "wall_s", "rms_1.125", "rms_2.25", "shift_1.125", "shift_2.25",
        "volume_drift", "  max|Z-Z_ref|" if reference else ""))
    for path in args:
        taus, zs, rows = load(path)
        # The water in the tank itself (nothing may leave it: the top is far above the
        # surge), not water_volume_error, which accounts for boundary fluxes.
        v0 = float(rows[0]["water_volume"])
        drift = max(abs(float(r["water_volume"]) - v0) / v0 for r in rows)
        values = [rms(taus, zs, SERIES[s], shift) for shift in (0, SHIFT) for s in SERIES]
        extra = " %13.4f" % max_difference(taus, zs, reference) if reference else ""
        print("%-40s %8s %8.1f %10.4f %10.4f %10.4f %10.4f %12.2e%s" % (
            path[-40:], rows[-1]["cells"], float(rows[-1]["wall_time"]), values[0], values[1],
            values[2], values[3], drift, extra))


if __name__ == "__main__":
    main()
