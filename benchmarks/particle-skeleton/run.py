#!/usr/bin/env python3
"""Time the particle skeleton: ns per particle and step of each TimerOutput section.

Usage: benchmarks/particle-skeleton/run.py [BUILD_DIR]   (one core = 1 rank, 1 thread)
"""
import os
import re
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
build = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "build")
vofdem = os.path.abspath(os.path.join(build, "vofdem"))
env = dict(os.environ, DEAL_II_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1",
           OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
sections = ["particles: motion", "particles: sort and account", "statistics"]
n_particles, n_steps = 20000, 200

print("| ranks | " + " | ".join(s + " (ns/particle-step)" for s in sections) + " | total wall (s) |")
print("|---" * (len(sections) + 2) + "|")
for ranks in (1, 2):
    with tempfile.TemporaryDirectory() as work:
        scene = os.path.join(work, "scene.prm")
        with open(scene, "w") as f:
            f.write("include %s/particle-skeleton.prm\n" % here)
        cmd = (["mpirun", "-np", str(ranks)] if ranks > 1 else []) + [vofdem, scene]
        out = subprocess.run(cmd, cwd=work, env=env, stdout=subprocess.PIPE, text=True,
                             check=True).stdout
    times = {}
    for s in sections:
        # TimerOutput wall-time statistics: take the maximum over ranks.
        m = re.search(r"\| %s\s*\|\s*(\d+)\s*\|\s*[\d.e+-]+s\s+\d+\s*\|\s*[\d.e+-]+s\s*\|\s*([\d.e+-]+)s" %
                      re.escape(s), out)
        times[s] = float(m.group(2)) if m else float("nan")
    total = re.search(r"Total wallclock time elapsed\s*\|\s*([\d.e+-]+)s", out)
    print("| %d | " % ranks +
          " | ".join("%.0f" % (1e9 * times[s] / (n_particles * n_steps)) for s in sections) +
          " | %s |" % (total.group(1) if total else "?"))
