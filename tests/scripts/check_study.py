#!/usr/bin/env python3
"""Test of scripts/study.py on the Taylor-Green vortex (levels 3, 4, 5 on N ranks): the
observed order of velocity_error_l2 between 3.5 and 5 (4.3 measured), its Richardson estimate
below the finest run's error (the error tends to 0), the kinetic energy's estimate within 5e-4
of pi^2 exp(-0.2) (the time step is not refined); a second call with --reuse runs nothing; a
column the scene does not write is an error naming it.
Usage: check_study.py STUDY.py VOFDEM SCENE WORKDIR RANKS"""
import csv
import math
import os
import shutil
import subprocess
import sys

study, vofdem, scene, workdir, ranks = sys.argv[1:6]
shutil.rmtree(workdir, ignore_errors=True)
os.makedirs(workdir)
base = [sys.executable, study, scene, "--vary", "Mesh/Initial global refinement",
        "--values", "3", "4", "5", "--levels", "--ranks", ranks, "--vofdem", vofdem,
        "--out", os.path.join(workdir, "study")]
columns = ["--columns", "velocity_error_l2,fluid_kinetic_energy"]
failures = []


def run(args):
    p = subprocess.run(args, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    print(p.stdout)
    return p


if run(base + columns).returncode != 0:
    sys.exit("study.py failed")
with open(os.path.join(workdir, "study", "study.csv")) as f:
    rows = list(csv.DictReader(f))
finest, estimate = rows[-2], rows[-1]
order = float(finest["order_velocity_error_l2"])
if not 3.5 <= order <= 5:
    failures.append(f"order of velocity_error_l2 {order} outside 3.5-5")
if not abs(float(estimate["velocity_error_l2"])) < float(finest["velocity_error_l2"]):
    failures.append("the Richardson estimate of velocity_error_l2 is not below the finest error")
exact = math.pi ** 2 * math.exp(-0.2)
if abs(float(estimate["fluid_kinetic_energy"]) - exact) > 5e-4:
    failures.append(f"the Richardson kinetic energy {estimate['fluid_kinetic_energy']} is not "
                    f"within 5e-4 of {exact}")
p = run(base + columns + ["--reuse"])
if p.returncode != 0 or p.stdout.count("kept") != 3:
    failures.append("--reuse ran again (or failed)")
p = run(base + ["--columns", "no_such_column", "--reuse"])
if p.returncode == 0 or "has no column 'no_such_column'" not in p.stdout:
    failures.append("an unknown column is not an error naming it")
if failures:
    sys.exit("\n".join(failures))
print("study.py: all checks passed")
