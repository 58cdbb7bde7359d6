#!/usr/bin/python3
"""Pictures of the weir scour (prm/weir-scour.prm, prm/default.prm).

  plot.py flow  DIR IMAGE.png [--index N]   the mid-plane of the slice (y = 0): |u| in the
                                            water, the free surface, the grains near it
  plot.py scour IMAGE.png DIR[:label] ...   the seed's Fig. 4: the bed profiles h_b(x) at the
                [--time T] [--times t1,t2..] end (or at T) of each run and the reference bed;
                                            Fig. 5: the first run's profiles at --times and
                                            its scour_depth_max and eroded_volume against t

Reads fields_*.vtu, particles_*.vtu (meshio), bed_profile.csv and statistics.csv of the run
folders. --weir-x gives the weir's axis (0.595 m in prm/weir-scour.prm, 0.345 m in the
demo's shorter flume, prm/default.prm). Needs Debian's python3-matplotlib and python3-meshio.
"""
import argparse
import csv
import glob
import os
import re

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.tri as mtri
import numpy as np

WEIR_X, WEIR_R = 0.595, 0.095


def pieces(directory, stem, index):
    files = glob.glob(os.path.join(directory, stem + "_*.*.vtu"))
    numbers = sorted({int(re.search(r"_(\d+)\.\d+\.vtu$", f).group(1)) for f in files})
    if not numbers:
        raise SystemExit("plot.py: no %s_*.vtu in %s" % (stem, directory))
    n = numbers[-1] if index is None else index
    return n, sorted(f for f in files if re.search(r"_%05d\.\d+\.vtu$" % n, f))


def time_of(directory, stem, n):
    try:
        text = open(os.path.join(directory, stem + ".pvd")).read()
    except OSError:
        return None
    for t, name in re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text):
        if "_%05d." % n in name:
            return float(t)
    return None


def flow(args):
    import meshio
    n, files = pieces(args.directory, "fields", args.index)
    xs, zs, us, ws, alphas, tris = [], [], [], [], [], []
    offset = 0
    for f in files:
        mesh = meshio.read(f)
        p = mesh.points
        xs.append(p[:, 0])
        zs.append(p[:, 2])
        us.append(mesh.point_data["velocity"][:, 0])
        ws.append(mesh.point_data["velocity"][:, 2])
        alphas.append(mesh.point_data["phase_fraction"])
        on = np.abs(p[:, 1]) < 1e-9
        for block in mesh.cells:
            for c in block.data:
                face = [i for i in c if on[i]]
                if len(face) == 4:
                    # the face's corners in order around it (angle about its centre)
                    q = np.array(face)
                    cx, cz = p[q, 0].mean(), p[q, 2].mean()
                    q = q[np.argsort(np.arctan2(p[q, 2] - cz, p[q, 0] - cx))]
                    tris += [[offset + q[0], offset + q[1], offset + q[2]],
                             [offset + q[0], offset + q[2], offset + q[3]]]
        offset += len(p)
    x, z, u, w, alpha = (np.concatenate(a) for a in (xs, zs, us, ws, alphas))
    tri = mtri.Triangulation(x, z, tris)
    speed = np.hypot(u, w)
    # alpha_1 is a cell value in the output: its mean over the cells at each vertex gives a
    # continuous field whose 1/2 contour is the surface
    key = np.round(x * 1e6).astype(np.int64) * 10**9 + np.round(z * 1e6).astype(np.int64)
    _, where, count = np.unique(key, return_inverse=True, return_counts=True)
    alpha = (np.bincount(where, weights=alpha) / count)[where]
    fig, ax = plt.subplots(figsize=(12, 3.6))
    tc = ax.tripcolor(tri, speed, shading="gouraud", cmap="viridis", vmin=0, vmax=args.vmax)
    ax.tricontourf(tri, alpha, levels=[-1, 0.5], colors="white")
    ax.tricontour(tri, alpha, levels=[0.5], colors="k", linewidths=0.6)
    # the grains in the slice's middle half
    try:
        m, grain_files = pieces(args.directory, "particles", None)
        gx, gz = [], []
        for f in grain_files:
            try:
                g = meshio.read(f).points
            except (AttributeError, ValueError):
                continue  # a rank without grains writes an empty piece meshio can not read
            keep = np.abs(g[:, 1]) < 0.01
            gx.append(g[keep, 0])
            gz.append(g[keep, 2])
        ax.scatter(np.concatenate(gx), np.concatenate(gz), s=0.6, c="#d95f02", lw=0)
    except SystemExit:
        pass
    ax.add_patch(plt.Polygon([[args.weir_x + WEIR_R * np.cos(a), WEIR_R * np.sin(a)]
                              for a in np.linspace(0, np.pi, 60)], color="0.5"))
    ax.set_aspect("equal")
    ax.set_xlim(*(args.xlim or (args.weir_x - 0.2, args.weir_x + 0.7)))
    ax.set_ylim(0, 0.2)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    t = time_of(args.directory, "fields", n)
    ax.set_title("weir scour: |u| in the water at y = 0, grains (orange) with |y| < 10 mm"
                 + ("" if t is None else ", t = %.2f s" % t))
    fig.colorbar(tc, ax=ax, label="|u| (m/s)", fraction=0.03, pad=0.01)
    fig.tight_layout()
    fig.savefig(args.image, dpi=130)
    print("wrote", args.image)


def profiles(directory):
    """{time: (x, h)} of bed_profile.csv."""
    out = {}
    with open(os.path.join(directory, "bed_profile.csv")) as f:
        for row in csv.DictReader(f):
            t = round(float(row["time"]), 9)
            out.setdefault(t, ([], []))
            out[t][0].append(float(row["x"]))
            out[t][1].append(float(row["height"]))
    # a column without grains reads the domain's bottom (a pit's floor under the fixed
    # floor beside the pit): leave it out of the drawing
    bottom = min(min(h) for _, h in out.values())
    return {t: (np.array(x), np.where(np.abs(np.array(h) - bottom) < 1e-9, np.nan, h))
            for t, (x, h) in out.items()}


def nearest(times, t):
    return min(times, key=lambda s: abs(s - t))


def statistics(directory):
    with open(os.path.join(directory, "statistics.csv")) as f:
        rows = list(csv.DictReader(f))
    return rows


def scour(args):
    runs = []
    for spec in args.runs:
        d, _, label = spec.partition(":")
        runs.append((d, label or os.path.basename(os.path.normpath(d))))
    fig, axes = plt.subplots(1, 3, figsize=(15, 3.8), gridspec_kw={"width_ratios": [2, 2, 1.3]})
    xlim = args.xlim or (args.weir_x + 0.1, args.weir_x + 0.6)
    first = profiles(runs[0][0])
    reference = nearest(sorted(first), args.reference)
    ax = axes[0]
    ax.plot(*first[reference], "k-", lw=1.2, label="bed at t = %g s" % reference)
    styles = ["-.", "--", ":", "-"]
    for i, (d, label) in enumerate(runs):
        pr = profiles(d)
        t = nearest(sorted(pr), args.time if args.time is not None else max(pr))
        ax.plot(*pr[t], styles[i % 4], lw=1.2, label="%s, t = %g s" % (label, t))
    ax.set_title("bed profiles (seed Fig. 4)")
    ax2 = axes[1]
    times = sorted(first)
    wanted = [float(s) for s in args.times.split(",")] if args.times else \
        [times[int(round(k * (len(times) - 1) / 4))] for k in range(5)]
    for k, t in enumerate(wanted):
        tt = nearest(times, t)
        ax2.plot(*first[tt], lw=1.0, color=plt.cm.viridis(k / max(1, len(wanted) - 1)),
                 label="t = %g s" % tt)
    ax2.set_title("%s: the profile in time (seed Fig. 5)" % runs[0][1])
    for a in axes[:2]:
        a.set_xlim(*xlim)
        a.set_xlabel("x (m)")
        a.set_ylabel("h_b (m)")
        a.legend(fontsize=7)
        a.axvline(args.weir_x + WEIR_R, color="0.6", lw=0.6)
    ax3 = axes[2]
    for i, (d, label) in enumerate(runs):
        rows = [r for r in statistics(d) if r.get("scour_depth_max", "") not in ("", "nan")]
        t = [float(r["time"]) for r in rows]
        ax3.plot(t, [1e3 * float(r["scour_depth_max"]) for r in rows], styles[i % 4],
                 label=label)
    ax3.set_xlabel("t (s)")
    ax3.set_ylabel("scour_depth_max (mm)")
    ax3.set_title("largest depth")
    ax3.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(args.image, dpi=130)
    print("wrote", args.image)


def main():
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="what", required=True)
    f = sub.add_parser("flow")
    f.add_argument("directory")
    f.add_argument("image")
    f.add_argument("--index", type=int, default=None)
    f.add_argument("--vmax", type=float, default=1.5)
    f.add_argument("--xlim", type=float, nargs=2, default=None)
    s = sub.add_parser("scour")
    s.add_argument("image")
    s.add_argument("runs", nargs="+")
    s.add_argument("--time", type=float, default=None)
    s.add_argument("--times", default=None)
    s.add_argument("--reference", type=float, default=0.0)
    s.add_argument("--xlim", type=float, nargs=2, default=None)
    for a in (f, s):
        a.add_argument("--weir-x", type=float, default=WEIR_X,
                       help="x of the weir's axis (m; prm/default.prm: 0.345)")
    args = p.parse_args()
    flow(args) if args.what == "flow" else scour(args)


if __name__ == "__main__":
    main()
