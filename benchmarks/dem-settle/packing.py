#!/usr/bin/python3
"""Packing fraction of a settled bed from the last particle output of a run.

Counts the grains whose centres lie in a core box away from the walls and the bed surface
(by default x, y within 5 d of the box centre line and z from 2 d to 0.8 of the bed
height) and divides their volume by the box volume.

Usage: benchmarks/dem-settle/packing.py OUTPUT_DIR [--width 0.04]
Needs Debian's python3-meshio.
"""
import argparse
import glob
import math
import re

import meshio


def main():
    p = argparse.ArgumentParser()
    p.add_argument("directory")
    p.add_argument("--width", type=float, default=0.04)
    args = p.parse_args()
    files = glob.glob(args.directory + "/particles_*.*.vtu")
    last = max(int(re.search(r"_(\d+)\.\d+\.vtu$", f).group(1)) for f in files)
    points, diameters = [], []
    for f in files:
        if int(re.search(r"_(\d+)\.\d+\.vtu$", f).group(1)) != last:
            continue
        m = meshio.read(f)
        points += list(m.points)
        diameters += list(m.point_data["diameter"])
    d = max(diameters)
    top = sorted(q[2] for q in points)[int(0.99 * len(points))]  # robust bed height
    lo_z, hi_z = 2 * d, 0.8 * top
    half = args.width / 2 - 5 * d
    c = args.width / 2
    inside = [(q, dd) for q, dd in zip(points, diameters)
              if abs(q[0] - c) < half and abs(q[1] - c) < half and lo_z < q[2] < hi_z]
    volume = (2 * half) ** 2 * (hi_z - lo_z)
    solid = sum(math.pi * dd ** 3 / 6 for _, dd in inside)
    print("grains %d, bed height %.4f m, core box %.4f x %.4f x %.4f m, %d grains in it, "
          "packing fraction %.3f" % (len(points), top, 2 * half, 2 * half, hi_z - lo_z,
                                     len(inside), solid / volume))


if __name__ == "__main__":
    main()
