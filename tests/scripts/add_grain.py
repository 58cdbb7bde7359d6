#!/usr/bin/env python3
"""Append one grain to a bed file that a settle stage wrote (LIGGGHTS data format).

Usage: add_grain.py IN OUT --position x,y,z --diameter d [--velocity vx,vy,vz]
The new grain gets the next id, the density of the first grain, and the given velocity
(zero rotation); the header's atom count and the box's z range are updated.
"""
import argparse
import os


def main():
    p = argparse.ArgumentParser()
    p.add_argument("input")
    p.add_argument("output")
    p.add_argument("--position", required=True)
    p.add_argument("--diameter", type=float, required=True)
    p.add_argument("--velocity", default="0,0,0")
    a = p.parse_args()
    x = [float(v) for v in a.position.split(",")]
    v = [float(c) for c in a.velocity.split(",")]
    lines = open(a.input).read().split("\n")
    atoms = lines.index(next(l for l in lines if l.startswith("Atoms")))
    velocities = lines.index(next(l for l in lines if l.startswith("Velocities")))
    atom_rows = [l for l in lines[atoms + 1:velocities] if l.strip()]
    n = len(atom_rows)
    density = atom_rows[0].split()[3]
    # the last non-blank row of each section
    last_atom = max(i for i in range(atoms + 1, velocities) if lines[i].strip())
    last_velocity = max(i for i in range(velocities + 1, len(lines)) if lines[i].strip())
    out = []
    for i, line in enumerate(lines):
        if line.strip().endswith("atoms"):
            line = "%d atoms" % (n + 1)
        elif line.strip().endswith("zlo zhi"):
            lo, hi = (float(t) for t in line.split()[:2])
            line = "%.17g %.17g zlo zhi" % (min(lo, x[2] - a.diameter / 2),
                                            max(hi, x[2] + a.diameter / 2))
        out.append(line)
        if i == last_atom:
            out.append("%d 1 %.17g %s %.17g %.17g %.17g" % (n + 1, a.diameter, density, *x))
        elif i == last_velocity:
            out.append("%d %.17g %.17g %.17g 0 0 0" % (n + 1, *v))
    os.makedirs(os.path.dirname(os.path.abspath(a.output)), exist_ok=True)
    open(a.output, "w").write("\n".join(out))


if __name__ == "__main__":
    main()
