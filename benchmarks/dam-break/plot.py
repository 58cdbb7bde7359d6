#!/usr/bin/env python3
"""Z(tau) of dam-break runs against Martin & Moyce (REFERENCE.md). usage:
plot.py out.png label=statistics.csv [label=statistics.csv ...]"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

from analyze import SERIES, load

fig, ax = plt.subplots(figsize=(6, 4))
for item in sys.argv[2:]:
    label, path = item.rsplit("=", 1)
    taus, zs, _ = load(path)
    ax.plot(taus, zs, label=label)
markers = {"a=1.125in": "o", "a=2.25in": "s"}
for name, points in SERIES.items():
    ax.plot([p[0] for p in points], [p[1] for p in points], markers[name], mfc="none",
            color="k", label="Martin & Moyce " + name)
ax.set_xlabel("tau = t sqrt(2g/a)")
ax.set_ylabel("Z = front / a")
ax.set_xlim(0, 3.7)
ax.set_ylim(1, 4.6)
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[1], dpi=120)
