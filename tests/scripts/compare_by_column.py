#!/usr/bin/env python3
"""Compare two statistics tables column by column, by name, as exact text.

Usage: compare_by_column.py OLD NEW [--ignore a,b,...]

OLD and NEW are statistics.csv files (comma separated) or the reduced tables of the test
driver (.output, white-space separated). Every column of OLD must be in NEW with the same
text in every row; the columns may come in another order. Columns of NEW that OLD lacks are
listed. Exit status 0 when every column of OLD is identical, 1 otherwise. For a change that
only moves columns (e.g. into a postprocessor): the proof that no value changed.
"""
import argparse
import sys


def read_table(path):
    with open(path) as f:
        lines = [line.rstrip("\n") for line in f if line.strip()]
    split = (lambda s: s.split(",")) if "," in lines[0] else (lambda s: s.split())
    header = split(lines[0])
    rows = [split(line) for line in lines[1:]]
    for r in rows:
        if len(r) != len(header):
            sys.exit("%s: a row has %d fields, the header %d" % (path, len(r), len(header)))
    return header, {name: [r[i] for r in rows] for i, name in enumerate(header)}, len(rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--ignore", default="wall_time")
    args = parser.parse_args()
    ignore = set(filter(None, args.ignore.split(",")))
    old_header, old, n_old = read_table(args.old)
    new_header, new, n_new = read_table(args.new)
    ok = n_old == n_new
    if not ok:
        print("rows: %d in %s, %d in %s" % (n_old, args.old, n_new, args.new))
    compared = 0
    for name in old_header:
        if name in ignore:
            continue
        if name not in new:
            print("column %s: missing in %s" % (name, args.new))
            ok = False
            continue
        compared += 1
        for i, (a, b) in enumerate(zip(old[name], new[name])):
            if a != b:
                print("column %s, row %d: %s (old) != %s (new)" % (name, i + 1, a, b))
                ok = False
                break
    extra = [name for name in new_header if name not in old and name not in ignore]
    print("%s: %d columns x %d rows compared%s%s" %
          ("identical" if ok else "DIFFERENT", compared, n_old,
           ", ignored: " + ",".join(sorted(ignore & set(old_header))) if ignore & set(old_header) else "",
           "; only in new: " + ",".join(extra) if extra else ""))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
