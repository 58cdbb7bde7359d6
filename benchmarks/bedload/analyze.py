#!/usr/bin/env python3
"""The bedload table of prm/bedload.prm runs: for each output folder (bedload-<model>-<theta>),
the means over t in [T0, end] of shields_number and bedload_number, their standard error (from
the means of 8 equal blocks: the rate fluctuates with single grains), and the ratio of q* to
Meyer-Peter-Mueller (8 (theta - 0.047)^1.5) and Wong-Parker (3.97 (theta - 0.0495)^1.5) at
the measured theta. Usage: analyze.py [--from T0] DIR..."""
import csv
import math
import os
import sys


def mpm(theta):
    return 8 * max(theta - 0.047, 0) ** 1.5


def wong_parker(theta):
    return 3.97 * max(theta - 0.0495, 0) ** 1.5


def read(folder):
    with open(os.path.join(folder, "statistics.csv")) as f:
        rows = list(csv.DictReader(f))
    return rows


def block_mean(values, blocks=8):
    n = len(values) // blocks
    if n == 0:
        return sum(values) / len(values), float("nan")
    means = [sum(values[b * n:(b + 1) * n]) / n for b in range(blocks)]
    mean = sum(means) / blocks
    var = sum((m - mean) ** 2 for m in means) / (blocks - 1)
    return mean, math.sqrt(var / blocks)


def main(argv):
    t0 = 4.0
    if len(argv) > 1 and argv[0] == "--from":
        t0 = float(argv[1])
        argv = argv[2:]
    print("| lift model | theta (set) | theta (measured) | q* | ± | q (m^2/s) | q*/MPM | q*/Wong-Parker | t (s) | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for folder in argv:
        name = os.path.basename(folder.rstrip("/"))
        parts = name.split("-")
        model, theta_set = (parts[1], parts[2]) if len(parts) >= 3 else ("?", "?")
        if not os.path.exists(os.path.join(folder, "statistics.csv")):
            print(f"| {model} | {theta_set} | (no statistics.csv) |")
            continue
        rows = read(folder)
        late = [r for r in rows if float(r["time"]) >= t0]
        if not late:
            print(f"| {model} | {theta_set} | (ended before t = {t0}) |")
            continue
        theta, _ = block_mean([float(r["shields_number"]) for r in late])
        qstar, err = block_mean([float(r["bedload_number"]) for r in late])
        q, _ = block_mean([float(r["bedload_rate"]) for r in late])
        m, w = mpm(theta), wong_parker(theta)
        ratio_m = f"{qstar / m:.2f}" if m > 0 else "–"
        ratio_w = f"{qstar / w:.2f}" if w > 0 else "–"
        print(f"| {model} | {theta_set} | {theta:.4f} | {qstar:.4f} | {err:.4f} | {q:.3e} | "
              f"{ratio_m} | {ratio_w} | {float(rows[-1]['time']):.2f} | "
              f"{float(rows[-1]['wall_time']):.0f} |")


if __name__ == "__main__":
    main(sys.argv[1:])
