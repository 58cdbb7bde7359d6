#!/bin/sh
# Runs prm/bedload.prm at theta = 0.06, 0.08, 0.12 with each lift model (none, chepil, zanke),
# two runs at a time, into output/bedload-<model>-<theta>, then prints the table of
# benchmarks/bedload/analyze.py (about 30 minutes). From the project root, after the build:
#   sh benchmarks/bedload/run.sh            (all nine runs)
#   sh benchmarks/bedload/run.sh zanke      (one lift model's three)
set -e
[ -f output/incipient-bed/bed.data ] || build/vofdem prm/incipient-bed.prm > /dev/null
models=${1:-"none chepil zanke"}
mkdir -p output/tmp
jobs=""
for model in $models; do
  for theta in 0.06 0.08 0.12; do
    name=bedload-$model-$theta
    cat > output/tmp/$name.prm <<PRM
include prm/bedload.prm
subsection Fluid
  subsection Body force
    set Function constants = theta=$theta
  end
  subsection Initial velocity
    set Function constants = theta=$theta
  end
end
subsection Coupling
  set Lift model = $model
end
subsection Output
  set Directory = output/$name
  set Overwrite = true
end
PRM
    jobs="$jobs $name"
  done
done
echo $jobs | tr ' ' '\n' | xargs -P 2 -I{} sh -c \
  'DEAL_II_NUM_THREADS=1 build/vofdem output/tmp/{}.prm > output/tmp/{}.log 2>&1 || echo "{} failed: output/tmp/{}.log"'
dirs=""
for name in $jobs; do dirs="$dirs output/$name"; done
python3 benchmarks/bedload/analyze.py $dirs
