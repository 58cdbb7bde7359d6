#!/usr/bin/env python3
"""Rise velocity and circularity of rising-bubble runs against the key values of Hysing et al.
(2009) test case 1 (REFERENCE.md). usage: plot.py out.png label=statistics.csv [...]"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, (ax_v, ax_c) = plt.subplots(1, 2, figsize=(9, 3.6))
for item in sys.argv[2:]:
    label, path = item.rsplit("=", 1)
    rows = list(csv.DictReader(open(path)))
    t = [float(r["time"]) for r in rows]
    ax_v.plot(t, [float(r["rise_velocity"]) for r in rows], label=label)
    ax_c.plot(t[1:], [float(r["circularity"]) for r in rows[1:]], label=label)
ax_v.plot([0.92], [0.2417], "k*", ms=10, label="reference maximum (0.92, 0.2417)")
ax_c.plot([1.90], [0.9013], "k*", ms=10, label="reference minimum (1.90, 0.9013)")
for ax, name in ((ax_v, "rise velocity"), (ax_c, "circularity")):
    ax.set_xlabel("t")
    ax.set_ylabel(name)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[1], dpi=120)
