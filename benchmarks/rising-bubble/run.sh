#!/bin/sh
# Hysing et al. (2009) test case 1, the adaptive study of doc/benchmarks.md: prm/rising-bubble.prm
# with the interface band (8 cells) at h = 1/32, 1/64, 1/128 on a 16 x 32 mesh, `Curvature
# smoothing` 4, 8, 10; then the key values against the reference. One rank each, in turn
# (about 45 s, 6 min and 30 min on this 2-core VM).
# usage: sh benchmarks/rising-bubble/run.sh [OUTPUT_ROOT] (default output/rising-bubble-study)
set -e
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${1:-$ROOT/output/rising-bubble-study}
mkdir -p "$OUT"
for L in "5 4" "6 8" "7 10"; do
  set -- $L
  cat > "$OUT/level$1.prm" <<PRM
include $ROOT/prm/rising-bubble.prm
subsection Adaptivity
  set Initial cycles = $(($1 - 4))
  set Maximum level = $1
end
subsection VOF
  set Curvature smoothing = $2
end
subsection Output
  set Directory = $OUT/level$1
  set Frequency = 0
  set Overwrite = true
end
PRM
  "$ROOT/build/vofdem" "$OUT/level$1.prm" > "$OUT/level$1.log"
done
/usr/bin/python3 "$ROOT/benchmarks/rising-bubble/analyze.py" "$OUT/level5/statistics.csv" \
  "$OUT/level6/statistics.csv" "$OUT/level7/statistics.csv"
/usr/bin/python3 "$ROOT/benchmarks/rising-bubble/plot.py" "$ROOT/doc/images/rising-bubble.png" \
  "h = 1/32=$OUT/level5/statistics.csv" "h = 1/64=$OUT/level6/statistics.csv" \
  "h = 1/128=$OUT/level7/statistics.csv"
