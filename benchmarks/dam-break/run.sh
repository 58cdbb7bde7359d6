#!/bin/sh
# Dam-break study (doc/benchmarks.md): the shipped scene (weak no-slip walls) on uniform
# meshes a/4 ... a/32 and adaptively (an interface band of 8 cells at a/8, a/16, a/32 on
# an a/4 mesh, adapted every 5 steps), strong no-slip walls at a/8 and a/16, and the CFL
# study at a/8 (`Time step` raised to 0.01 so that the CFL number sets dt), for
# comparison; prints the RMS(Z) table (analyze.py) with each front's largest distance
# from the finest uniform run's. The a/32 uniform run takes about 20 minutes on one core.
# Run from the project root:   sh benchmarks/dam-break/run.sh [build/vofdem]
set -e
VOFDEM=${1:-build/vofdem}
OUT=benchmarks/dam-break/output
mkdir -p $OUT
export DEAL_II_NUM_THREADS=1

run() { # name, then prm lines
  NAME=$1
  shift
  {
    echo "include $(pwd)/prm/dam-break.prm"
    for line in "$@"; do echo "$line"; done
    echo "subsection Output"
    echo "  set Directory = $OUT/$NAME"
    echo "  set Overwrite = true"
    echo "  set Write fields = false"
    echo "end"
  } > $OUT/$NAME.prm
  $VOFDEM $OUT/$NAME.prm > $OUT/$NAME.log 2>&1 || echo "$NAME failed: see $OUT/$NAME.log"
}

for L in 2 3 4 5; do
  run level$L "subsection Mesh" "  set Initial global refinement = $L" "end"
done
for L in 3 4; do
  run strong$L "subsection Mesh" "  set Initial global refinement = $L" "end" \
    "subsection Boundary conditions" \
    "  subsection xmin" "    set Fluid = no-slip" "  end" \
    "  subsection xmax" "    set Fluid = no-slip" "  end" \
    "  subsection ymin" "    set Fluid = no-slip" "  end" "end"
done
for M in 3 4 5; do
  run adaptive$M "subsection Mesh" "  set Initial global refinement = 2" "end" \
    "subsection Adaptivity" "  set Frequency = 5" "  set Initial cycles = 3" \
    "  set Minimum level = 2" "  set Maximum level = $M" "  set Strategy = threshold" \
    "  set Indicators = interface" "  subsection Interface indicator" "    set Band = 8" \
    "  end" "end"
done
# The cheapest runs that meet the RMS target, against interFoam's wall time: the band at
# a/8 or a/16 4 cells wide, a/2 cells away from it, CFL 1 with dt capped at 4e-3 s (twice
# the shipped cap), Newton to 1e-4.
for M in 3 4; do
  run adaptive${M}_fast "subsection Mesh" "  set Initial global refinement = 1" "end" \
    "subsection Adaptivity" "  set Frequency = 5" "  set Initial cycles = $((M + 1))" \
    "  set Minimum level = 1" "  set Maximum level = $M" "  set Strategy = threshold" \
    "  set Indicators = interface" "  subsection Interface indicator" "    set Band = 4" \
    "  end" "end" "subsection Simulation control" "  set Time step = 4e-3" "end" \
    "subsection Fluid" "  set Maximum CFL = 1" "  subsection Nonlinear solver" \
    "    set Tolerance = 1e-4" "    set Maximum iterations = 50" "  end" "end"
done
# Stability: a/8 at CFL 0.25, 0.5, 1, 2 (dt no longer capped by `Time step`).
for C in 0.25 0.5 1 2; do
  run cfl$C "subsection Mesh" "  set Initial global refinement = 3" "end" \
    "subsection Simulation control" "  set Time step = 1e-2" "end" \
    "subsection Fluid" "  set Maximum CFL = $C" "end"
done
# The peer: interFoam on the same case at a/8, a/16, a/32 (if installed).
PEERS=""
if command -v interFoam > /dev/null; then
  for N in 8 16 32; do
    /usr/bin/python3 benchmarks/dam-break/interfoam/run.py --cells-per-a $N --out $OUT/interfoam$N
    PEERS="$PEERS $OUT/interfoam$N/statistics.csv"
  done
fi
/usr/bin/python3 benchmarks/dam-break/analyze.py --reference $OUT/level5/statistics.csv \
  $OUT/level2/statistics.csv $OUT/level3/statistics.csv $OUT/level4/statistics.csv \
  $OUT/level5/statistics.csv $OUT/strong3/statistics.csv $OUT/strong4/statistics.csv \
  $OUT/adaptive3/statistics.csv $OUT/adaptive4/statistics.csv $OUT/adaptive5/statistics.csv \
  $OUT/adaptive3_fast/statistics.csv $OUT/adaptive4_fast/statistics.csv \
  $OUT/cfl0.25/statistics.csv $OUT/cfl0.5/statistics.csv $OUT/cfl1/statistics.csv \
  $OUT/cfl2/statistics.csv $PEERS
