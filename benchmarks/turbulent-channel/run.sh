#!/bin/sh
# The mesh study of prm/turbulent-channel.prm (k-omega SST, wall-resolved, Re_tau = 395):
# N cells across the half height, graded towards the wall so that the cells grow to about
# the same size at the centre; each run is the shipped scene with its mesh entries replaced.
# Usage (from the project root): sh benchmarks/turbulent-channel/run.sh [vofdem binary]
set -e
VOFDEM=${1:-build/vofdem}
OUT=output/turbulent-channel-study
mkdir -p $OUT
for level in "48 1.1" "96 1.05" "128 1.037" "192 1.024" "384 1.012"; do
  set -- $level
  sed -e "s/set Subdivisions = 2, 96/set Subdivisions = 2, $1/" \
      -e "s/set Grading = 1, 1.05/set Grading = 1, $2/" \
      -e "s|output/turbulent-channel|$OUT/n$1|" \
      -e "s/set Format = vtu/set Format = none\n  set Overwrite = true/" \
      prm/turbulent-channel.prm > $OUT/n$1.prm
  $VOFDEM $OUT/n$1.prm > $OUT/n$1.log
done
/usr/bin/python3 benchmarks/turbulent-channel/analyze.py $OUT 48:1.1 96:1.05 128:1.037 192:1.024 384:1.012
