#!/bin/sh
# The TimerOutput split of a coupled step at 19 200 grains (see timing-20k.prm). From the
# project root, Release build; one rank unless RANKS is set.
set -e
export DEAL_II_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
RANKS=${RANKS:-1}
run() { if [ "$RANKS" -gt 1 ]; then mpirun -np "$RANKS" build/vofdem "$@"; else build/vofdem "$@"; fi; }
[ -f output/bed-20k/bed.data ] || run benchmarks/fluidized-bed/bed-20k.prm > output/bed-20k.log
run benchmarks/fluidized-bed/timing-20k.prm > output/timing-20k-np$RANKS.log
sed -n '/Total wallclock/,$p' output/timing-20k-np$RANKS.log
