#!/usr/bin/env python3
"""Test driver for vofdem scene tests (called by ctest, see tests/CMakeLists.txt).

Modes:
  run      run a scene, reduce statistics.csv to a table and compare it with an
           expected .output file by numdiff (tolerances given by the test; by default
           strict, -2: every number within 1e-12 relative and 1e-6 absolute, so that a
           zero stays zero and no sign flips; --column-tolerances for single columns)
  compare  run a scene on two rank counts and compare the two tables by numdiff
  restart  run a scene unbroken and in two parts (the second resumes from the
           checkpoint of the first) on the same ranks; the tables must be identical as
           text (15 digits) and the newest checkpoints of both runs the same bytes
  error    run a scene that must fail: check the exit code and that stderr
           contains each expected text
  reference  run a scene and check columns of its last row against reference values:
           --checks "column=value:relative_tolerance,..." (last row), or "column<=bound",
           "column>=bound", "|column|<=bound" (every row), "column@t1:t2<=bound" (every
           row with t1 <= time <= t2), "min(column)@t1:t2<=bound" and
           "max(column)@t1:t2>=bound" (some row of the window); "max(column)=value:tol",
           "min(column)=value:tol" (over every row) and "duration(column)=value:tol" (time
           from the first to the last row where the column is > 0, plus a step); with
           --expected also the whole table against an expected file, as in `run`
  convergence  run a scene at several `Initial global refinement` levels, print the
           errors and observed orders, and check the orders of the two finest levels:
           `column=order` within --order-tolerance, `column>=order` at least that
--output-file NAME=EXPECTED (run, reference) also compares the scene's output file NAME (a
CSV file of a postprocessor) with EXPECTED by numdiff with --file-tolerances; --output-file
NAME (compare, restart) compares the two runs' files NAME, like their statistics tables. A
reference check "a-b<=bound" bounds the difference of two columns in every row.
Set VOFDEM_UPDATE_EXPECTED=1 to write the expected file of a `run` test instead of
comparing (only when the change in the numbers is understood; say why in the commit).
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys


def mpi_prefix(ranks):
    if ranks <= 1:
        return []
    env = os.environ
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    return ["mpirun", "-np", str(ranks), "--oversubscribe"]


def write_scene(path, prm, overrides):
    with open(path, "w") as f:
        f.write("include %s\n" % os.path.abspath(prm))
        for line in overrides:
            f.write(line + "\n")


def run_vofdem(args, workdir, scene, ranks, timeout):
    cmd = mpi_prefix(ranks) + [args.vofdem, scene]
    env = dict(os.environ, DEAL_II_NUM_THREADS="1")
    proc = subprocess.run(cmd, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          env=env, timeout=timeout, text=True)
    return proc


def directory_override(name):
    return ["subsection Output", "  set Directory = %s" % name, "end"]


def reduce_statistics(csv_file, ignore, out_file, every=1):
    """The table less the ignored columns; with every > 1 only the steps that are
    multiples of it, and the last one (long DEM runs)."""
    with open(csv_file) as f:
        rows = list(csv.reader(f))
    header = rows[0]
    keep = [i for i, name in enumerate(header) if name not in ignore]
    body = [r for k, r in enumerate(rows[1:]) if int(r[0]) % every == 0 or k == len(rows) - 2]
    with open(out_file, "w") as f:
        for row in [header] + body:
            f.write(" ".join(row[i] for i in keep) + "\n")


def column_options(table, column_tolerances):
    """numdiff options for single columns: "name:-r X -a Y,name2:-a Z" becomes
    "-r X:k -a Y:k -a Z:l" with k, l the fields of those columns in the table's header."""
    if not column_tolerances:
        return []
    with open(table) as f:
        header = f.readline().split()
    options = []
    for item in column_tolerances.split(","):
        name, opts = item.split(":", 1)
        name = name.strip()
        if name not in header:
            sys.exit("--column-tolerances: no column '%s' in %s" % (name, table))
        field = header.index(name) + 1
        words = opts.split()
        for flag, value in zip(words[0::2], words[1::2]):
            options += [flag, "%s:%d" % (value, field)]
    return options


def numdiff(expected, actual, tolerances, column_tolerances=""):
    """Field by field within `tolerances`; numdiff's -2 (--strict) makes both the relative
    and the absolute tolerance apply (without it either one suffices)."""
    options = tolerances.split() + column_options(expected, column_tolerances)
    cmd = ["numdiff", "-q"] + options + [expected, actual]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if proc.returncode != 0:
        print("numdiff " + " ".join(options))
        full = subprocess.run(["numdiff"] + options + [expected, actual],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        print(full.stdout[-6000:])
    return proc.returncode == 0


def csv_as_table(csv_file, out_file):
    """The CSV file with blanks for commas (numdiff may read a comma as a thousands
    separator)."""
    with open(csv_file) as f:
        text = f.read()
    with open(out_file, "w") as f:
        f.write(text.replace(",", " "))


def compare_output_files(args, dir_a, dir_b, tolerances, exact=False):
    """Compare each --output-file of the runs in dir_a and dir_b (compare, restart)."""
    ok = True
    for name in args.output_file:
        a, b = os.path.join(dir_a, name), os.path.join(dir_b, name)
        for path in (a, b):
            if not os.path.exists(path):
                print("missing output file %s" % path)
                return False
        if exact:
            with open(a) as fa, open(b) as fb:
                same = fa.read() == fb.read()
            if not same:
                numdiff(a, b, "-r 0 -a 0")
                print("%s differs between %s and %s" % (name, dir_a, dir_b))
            else:
                print("%s identical" % name)
            ok = ok and same
            continue
        ta, tb = a + ".txt", b + ".txt"
        csv_as_table(a, ta)
        csv_as_table(b, tb)
        good = numdiff(ta, tb, tolerances)
        print("%s %s" % (name, "agrees" if good else "DIFFERS"))
        ok = ok and good
    return ok


def check_output_files(args, output_dir):
    """Compare each --output-file NAME=EXPECTED of a run with its expected file."""
    ok = True
    for item in args.output_file:
        name, expected = item.split("=", 1)
        actual = os.path.join(output_dir, name)
        if not os.path.exists(actual):
            print("missing output file %s" % actual)
            ok = False
            continue
        if os.environ.get("VOFDEM_UPDATE_EXPECTED"):
            shutil.copy(actual, expected)
            print("wrote", expected)
            continue
        ta, tb = actual + ".expected.txt", actual + ".txt"
        csv_as_table(expected, ta)
        csv_as_table(actual, tb)
        good = numdiff(ta, tb, args.file_tolerances)
        print("%s %s %s" % (name, "matches" if good else "DIFFERS from", expected))
        ok = ok and good
    return ok


def fresh(workdir):
    if os.path.isdir(workdir):
        shutil.rmtree(workdir)
    os.makedirs(workdir)


def run_or_fail(args, workdir, scene, ranks):
    proc = run_vofdem(args, workdir, scene, ranks, args.timeout)
    if proc.returncode != 0:
        print(proc.stdout[-3000:])
        print(proc.stderr[-3000:])
        sys.exit("vofdem exited with %d" % proc.returncode)
    return proc


def main():
    p = argparse.ArgumentParser()
    p.add_argument("mode", choices=["run", "compare", "restart", "error", "convergence", "reference"])
    p.add_argument("--vofdem", required=True)
    p.add_argument("--prm", required=True)
    p.add_argument("--workdir", required=True)
    p.add_argument("--ranks", type=int, default=1)
    p.add_argument("--ranks-b", type=int, default=2)
    p.add_argument("--expected")
    p.add_argument("--ignore", default="wall_time")
    p.add_argument("--tolerances", default="-2 -r 1e-12 -a 1e-6")
    p.add_argument("--column-tolerances", default="",
                   help="tolerances of single columns: 'name:-r X -a Y,name2:...'")
    p.add_argument("--split-step", type=int, default=0)
    p.add_argument("--restart-tolerances", default="",
                   help="restart: numdiff tolerances to accept instead of bit-identical rows")
    p.add_argument("--every", type=int, default=1)
    p.add_argument("--exit-code", type=int, default=1)
    p.add_argument("--message", action="append", default=[])
    p.add_argument("--timeout", type=float, default=600)
    p.add_argument("--levels", default="", help="refinement levels (convergence)")
    p.add_argument("--orders", default="", help="column=order or column>=order, comma separated")
    p.add_argument("--order-tolerance", type=float, default=0.2)
    p.add_argument("--checks", default="", help="column=value:tolerance,... (reference)")
    p.add_argument("--vary", default="", help="Subsection/Entry to vary instead of the level")
    p.add_argument("--values", default="", help="its values, coarse to fine")
    p.add_argument("--file", action="append", default=[],
                   help="files that must exist in the work folder afterwards (error tests)")
    p.add_argument("--touch", action="append", default=[],
                   help="files to create in the work folder first: NAME or NAME=CONTENT")
    p.add_argument("--output-file", action="append", default=[],
                   help="NAME=EXPECTED (run, reference) or NAME (compare, restart): an output "
                        "file to compare too")
    p.add_argument("--file-tolerances", default="-r 1e-12 -a 1e-15",
                   help="numdiff tolerances for --output-file NAME=EXPECTED")
    args = p.parse_args()
    ignore = set(args.ignore.split(",")) | {"wall_time"}
    fresh(args.workdir)
    w = args.workdir
    # files to create first: NAME (empty) or NAME=CONTENT (\n for a line break)
    for item in args.touch:
        name, _, content = item.partition("=")
        path = os.path.join(w, name)
        os.makedirs(os.path.dirname(path) or w, exist_ok=True)
        with open(path, "w") as f:
            f.write(content.replace("\\n", "\n"))

    if args.mode == "run":
        scene = os.path.join(w, "scene.prm")
        write_scene(scene, args.prm, directory_override("output"))
        run_or_fail(args, w, scene, args.ranks)
        table = os.path.join(w, "statistics.txt")
        reduce_statistics(os.path.join(w, "output", "statistics.csv"), ignore, table, args.every)
        files_ok = check_output_files(args, os.path.join(w, "output"))
        if os.environ.get("VOFDEM_UPDATE_EXPECTED"):
            shutil.copy(table, args.expected)
            print("wrote", args.expected)
            return
        sys.exit(0 if numdiff(args.expected, table, args.tolerances,
                              args.column_tolerances) and files_ok else 1)

    if args.mode == "compare":
        tables = []
        for tag, ranks in (("a", args.ranks), ("b", args.ranks_b)):
            scene = os.path.join(w, "scene_%s.prm" % tag)
            write_scene(scene, args.prm, directory_override("output_%s" % tag))
            run_or_fail(args, w, scene, ranks)
            table = os.path.join(w, "statistics_%s.txt" % tag)
            reduce_statistics(os.path.join(w, "output_%s" % tag, "statistics.csv"), ignore, table)
            tables.append(table)
        files_ok = compare_output_files(args, os.path.join(w, "output_a"),
                                        os.path.join(w, "output_b"), args.tolerances)
        sys.exit(0 if numdiff(tables[0], tables[1], args.tolerances,
                              args.column_tolerances) and files_ok else 1)

    if args.mode == "restart":
        full = os.path.join(w, "full.prm")
        write_scene(full, args.prm, directory_override("full"))
        run_or_fail(args, w, full, args.ranks)
        part1 = os.path.join(w, "part1.prm")
        write_scene(part1, args.prm, directory_override("split") +
                    ["subsection Simulation control",
                     "  set Maximum number of steps = %d" % args.split_step, "end"])
        run_or_fail(args, w, part1, args.ranks)
        part2 = os.path.join(w, "part2.prm")
        write_scene(part2, args.prm, directory_override("split") +
                    ["subsection Checkpoint", "  set Resume = true", "end"])
        proc = run_or_fail(args, w, part2, args.ranks)
        if "Resumed from" not in proc.stdout:
            sys.exit("the second part did not resume from a checkpoint")
        tables = []
        for name in ("full", "split"):
            table = os.path.join(w, name + ".txt")
            reduce_statistics(os.path.join(w, name, "statistics.csv"), ignore, table)
            tables.append(table)
        with open(tables[0]) as a, open(tables[1]) as b:
            ta, tb = a.read(), b.read()
        if ta != tb:
            if args.restart_tolerances and numdiff(tables[0], tables[1], args.restart_tolerances,
                                                   args.column_tolerances):
                print("restart after step %d: %d rows equal within %s (not bit-identical)"
                      % (args.split_step, ta.count("\n") - 1, args.restart_tolerances))
                return
            numdiff(tables[0], tables[1], "-r 0 -a 0")
            sys.exit("restarted run differs from the unbroken run")
        if args.restart_tolerances:
            # a run that is not bitwise reproducible: its checkpoints need not be the same bytes
            print("restart after step %d: %d rows identical (checkpoints not compared: the "
                  "test accepts %s)" % (args.split_step, ta.count("\n") - 1,
                                        args.restart_tolerances))
            return
        # statistics.csv prints 15 significant digits, so equal tables can hide a difference
        # in the last two bits of a double. The newest checkpoint of each run (the same step
        # in both) holds the whole state in binary: it must be the same bytes.
        pointers = []
        for name in ("full", "split"):
            with open(os.path.join(w, name, "checkpoint.last")) as f:
                pointers.append(f.read())
        # (slot, step): the slots alternate, so they may differ; the step must not
        if pointers[0].split()[1] != pointers[1].split()[1]:
            sys.exit("the runs' newest checkpoints differ: %r against %r" % tuple(pointers))
        folders = [os.path.join(w, name, "checkpoint-" + pointer.split()[0])
                   for name, pointer in zip(("full", "split"), pointers)]
        files = sorted(os.listdir(folders[0]))
        if files != sorted(os.listdir(folders[1])):
            sys.exit("the checkpoints of step %s hold different files" % pointers[0].split()[1])
        # The metadata also lists the output files written so far; the first part writes
        # one more at its last step when the scene has field output, so that file may
        # differ then (and only then); the triangulation files with the fields, grains and
        # histories may not.
        extra_outputs = sorted(os.listdir(os.path.join(w, "full"))) != \
            sorted(os.listdir(os.path.join(w, "split")))
        same = 0
        for name in files:
            with open(os.path.join(folders[0], name), "rb") as a, \
                    open(os.path.join(folders[1], name), "rb") as b:
                if a.read() != b.read():
                    if name == "metadata" and extra_outputs:
                        print("note: the checkpoints' metadata differ (the split run wrote an "
                              "output at its split step); not compared")
                        continue
                    sys.exit("restarted run differs from the unbroken run: %s of the checkpoint "
                             "of step %s is not the same bytes" % (name, pointers[0].split()[1]))
                same += 1
        if not compare_output_files(args, os.path.join(w, "full"), os.path.join(w, "split"),
                                    "", exact=True):
            sys.exit("an output file of the restarted run differs from the unbroken run's")
        print("restart after step %d: %d rows identical, and %d of the %d files of the "
              "checkpoint of step %s the same bytes" % (args.split_step, ta.count("\n") - 1, same,
                                                        len(files), pointers[0].split()[1]))
        return

    if args.mode == "reference":
        scene = os.path.join(w, "scene.prm")
        write_scene(scene, args.prm, directory_override("output"))
        run_or_fail(args, w, scene, args.ranks)
        with open(os.path.join(w, "output", "statistics.csv")) as f:
            rows = list(csv.DictReader(f))
        last = rows[-1]
        ok = True
        for item in args.checks.split(","):
            if "<=" in item or ">=" in item:
                # a bound on every row: column<=value, column>=value, |column|<=value;
                # column@t1:t2<=value on the rows with t1 <= time <= t2 only; and
                # min(column)@t1:t2<=value, max(column)@t1:t2>=value: on some row there
                upper = "<=" in item
                name, bound = item.split("<=" if upper else ">=")
                window = rows
                if "@" in name:
                    name, span = name.split("@")
                    t1, t2 = (float(t) for t in span.split(":"))
                    window = [r for r in rows if t1 <= float(r["time"]) <= t2]
                    if not window:
                        print("%s: no rows with time in [%g, %g] FAILED" % (item, t1, t2))
                        ok = False
                        continue
                some = name.startswith("min(") or name.startswith("max(")
                if some:
                    # the best row, not the worst, must meet the bound
                    if (name.startswith("min(")) != upper:
                        sys.exit("check '%s': use min(...)<= or max(...)>=" % item)
                    name = name[4:-1]
                magnitude = name.startswith("|") and name.endswith("|")
                name = name.strip("|")
                if name not in rows[0] and "-" in name:
                    # the difference of two columns
                    first, second = name.split("-", 1)
                    values = [float(r[first]) - float(r[second]) for r in window]
                else:
                    values = [float(r[name]) for r in window]
                if magnitude:
                    values = [abs(v) for v in values]
                if some:
                    worst = min(values) if upper else max(values)
                else:
                    worst = max(values) if upper else min(values)
                good = worst <= float(bound) if upper else worst >= float(bound)
                what = ("smallest" if upper else "largest") if some else \
                    ("largest" if upper else "smallest")
                print("%-22s %s over %d rows %.12g (allowed %s %.12g) %s" % (
                    ("|%s|" % name) if magnitude else name, what,
                    len(window), worst, "<=" if upper else ">=", float(bound),
                    "ok" if good else "FAILED"))
                ok = ok and good
                continue
            name, rest = item.split("=")
            value, tolerance = (float(x) for x in rest.split(":"))
            if name.startswith("max(") or name.startswith("min("):
                # the largest (smallest) value over every row
                pick = max if name.startswith("max(") else min
                got = pick(float(r[name[4:-1]]) for r in rows)
            elif name.startswith("duration("):
                # from the first to the last row where the column is > 0, plus one step:
                # how long a contact (`contacts`) lasted, to within a time step
                column = name[len("duration("):-1]
                on = [r for r in rows if float(r[column]) > 0]
                got = float(on[-1]["time"]) - float(on[0]["time"]) + float(on[0]["dt"]) \
                    if on else 0.
            else:
                got = float(last[name])
            error = abs(got / value - 1) if value != 0 else abs(got)
            good = error <= tolerance
            print("%-22s %.12g  reference %.12g  relative error %.2e (allowed %.1e) %s" % (
                name, got, value, error, tolerance, "ok" if good else "FAILED"))
            ok = ok and good
        if args.expected:
            # the same run as a regression: its table against the expected file
            table = os.path.join(w, "statistics.txt")
            reduce_statistics(os.path.join(w, "output", "statistics.csv"), ignore, table,
                              args.every)
            if os.environ.get("VOFDEM_UPDATE_EXPECTED"):
                shutil.copy(table, args.expected)
                print("wrote", args.expected)
            else:
                same = numdiff(args.expected, table, args.tolerances, args.column_tolerances)
                print("table against %s (%s): %s" % (os.path.basename(args.expected),
                                                      args.tolerances, "ok" if same else "FAILED"))
                ok = ok and same
        ok = check_output_files(args, os.path.join(w, "output")) and ok
        sys.exit(0 if ok else 1)

    if args.mode == "convergence":
        import math
        checks = []
        for item in args.orders.split(","):
            at_least = ">=" in item
            name, value = item.split(">=" if at_least else "=")
            checks.append((name.strip(), float(value), at_least))
        rows = []
        # Refinement levels (h halves per level), or values of one entry (--vary
        # "Subsection/Entry", e.g. a time step or a CFL number proportional to dt).
        if args.vary:
            path, entry = args.vary.rsplit("/", 1)
            values = [float(v) for v in args.values.split()]
            settings = [(["subsection %s" % part for part in path.split("/")] +
                         ["  set %s = %r" % (entry, v)] + ["end"] * len(path.split("/")),
                         "value%d" % k, v) for k, v in enumerate(values)]
        else:
            settings = [(["subsection Mesh", "  set Initial global refinement = %d" % l, "end"],
                         "level%d" % l, 2.0 ** -l) for l in [int(l) for l in args.levels.split()]]
        for override, name, size in settings:
            level = size
            scene = os.path.join(w, name + ".prm")
            write_scene(scene, args.prm, directory_override(name) + override)
            run_or_fail(args, w, scene, args.ranks)
            with open(os.path.join(w, name, "statistics.csv")) as f:
                last = list(csv.DictReader(f))[-1]
            rows.append((level, last))
        print("%10s %10s" % ("h or value", "dofs") + "".join(" %22s" % c for c, _, _ in checks))
        ok = True
        previous = None
        previous_size = None
        for level, r in rows:
            line = "%10.4g %10s" % (level, r["dofs"])
            for c, expected, at_least in checks:
                e = float(r[c])
                if previous is None:
                    line += " %22s" % ("%.4e" % e)
                else:
                    order = math.log(float(previous[c]) / e) / math.log(previous_size / level)
                    line += " %22s" % ("%.4e (%.2f)" % (e, order))
            print(line)
            previous = r
            previous_size = level
        print("observed orders of the two finest levels (expected):")
        for c, expected, at_least in checks:
            order = math.log(float(rows[-2][1][c]) / float(rows[-1][1][c])) / \
                math.log(rows[-2][0] / rows[-1][0])
            good = order >= expected - args.order_tolerance if at_least else \
                abs(order - expected) <= args.order_tolerance
            print("  %-22s %.3f (%s%.1f) %s" % (c, order, ">= " if at_least else "", expected,
                                               "ok" if good else "FAILED"))
            ok = ok and good
        sys.exit(0 if ok else 1)

    if args.mode == "error":
        scene = os.path.join(w, "scene.prm")
        # The scene is used as it is (its own Output folder, relative to workdir).
        shutil.copy(args.prm, scene)
        proc = run_vofdem(args, w, scene, args.ranks, args.timeout)
        ok = True
        if proc.returncode != args.exit_code:
            print("exit code %d, expected %d" % (proc.returncode, args.exit_code))
            ok = False
        for text in args.message:
            if text not in proc.stderr:
                print("stderr lacks: %r" % text)
                ok = False
        for name in args.file:
            if not os.path.exists(os.path.join(w, name)):
                print("missing file after the failed run: %s" % name)
                ok = False
        lines = [l for l in proc.stderr.splitlines() if l.startswith("vofdem:")]
        if len(lines) != 1:
            print("expected exactly one 'vofdem:' line on stderr, got %d" % len(lines))
            ok = False
        print(proc.stderr[-2000:])
        sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
