#!/bin/sh
# Dam-break study: uniform levels 2 and 3 and adaptive runs (an interface band at level 3,
# 4, 5 on a level-1 mesh); prints the RMS(Z) table (analyze.py). Run from the project root:
#   sh benchmarks/dam-break/run.sh [build/vofdem]
set -e
VOFDEM=${1:-build/vofdem}
OUT=benchmarks/dam-break/output
mkdir -p $OUT
for L in 2 3; do
  cat > $OUT/level$L.prm <<PRM
include $(pwd)/prm/dam-break.prm
subsection Mesh
  set Initial global refinement = $L
end
subsection Output
  set Directory = $OUT/level$L
  set Overwrite = true
  set Write fields = false
end
PRM
  $VOFDEM $OUT/level$L.prm > $OUT/level$L.log 2>&1 || echo "level $L failed: see $OUT/level$L.log"
done
for M in 3 4 5; do
cat > $OUT/adaptive$M.prm <<PRM
include $(pwd)/prm/dam-break.prm
subsection Mesh
  set Initial global refinement = 1
end
subsection Adaptivity
  set Frequency = 5
  set Initial cycles = 2
  set Minimum level = 1
  set Maximum level = $M
  set Strategy = threshold
  set Indicators = interface
  subsection Interface indicator
    set Band = 3
  end
end
subsection Output
  set Directory = $OUT/adaptive$M
  set Overwrite = true
  set Write fields = false
end
PRM
$VOFDEM $OUT/adaptive$M.prm > $OUT/adaptive$M.log 2>&1 || echo "adaptive $M failed: see $OUT/adaptive$M.log"
done
/usr/bin/python3 benchmarks/dam-break/analyze.py $OUT/level2/statistics.csv \
  $OUT/level3/statistics.csv $OUT/adaptive3/statistics.csv \
  $OUT/adaptive4/statistics.csv $OUT/adaptive5/statistics.csv
