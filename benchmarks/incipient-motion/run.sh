#!/bin/sh
# Runs prm/incipient-motion.prm with each lift model (none, chepil, zanke), two at a time, into
# output/incipient-motion-<model>, then prints the table of benchmarks/incipient-motion/analyze.py.
# From the project root, after `build/vofdem prm/incipient-bed.prm`:
#   sh benchmarks/incipient-motion/run.sh
set -e
[ -f output/incipient-bed/bed.data ] || build/vofdem prm/incipient-bed.prm > /dev/null
run() {
  mkdir -p output/tmp
  cat > output/tmp/incipient-$1.prm <<PRM
include prm/incipient-motion.prm
subsection Coupling
  set Lift model = $1
end
subsection Output
  set Directory = output/incipient-motion-$1
  set Overwrite = true
end
PRM
  DEAL_II_NUM_THREADS=1 build/vofdem output/tmp/incipient-$1.prm > output/tmp/incipient-$1.log 2>&1
}
run none & run chepil & wait
run zanke
python3 benchmarks/incipient-motion/analyze.py output/incipient-motion-none output/incipient-motion-chepil output/incipient-motion-zanke
