#!/usr/bin/env python3
"""Benchmark quantities of the transient DFG runs from their statistics.csv.

  python3 benchmarks/dfg/analyse.py 2d-2 output/dfg-2d-2/statistics.csv [--from 5]
  python3 benchmarks/dfg/analyse.py 2d-3 output/dfg-2d-3/statistics.csv

2D-2: over t >= --from, the lift maxima (parabolic fit through the three samples around
each) give the period; St = f D / U_mean (D = 0.1, U_mean = 1); c_D,max and c_L,max of the
last full period; dp at t0 + 1/(2f), t0 the time of the last c_L maximum (linear
interpolation); c_L,min of that period, the lift's half amplitude and offset. 2D-3:
c_D,max and c_L,max with their times, dp at t = 8.
Prints the values with the reference bounds/values of shared/reference/REFERENCE.md.
"""
import argparse
import csv
import sys


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))[1:]
    col = lambda k: [float(r[k]) for r in rows]
    return col("time"), col("drag_coefficient"), col("lift_coefficient"), \
        col("pressure_difference"), col("wall_time")


def peaks(t, y, t_from=-1e300):
    """Local maxima of y(t), refined by a parabola through three samples."""
    out = []
    for i in range(1, len(y) - 1):
        if t[i] < t_from or not (y[i] > y[i - 1] and y[i] >= y[i + 1]):
            continue
        t0, t1, t2 = t[i - 1], t[i], t[i + 1]
        y0, y1, y2 = y[i - 1], y[i], y[i + 1]
        # Parabola through the three points (unequal spacing allowed).
        d = (t0 - t1) * (t0 - t2) * (t1 - t2)
        a = (t2 * (y1 - y0) + t1 * (y0 - y2) + t0 * (y2 - y1)) / d
        b = (t2 * t2 * (y0 - y1) + t1 * t1 * (y2 - y0) + t0 * t0 * (y1 - y2)) / d
        c = (t1 * t2 * (t1 - t2) * y0 + t2 * t0 * (t2 - t0) * y1 + t0 * t1 * (t0 - t1) * y2) / d
        tm = -b / (2 * a) if a != 0 else t1
        out.append((tm, a * tm * tm + b * tm + c))
    return out


def interpolate(t, y, x):
    for i in range(len(t) - 1):
        if t[i] <= x <= t[i + 1]:
            s = (x - t[i]) / (t[i + 1] - t[i])
            return (1 - s) * y[i] + s * y[i + 1]
    raise ValueError("time %g outside the run" % x)


def check(name, value, low, high):
    ok = low <= value <= high
    print("  %-8s %.5f   reference [%g, %g]  %s" % (name, value, low, high,
                                                     "inside" if ok else "OUTSIDE"))
    return ok


def main():
    p = argparse.ArgumentParser()
    p.add_argument("case", choices=["2d-2", "2d-3"])
    p.add_argument("statistics")
    p.add_argument("--from", dest="t_from", type=float, default=5.0)
    args = p.parse_args()
    t, cd, cl, dp, wall = read(args.statistics)
    print("run: %d steps to t = %g s, wall time %.1f s" % (len(t), t[-1], wall[-1]))
    if args.case == "2d-2":
        lift = peaks(t, cl, args.t_from)
        if len(lift) < 3:
            sys.exit("fewer than three lift maxima after t = %g" % args.t_from)
        periods = [lift[i + 1][0] - lift[i][0] for i in range(len(lift) - 1)]
        # The last maximum whose half period later is still inside the run.
        k = max(i for i in range(1, len(lift)) if lift[i][0] + periods[i - 1] / 2 <= t[-1])
        period = periods[k - 1]
        f = 1 / period
        t_last = lift[k][0]
        last = [i for i in range(len(t)) if t_last - period <= t[i] <= t_last]
        drag = [v for tm, v in peaks(t, cd, t_last - period) if tm <= t_last + 1e-12]
        cd_max = max(drag) if drag else max(cd[i] for i in last)
        cl_max = lift[k][1]
        dp_half = interpolate(t, dp, t_last + period / 2)
        print("2D-2 over %d lift periods after t = %g (last period %.5f s, spread %.1e s):" %
              (len(periods), args.t_from, period, max(periods[-3:]) - min(periods[-3:])))
        ok = check("St", f * 0.1 / 1.0, 0.295, 0.305)
        ok &= check("c_D,max", cd_max, 3.22, 3.24)
        ok &= check("c_L,max", cl_max, 0.99, 1.01)
        ok &= check("dp", dp_half, 2.46, 2.50)
        # The lift is not symmetric about zero (the cylinder sits 5 mm below the channel's
        # centre line): its minimum in the same period, half amplitude and offset.
        low = [(tm, -v) for tm, v in peaks(t, [-c for c in cl], t_last - period)
               if tm <= t_last + 1e-12]
        if low:
            cl_min = low[-1][1]
            print("  c_L,min  %.5f   half amplitude %.5f, offset (mean of the extremes) %.5f" %
                  (cl_min, (cl_max - cl_min) / 2, (cl_max + cl_min) / 2))
    else:
        i_d = max(range(len(cd)), key=lambda i: cd[i])
        i_l = max(range(len(cl)), key=lambda i: cl[i])
        pd = max(peaks(t, cd), key=lambda x: x[1], default=(t[i_d], cd[i_d]))
        pl = max(peaks(t, cl), key=lambda x: x[1], default=(t[i_l], cl[i_l]))
        print("2D-3:")
        print("  c_D,max  %.6f at t = %.5f  (reference 2.950921575 at 3.93625; error %.2e)" %
              (pd[1], pd[0], abs(pd[1] / 2.950921575 - 1)))
        print("  c_L,max  %.6f at t = %.5f  (reference 0.47795 at 5.693125; error %.2e)" %
              (pl[1], pl[0], abs(pl[1] / 0.47795 - 1)))
        print("  dp(t=8)  %.5f             (reference -0.1116)" % dp[-1])
        ok = abs(pd[1] / 2.950921575 - 1) <= 0.01 and abs(pl[1] / 0.47795 - 1) <= 0.01
        print("  c_D,max and c_L,max within 1 %%: %s" % ("yes" if ok else "NO"))
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
