#!/usr/bin/python3
"""Packing fraction of a settled bed from the last particle output of a run.

Counts the grains whose centres lie in a core box away from the walls and the bed surface
(by default x, y within 5 d of the box centre line and z from 2 d to 0.8 of the bed
height) and divides their volume by the box volume. Counting whole grains by their centres
has a statistical error of about +-0.02 in a box of 800 grains (a grain is in or out), so
the script also gives the solid fraction of the same box from a voxel grid (d/20 voxels,
each inside or outside the union of the spheres), which counts only the parts of the grains
inside the box: its error is that of the voxel grid, below 1e-3.

Usage: benchmarks/dem-settle/packing.py OUTPUT_DIR [--width 0.04]
Needs Debian's python3-meshio.
"""
import argparse
import glob
import math
import re

import meshio
import numpy as np


def voxel_fraction(points, diameters, lo, hi, h):
    """Solid fraction of the box [lo, hi] on a grid of spacing h (voxel centres)."""
    axes = [np.arange(lo[e] + h / 2, hi[e], h) for e in range(3)]
    solid = np.zeros([len(a) for a in axes], dtype=bool)
    for q, dd in zip(points, diameters):
        r = dd / 2
        idx = []
        for e in range(3):
            i0 = np.searchsorted(axes[e], q[e] - r)
            i1 = np.searchsorted(axes[e], q[e] + r)
            idx.append((i0, i1))
        if any(i0 >= i1 for i0, i1 in idx):
            continue
        x = axes[0][idx[0][0]:idx[0][1]] - q[0]
        y = axes[1][idx[1][0]:idx[1][1]] - q[1]
        z = axes[2][idx[2][0]:idx[2][1]] - q[2]
        inside = (x[:, None, None] ** 2 + y[None, :, None] ** 2 + z[None, None, :] ** 2) < r * r
        solid[idx[0][0]:idx[0][1], idx[1][0]:idx[1][1], idx[2][0]:idx[2][1]] |= inside
    return solid.mean()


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
    fraction = voxel_fraction(points, diameters, (c - half, c - half, lo_z),
                              (c + half, c + half, hi_z), d / 20)
    print("solid fraction of the core box (voxels of d/20): %.4f" % fraction)


if __name__ == "__main__":
    main()
