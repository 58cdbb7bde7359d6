#!/usr/bin/python3
"""The weir flow of a 2D run as the seed's Figs. 2-3: the velocity magnitude, velocity
vectors and the free surface (alpha_1 = 0.5) of one field output.

  /usr/bin/python3 benchmarks/weir-flow/plot.py OUTPUT_DIR IMAGE.png [--index N] [--vmax V]
Needs Debian's python3-matplotlib and python3-meshio. N: the output's number (default the
last); the picture shows the water (alpha_1 > 0.5) coloured, the air white.
"""
import argparse
import glob
import os
import re

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.tri as mtri
import meshio
import numpy as np


def pieces(directory, index):
    files = glob.glob(os.path.join(directory, "fields_*.*.vtu"))
    numbers = sorted({int(re.search(r"_(\d+)\.\d+\.vtu$", f).group(1)) for f in files})
    n = numbers[-1] if index is None else index
    return n, sorted(f for f in files if re.search(r"_%05d\.\d+\.vtu$" % n, f))


def time_of(directory, n):
    try:
        text = open(os.path.join(directory, "fields.pvd")).read()
        for t, name in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text):
            if "_%05d." % n in name:
                return float(t)
    except OSError:
        pass
    return None


def main():
    p = argparse.ArgumentParser()
    p.add_argument("directory")
    p.add_argument("image")
    p.add_argument("--index", type=int, default=None)
    p.add_argument("--vmax", type=float, default=1.5)
    p.add_argument("--xlim", type=float, nargs=2, default=(0.3, 1.69))
    args = p.parse_args()
    n, files = pieces(args.directory, args.index)
    xs, ys, us, vs, alphas, tris = [], [], [], [], [], []
    offset = 0
    for f in files:
        mesh = meshio.read(f)
        xs.append(mesh.points[:, 0])
        ys.append(mesh.points[:, 1])
        us.append(mesh.point_data["velocity"][:, 0])
        vs.append(mesh.point_data["velocity"][:, 1])
        alphas.append(mesh.point_data["phase_fraction"])
        for block in mesh.cells:
            for c in block.data:
                if len(c) == 4:
                    tris += [[offset + c[0], offset + c[1], offset + c[2]],
                             [offset + c[0], offset + c[2], offset + c[3]]]
        offset += len(mesh.points)
    x, y, u, v, alpha = (np.concatenate(a) for a in (xs, ys, us, vs, alphas))
    tri = mtri.Triangulation(x, y, tris)
    speed = np.hypot(u, v)
    water = np.where(alpha > 0.5, speed, np.nan)
    fig, ax = plt.subplots(figsize=(12, 3.4))
    tc = ax.tripcolor(tri, np.nan_to_num(water, nan=-1), shading="gouraud", cmap="viridis",
                      vmin=0, vmax=args.vmax)
    tc.cmap.set_under("white")
    ax.tricontour(tri, alpha, levels=[0.5], colors="k", linewidths=0.8)
    # vectors: one per box of a regular grid, at the centre of a water patch in it
    quads = np.array(tris).reshape(-1, 2, 3)[:, 0, :]
    cx, cy = x[quads].mean(axis=1), y[quads].mean(axis=1)
    cu, cv, ca = u[quads].mean(axis=1), v[quads].mean(axis=1), alpha[quads].mean(axis=1)
    nx, ny = 70, 12
    ix = np.floor((cx - args.xlim[0]) / (args.xlim[1] - args.xlim[0]) * nx).astype(int)
    iy = np.floor(cy / 0.2 * ny).astype(int)
    ok = (ca > 0.5) & (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
    _, first = np.unique(ix[ok] * ny + iy[ok], return_index=True)
    pick = np.flatnonzero(ok)[first]
    ax.quiver(cx[pick], cy[pick], cu[pick], cv[pick], color="w", scale=30, width=0.0015)
    R, xc = 0.095, 0.595
    ax.add_patch(plt.Polygon([[xc + R * np.cos(a), R * np.sin(a)]
                              for a in np.linspace(0, np.pi, 60)], color="0.5"))
    ax.set_aspect("equal")
    ax.set_xlim(*args.xlim)
    ax.set_ylim(0, 0.22)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    t = time_of(args.directory, n)
    ax.set_title("weir flow, |u| in the water" + ("" if t is None else ", t = %.2f s" % t))
    fig.colorbar(tc, ax=ax, label="|u| (m/s)", fraction=0.03, pad=0.01)
    fig.tight_layout()
    fig.savefig(args.image, dpi=130)
    print("wrote", args.image)


if __name__ == "__main__":
    main()
