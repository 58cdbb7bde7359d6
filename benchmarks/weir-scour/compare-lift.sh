#!/usr/bin/env bash
# The lift models compared on the same bed (issue 24 item 3): prm/weir-scour-small.prm (or
# the scene given as $SCENE) with `Lift model` = none, chepil, zanke, each from the bed of
# its settle stage, then a table of eroded_volume, scour_depth_max and the deposition at the
# end and the wall time, and the seed's Fig. 4 (the profiles of the three runs).
#   benchmarks/weir-scour/compare-lift.sh [ranks]      (from the project root; ranks: 2)
# Environment: JOBS (1: the runs one after the other; 3 runs them at once, e.g. with ranks 1
# on a 2-core machine, where one rank each uses the cores better than two ranks for one), SCENE (prm/weir-scour-small.prm), BED (prm/weir-scour-small-bed.prm), OUT
# (output/compare-lift), END (the scene's End time), AT (compare at this time: the first row at
# or after it; default the last row), WEIR_X (0.345 m: the small flume's). TABLE_ONLY=1
# only draws the table and the figure from the runs already in OUT.
set -euo pipefail
ranks=${1:-2}
scene=${SCENE:-prm/weir-scour-small.prm}
bed=${BED:-prm/weir-scour-small-bed.prm}
out=${OUT:-output/compare-lift}
weir_x=${WEIR_X:-0.345}
vofdem=${VOFDEM:-build/vofdem}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$out"
bed_dir=$(sed -n 's/^ *set Directory *= *//p' "$bed" | tail -1)
if [ -z "${TABLE_ONLY:-}" ] && [ ! -f "$bed_dir/bed.data" ]; then
  echo "compare-lift: the bed ($bed -> $bed_dir/bed.data)"
  "$vofdem" "$bed" > "$out/bed.log"
fi
for lift in none chepil zanke; do
  [ -n "${TABLE_ONLY:-}" ] && continue
  prm="$out/$lift.prm"
  {
    echo "include $scene"
    echo "subsection Coupling"
    echo "  set Lift model = $lift"
    echo "end"
    [ -n "${END:-}" ] && printf 'subsection Simulation control\n  set End time = %s\nend\n' "$END"
    printf 'subsection Output\n  set Directory = %s/%s\n  set Overwrite = true\nend\n' "$out" "$lift"
  } > "$prm"
  echo "compare-lift: $lift ($ranks ranks)"
  (
    start=$(date +%s)
    mpirun -np "$ranks" "$vofdem" "$prm" > "$out/$lift.log"
    echo $(( $(date +%s) - start )) > "$out/$lift.seconds"
  ) &
  while [ "$(jobs -rp | wc -l)" -ge "${JOBS:-1}" ]; do wait -n; done
done
wait
python3 - "$out" "${AT:-}" <<'PY'
import csv, os, sys
out, at = sys.argv[1], sys.argv[2]
print("| Lift model | t (s) | eroded volume (cm^3) | scour_depth_max (mm) | at x (m) | deposited volume (cm^3) | crest (mm) | wall time (s) |")
print("|---|---|---|---|---|---|---|---|")
for lift in ("none", "chepil", "zanke"):
    rows = list(csv.DictReader(open(os.path.join(out, lift, "statistics.csv"))))
    r = next((q for q in rows if float(q["time"]) >= float(at) - 1e-9), rows[-1]) if at else rows[-1]
    try:
        seconds = open(os.path.join(out, lift + ".seconds")).read().strip()
    except OSError:
        seconds = "%.0f (to t)" % float(r["wall_time"])
    print("| %s | %.3f | %.3f | %.2f | %.3f | %.3f | %.2f | %s |" % (
        lift, float(r["time"]), 1e6 * float(r["eroded_volume"]),
        1e3 * float(r["scour_depth_max"]), float(r["scour_x_max"]),
        1e6 * float(r["deposited_volume"]), 1e3 * float(r["deposition_height_max"]), seconds))
PY
/usr/bin/python3 benchmarks/weir-scour/plot.py scour "$out/lift-models.png" "$out/zanke:zanke" \
  "$out/chepil:chepil" "$out/none:none" --weir-x "$weir_x" ${AT:+--time "$AT"}
echo "compare-lift: $out/lift-models.png"
