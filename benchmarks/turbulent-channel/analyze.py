#!/usr/bin/env python3
"""The table of benchmarks/turbulent-channel/run.sh: per mesh the first cell's y+, the wall
time, C_f against the DNS of Moser, Kim & Mansour (1999) and U+ at y+ = 5, 10, 30, 100, 300
and at the centre (the DNS values of REFERENCE.md)."""
import csv
import os
import sys

DNS_CF = 6.50e-3
DNS_U = {5: 4.82, 10: 8.44, 30: 13.49, 100: 16.53, 300: 19.75}
DNS_UC = 20.133
RE_TAU = 395.0

out = sys.argv[1]
print("| cells | y1+ | wall time (s) | C_f | vs DNS | " +
      " | ".join("U+(%d)" % y for y in DNS_U) + " | U_c+ |")
print("|---" * (6 + len(DNS_U)) + "|")
for item in sys.argv[2:]:
    n, r = item.split(":")
    n, r = int(n), float(r)
    y1 = (r - 1) / (r ** n - 1) if r > 1 else 1.0 / n
    rows = list(csv.DictReader(open(os.path.join(out, "n%d" % n, "statistics.csv"))))
    last = rows[-1]
    cf = float(last["friction_coefficient"])
    profile = list(csv.DictReader(open(os.path.join(out, "n%d" % n, "velocity_profile.csv"))))
    t = max(float(p["time"]) for p in profile)
    profile = [p for p in profile if float(p["time"]) == t]
    # the profile's points are y+ = 0, 1, ..., 395 (u_tau = 1)
    cells = []
    for yp, ref in DNS_U.items():
        u = float(profile[yp]["u_x"])
        cells.append("%.2f (%+.1f %%)" % (u, 100 * (u - ref) / ref))
    uc = float(profile[-1]["u_x"])
    print("| %d | %.2f | %.2f | %.4e | %+.1f %% | %s | %.2f (%+.1f %%) |"
          % (n, y1 * RE_TAU, float(last["wall_time"]), cf, 100 * (cf - DNS_CF) / DNS_CF,
             " | ".join(cells), uc, 100 * (uc - DNS_UC) / DNS_UC))
