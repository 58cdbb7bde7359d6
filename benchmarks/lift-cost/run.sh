#!/bin/sh
# The cost of the bed's turbulence models in the coupled step: prm/fluidized-bed.prm (4800 free
# grains, 200 DEM sub-steps per fluid step) for its first 20 fluid steps, with no lift, with
# `chepil`, and with `zanke` + `Drag fluctuation = zanke` + `saffman-mei`, each on every grain
# (`Bed surface grains = all`, the most expensive case) and with the void fraction band.
# Prints the wall time of the run and of the TimerOutput sections `coupling: forces` and
# `dem: forces`, for 3 rounds of the four runs (the machine is shared: take the least of each).
# Run from the repository root after `build/vofdem prm/bed-column.prm`:
#   sh benchmarks/lift-cost/run.sh
set -e
out=output/lift-cost
mkdir -p $out
run() {
  name=$1
  shift
  cat > $out/$name.prm <<PRM
include prm/fluidized-bed.prm
subsection Simulation control
  set End time = 0.04
end
subsection Output
  set Directory = $out/$name
  set Format = none
  set Frequency = 0
  set Write particles = false
end
subsection Checkpoint
  set Frequency = 0
  set At end = false
end
subsection Coupling
$*
end
PRM
  rm -rf $out/$name
  DEAL_II_NUM_THREADS=1 build/vofdem $out/$name.prm > $out/$name.log 2>&1
  total=$(grep "Total wallclock" $out/$name.log | awk -F"|" "{print \$3}" | awk "{print \$1}")
  forces=$(grep "coupling: forces" $out/$name.log | awk -F'|' '{print $5}' | awk '{print $1}')
  dem=$(grep "dem: forces" $out/$name.log | awk -F'|' '{print $5}' | awk '{print $1}')
  echo "$name total_wall=$total coupling_forces=$forces dem_forces=$dem"
}
for round in 1 2 3; do
run none "  set Lift model = none"
run chepil "  set Lift model = chepil"
run zanke_all "  set Lift model = zanke
  set Drag fluctuation = zanke
  set Forces = pressure gradient, viscous, saffman-mei"
run zanke_band "  set Lift model = zanke
  set Drag fluctuation = zanke
  subsection Bed surface
    set Bed surface grains = void fraction band
  end"
done
