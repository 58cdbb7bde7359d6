#!/usr/bin/env python3
"""The critical Shields number of each run of prm/incipient-motion.prm: theta_cr is the
shields_number of the first row where moving_fraction (the surface grains of the middle of
the bed that moved more than a diameter since the rise began) reaches the onset fraction
(default 0.1; also printed for 0.05 and 0.2), with the run time.
Usage: analyze.py OUTPUT_FOLDER [OUTPUT_FOLDER ...]"""
import csv
import os
import sys

FRACTIONS = (0.05, 0.1, 0.2)


def onset(rows, fraction):
    for r in rows:
        if float(r["moving_fraction"]) >= fraction:
            return float(r["shields_number"]), float(r["time"])
    return None, None


def main():
    print("| lift model | theta_cr (5 %) | theta_cr (10 %) | theta_cr (20 %) | t at 10 % (s) | "
          "final theta | final moving fraction | wall time (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for folder in sys.argv[1:]:
        rows = list(csv.DictReader(open(os.path.join(folder, "statistics.csv"))))
        name = os.path.basename(folder.rstrip("/")).replace("incipient-motion-", "")
        cells = []
        for f in FRACTIONS:
            theta, t = onset(rows, f)
            cells.append("%.4f" % theta if theta is not None else "> %.3f" % float(rows[-1]["shields_number"]))
            if f == 0.1:
                t10 = "%.2f" % t if t is not None else "-"
        last = rows[-1]
        print("| %s | %s | %s | %s | %s | %.4f | %.3f | %.0f |" % (
            name, cells[0], cells[1], cells[2], t10, float(last["shields_number"]),
            float(last["moving_fraction"]), float(last["wall_time"])))


if __name__ == "__main__":
    main()
