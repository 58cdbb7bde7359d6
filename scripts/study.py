#!/usr/bin/env python3
"""Refinement (or any parameter) study of a vofdem scene.

Runs one scene over a list of settings, collects chosen statistics.csv columns (at the end, at
a time, or as a mean over a time window) and prints and writes a convergence table: the value,
its difference to the finest run, the observed order and the Richardson estimate where they
apply, the wall time, the cells and the grains of each run; and draws each metric against the
wall time.

Settings are prm entries written `Subsection/Subsection/Entry=value`. Either one entry takes a
list of values (coarse to fine):

  scripts/study.py prm/dfg-2d-1.prm --vary "Mesh/Initial global refinement" --values 1 2 3 \\
      --levels --columns drag_coefficient,lift_coefficient

or each run is a list of settings (`label:entry=value;entry=value`), e.g. two entries refined
together:

  scripts/study.py prm/weir-scour.prm --ranks 2 \\
      --run "L3:Adaptivity/Maximum level=3;DEM/Time step=2e-5" \\
      --run "L4:Adaptivity/Maximum level=4;DEM/Time step=1e-5" ... --ratio 2 \\
      --columns scour_depth_max,eroded_volume --at 30

Orders: with `--levels` the values are refinement levels (h halves per level); with `--sizes`
they are sizes (a time step, a cell size: the ratio of successive values); with `--ratio R`
every run is R times finer than the one before. The observed order of three successive runs
with a constant ratio r is p = ln(|f1 - f2| / |f2 - f3|) / ln r; the Richardson estimate of the
finest three is f3 + (f3 - f2) / (r^p - 1) (with `--order P`, the formal order P instead of
the observed one). Neither applies when the differences do not shrink (printed as "-").

The runs go to DIR/<label> (DIR: `--out`, default output/study-<scene>), each with the scene
it ran (DIR/<label>.prm, which includes the scene and sets the entries and the output
directory); `--reuse` keeps a run whose folder already has a statistics.csv that reached the
scene's end. The table goes to DIR/study.md and DIR/study.csv, the plot to DIR/study.png.
Run from the directory the scene's own paths are relative to (the project root for prm/).
"""
import argparse
import csv
import math
import os
import shutil
import subprocess
import sys
import time


def parse_setting(text):
    if "=" not in text:
        sys.exit(f"study.py: the setting '{text}' is not `Subsection/Entry=value`")
    path, value = text.split("=", 1)
    parts = [p.strip() for p in path.split("/") if p.strip()]
    if not parts:
        sys.exit(f"study.py: the setting '{text}' names no entry")
    return parts, value.strip()


def override_lines(settings):
    """prm lines setting each (path, value); the last part of path is the entry."""
    lines = []
    for parts, value in settings:
        depth = 0
        for sub in parts[:-1]:
            lines.append("  " * depth + "subsection " + sub)
            depth += 1
        lines.append("  " * depth + f"set {parts[-1]} = {value}")
        for d in reversed(range(depth)):
            lines.append("  " * d + "end")
    return lines


def mpi_prefix(ranks):
    if ranks <= 1:
        return []
    os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return ["mpirun", "-np", str(ranks)]


def read_rows(folder):
    path = os.path.join(folder, "statistics.csv")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(f))


def value_at(rows, column, args):
    """The column at the end, at --at (linear between the rows around it) or its mean over
    --mean FROM:TO."""
    if column not in rows[0]:
        sys.exit(f"study.py: statistics.csv has no column '{column}' (it has: "
                 + ", ".join(rows[0].keys()) + ")")
    t = [float(r["time"]) for r in rows]
    v = [float(r[column]) for r in rows]
    if args.mean:
        lo, hi = args.mean
        sel = [x for s, x in zip(t, v) if lo <= s <= hi]
        if not sel:
            sys.exit(f"study.py: no rows in --mean {lo}:{hi} (the run ends at t = {t[-1]})")
        return sum(sel) / len(sel)
    if args.at is None:
        return v[-1]
    if args.at > t[-1] * (1 + 1e-12) or args.at < t[0]:
        sys.exit(f"study.py: --at {args.at} is outside the run's times {t[0]}-{t[-1]}")
    for k in range(1, len(t)):
        if t[k] >= args.at:
            w = (args.at - t[k - 1]) / (t[k] - t[k - 1]) if t[k] > t[k - 1] else 1.0
            return v[k - 1] + w * (v[k] - v[k - 1])
    return v[-1]


def ratios(args, runs):
    """The refinement ratio from each run to the next (None: no orders)."""
    n = len(runs)
    if args.ratio:
        return [args.ratio] * (n - 1)
    if args.levels or args.sizes:
        try:
            x = [float(r["values"][0]) for r in runs]
        except (TypeError, ValueError):
            sys.exit("study.py: --levels and --sizes need numeric --values")
        if args.levels:
            return [2.0 ** (x[k + 1] - x[k]) for k in range(n - 1)]
        return [x[k] / x[k + 1] for k in range(n - 1)]
    return None


def observed_order(f, r):
    """Order of three values f with the constant ratio r, or None."""
    d1, d2 = f[0] - f[1], f[1] - f[2]
    if r is None or r <= 1 or d2 == 0 or d1 == 0 or d1 * d2 < 0 or abs(d2) >= abs(d1):
        return None
    return math.log(abs(d1) / abs(d2)) / math.log(r)


def fmt(x, digits=6):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.{digits}g}"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                epilog="See the module text (head -40 scripts/study.py) and "
                                       "doc/user-guide.md, 'Refinement studies'.",
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scene")
    p.add_argument("--vary", help="Subsection/Entry that takes --values")
    p.add_argument("--values", nargs="+", help="the values of --vary, coarse to fine")
    p.add_argument("--run", action="append", default=[],
                   help="label:Subsection/Entry=value;... (one run; repeat, coarse to fine)")
    p.add_argument("--set", action="append", default=[],
                   help="Subsection/Entry=value for every run (repeatable)")
    p.add_argument("--columns", required=True, help="statistics.csv columns, comma separated")
    p.add_argument("--at", type=float, help="take the columns at this time (default: the end)")
    p.add_argument("--mean", help="FROM:TO: the columns' mean over this time window")
    p.add_argument("--reference", action="append", default=[],
                   help="column=value: also print the error to a reference value")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--levels", action="store_true", help="--values are refinement levels")
    g.add_argument("--sizes", action="store_true", help="--values are sizes (dt, h)")
    g.add_argument("--ratio", type=float, help="each run is RATIO times finer than the last")
    p.add_argument("--order", type=float, help="the formal order for the Richardson estimate")
    p.add_argument("--ranks", type=int, default=1)
    p.add_argument("--vofdem", default="build/vofdem")
    p.add_argument("--out", help="output folder (default output/study-<scene>)")
    p.add_argument("--reuse", action="store_true", help="keep finished runs")
    p.add_argument("--timeout", type=float, default=None, help="seconds per run")
    args = p.parse_args()

    if not os.path.exists(args.scene):
        sys.exit(f"study.py: no scene file '{args.scene}'")
    if not (os.path.exists(args.vofdem) and os.access(args.vofdem, os.X_OK)):
        sys.exit(f"study.py: no vofdem at '{args.vofdem}' (build it, or give --vofdem)")
    if bool(args.vary) != bool(args.values):
        sys.exit("study.py: --vary and --values go together")
    if args.vary and args.run:
        sys.exit("study.py: give either --vary with --values or --run, not both")
    if args.at is not None and args.mean:
        sys.exit("study.py: give --at or --mean, not both")
    if args.mean:
        try:
            lo, hi = (float(x) for x in args.mean.split(":"))
        except ValueError:
            sys.exit(f"study.py: --mean '{args.mean}' is not FROM:TO")
        args.mean = (lo, hi)
    columns = [c.strip() for c in args.columns.split(",") if c.strip()]
    references = {}
    for ref in args.reference:
        c, _, v = ref.partition("=")
        references[c.strip()] = float(v)

    runs = []
    if args.vary:
        parts, _ = parse_setting(args.vary + "=0")
        for v in args.values:
            runs.append({"label": f"{parts[-1].replace(' ', '_')}-{v}",
                         "settings": [(parts, v)], "values": [v]})
    for text in args.run:
        label, sep, body = text.partition(":")
        if not sep or not label.strip():
            sys.exit(f"study.py: --run '{text}' is not label:Entry=value;...")
        settings = [parse_setting(s) for s in body.split(";") if s.strip()]
        runs.append({"label": label.strip(), "settings": settings,
                     "values": [v for _, v in settings]})
    if len(runs) < 2:
        sys.exit("study.py: a study needs at least two runs (--values or --run)")
    labels = [r["label"] for r in runs]
    if len(set(labels)) != len(labels):
        sys.exit("study.py: two runs share a label: " + ", ".join(labels))
    fixed = [parse_setting(s) for s in args.set]
    rs = ratios(args, runs)

    name = os.path.splitext(os.path.basename(args.scene))[0]
    out = os.path.abspath(args.out or os.path.join("output", "study-" + name))
    os.makedirs(out, exist_ok=True)

    for run in runs:
        folder = os.path.join(out, run["label"])
        scene = os.path.join(out, run["label"] + ".prm")
        lines = [f"# study.py: {args.scene} with " +
                 "; ".join("/".join(pp) + " = " + v for pp, v in fixed + run["settings"]),
                 "include " + os.path.abspath(args.scene)]
        lines += override_lines(fixed + run["settings"])
        lines += override_lines([(["Output", "Directory"], folder)])
        text = "\n".join(lines) + "\n"
        old = open(scene).read() if os.path.exists(scene) else None
        rows = read_rows(folder)
        if args.reuse and old == text and rows and os.path.exists(os.path.join(folder, ".done")):
            print(f"[{run['label']}] kept ({folder})", flush=True)
        else:
            if os.path.exists(folder):
                shutil.rmtree(folder)
            with open(scene, "w") as f:
                f.write(text)
            cmd = mpi_prefix(args.ranks) + [args.vofdem, scene]
            print(f"[{run['label']}] {' '.join(cmd)}", flush=True)
            start = time.time()
            with open(os.path.join(out, run["label"] + ".log"), "w") as log:
                proc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT,
                                      env=dict(os.environ, DEAL_II_NUM_THREADS="1"),
                                      timeout=args.timeout)
            if proc.returncode != 0:
                sys.exit(f"study.py: run {run['label']} failed (exit {proc.returncode}): "
                         f"see {os.path.join(out, run['label'] + '.log')}")
            open(os.path.join(folder, ".done"), "w").write(f"{time.time() - start:.1f}\n")
            rows = read_rows(folder)
        if not rows:
            sys.exit(f"study.py: run {run['label']} wrote no statistics.csv in {folder}")
        run["metrics"] = {c: value_at(rows, c, args) for c in columns}
        run["wall"] = float(rows[-1]["wall_time"])
        run["cells"] = rows[-1].get("cells", "")
        run["grains"] = rows[-1].get("particles", "")

    # the table: per column, value, difference to the finest, observed order, Richardson
    n = len(runs)
    const_ratio = rs is not None and all(abs(r / rs[0] - 1) < 1e-9 for r in rs)
    table = []
    header = ["run"] + (["setting"] if args.vary else [])
    for c in columns:
        header += [c, "diff to finest"]
        if c in references:
            header += ["error"]
        if rs is not None:
            header += ["order"]
    header += ["wall (s)", "cells", "grains"]
    richardson = {}
    for c in columns:
        f = [run["metrics"][c] for run in runs]
        est = None
        if n >= 3 and rs is not None and const_ratio:
            pp = args.order if args.order else observed_order(f[-3:], rs[0])
            if pp and pp > 0:
                est = f[-1] + (f[-1] - f[-2]) / (rs[0] ** pp - 1)
        richardson[c] = est
    for k, run in enumerate(runs):
        row = [run["label"]] + ([run["values"][0]] if args.vary else [])
        for c in columns:
            f = [r["metrics"][c] for r in runs]
            row += [fmt(f[k], 10), fmt(f[k] - f[-1], 3) if k < n - 1 else "0"]
            if c in references:
                row += [fmt(f[k] - references[c], 3)]
            if rs is not None:
                order = None
                if k >= 2 and abs(rs[k - 2] / rs[k - 1] - 1) < 1e-9:
                    order = observed_order(f[k - 2:k + 1], rs[k - 1])
                run.setdefault("orders", {})[c] = order
                row += [fmt(order, 3)]
        row += [f"{run['wall']:.1f}", str(run["cells"]), str(run["grains"])]
        table.append(row)

    what = (f"at t = {args.at}" if args.at is not None else
            f"mean over t = {args.mean[0]}-{args.mean[1]}" if args.mean else "at the end")
    md = [f"Study of `{args.scene}` ({args.ranks} rank{'s' if args.ranks > 1 else ''}), "
          f"columns {what}:", "",
          "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    md += ["| " + " | ".join(str(x) for x in row) + " |" for row in table]
    md.append("")
    for c in columns:
        if rs is None:
            continue
        est = richardson[c]
        if est is None:
            md.append(f"Richardson estimate of {c}: does not apply (needs three runs with a "
                      "constant ratio and shrinking differences).")
        else:
            md.append(f"Richardson estimate of {c}: {est:.10g} (finest run "
                      f"{runs[-1]['metrics'][c] - est:+.3g} from it).")
    report = "\n".join(md) + "\n"
    print(report)
    with open(os.path.join(out, "study.md"), "w") as f:
        f.write(report)
    with open(os.path.join(out, "study.csv"), "w", newline="") as f:
        w = csv.writer(f)
        # per run: the columns, their observed orders (empty where none applies), the cost;
        # a last row `richardson` with the estimates
        order_of = lambda run, c: run.get("orders", {}).get(c)
        w.writerow(["run", "settings"] + columns + ["order_" + c for c in columns]
                   + ["wall_time", "cells", "grains"])
        for run in runs:
            w.writerow([run["label"], "; ".join("/".join(pp) + "=" + v for pp, v in run["settings"])]
                       + [repr(run["metrics"][c]) for c in columns]
                       + ["" if order_of(run, c) is None else repr(order_of(run, c))
                          for c in columns]
                       + [run["wall"], run["cells"], run["grains"]])
        w.writerow(["richardson", ""]
                   + ["" if richardson.get(c) is None else repr(richardson[c]) for c in columns]
                   + [""] * len(columns) + ["", "", ""])

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(no matplotlib: no plot)")
        return
    fig, axes = plt.subplots(1, len(columns), figsize=(4.5 * len(columns), 3.6), squeeze=False)
    for ax, c in zip(axes[0], columns):
        wall = [r["wall"] for r in runs]
        f = [r["metrics"][c] for r in runs]
        ax.plot(wall, f, "o-")
        for x, y, r in zip(wall, f, runs):
            ax.annotate(r["label"], (x, y), textcoords="offset points", xytext=(4, 4),
                        fontsize=8)
        if richardson.get(c) is not None:
            ax.axhline(richardson[c], ls="--", color="gray", label="Richardson")
        if c in references:
            ax.axhline(references[c], ls=":", color="k", label="reference")
        ax.set_xscale("log")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel(c)
        if richardson.get(c) is not None or c in references:
            ax.legend(fontsize=8)
    fig.suptitle(f"{os.path.basename(args.scene)}: {what}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "study.png"), dpi=120)
    print(f"table: {os.path.join(out, 'study.md')}, plot: {os.path.join(out, 'study.png')}")


if __name__ == "__main__":
    main()
