#!/usr/bin/python3
"""Plot the last output of a 2D run: cells coloured by a cell field, particles as dots.

Usage: scripts/plot-2d.py OUTPUT_DIR IMAGE.png [--color subdomain|level]
Needs Debian's python3-matplotlib and python3-meshio (scripts/install-dependencies.sh).
"""
import argparse
import glob
import os
import re

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PolyCollection
import meshio


def last_pieces(directory, name):
    files = glob.glob(os.path.join(directory, name + "_*.*.vtu"))
    if not files:
        return []
    index = max(int(re.search(r"_(\d+)\.\d+\.vtu$", f).group(1)) for f in files)
    return sorted(f for f in files if re.search(r"_%05d\.\d+\.vtu$" % index, f))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("directory")
    p.add_argument("image")
    p.add_argument("--color", default="subdomain")
    args = p.parse_args()

    fig, ax = plt.subplots(figsize=(6, 6))
    polygons, values = [], []
    for piece in last_pieces(args.directory, "fields"):
        mesh = meshio.read(piece)
        field = mesh.point_data.get(args.color)
        for block in mesh.cells:
            if block.type != "quad":
                continue
            for cell in block.data:
                polygons.append(mesh.points[cell, :2])  # VTK order: counter-clockwise
                values.append(field[cell[0]] if field is not None else 0)
    collection = PolyCollection(polygons, array=values, cmap="Pastel1", edgecolors="0.35",
                                linewidths=0.3)
    ax.add_collection(collection)
    for piece in last_pieces(args.directory, "particles"):
        particles = meshio.read(piece)
        ax.plot(particles.points[:, 0], particles.points[:, 1], "k.", markersize=3)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.tight_layout()
    fig.savefig(args.image, dpi=110)
    print("wrote", args.image)


if __name__ == "__main__":
    main()
