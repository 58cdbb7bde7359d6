#!/bin/sh
# Packed bed at U = 10 mm/s: the uniform 6.25 mm mesh of prm/packed-bed.prm against 12.5 mm
# cells refined at the bed's edges by the `void fraction` indicator, on the same slab.
# From the project root after build/vofdem prm/bed-column.prm. Prints cells, the slab's
# pressure gradient and void fraction, the whole bed's drop and the wall time of each.
set -e
export DEAL_II_NUM_THREADS=1
cat > output/packed-bed-uniform.prm <<PRM
include prm/packed-bed.prm
subsection Postprocess
  subsection Bed statistics
    set Measurement slab = 0.025, 0.05
  end
end
subsection Output
  set Directory = output/packed-bed-uniform
  set Overwrite = true
  set Format = none
end
PRM
build/vofdem output/packed-bed-uniform.prm > output/packed-bed-uniform.log
build/vofdem benchmarks/packed-bed/adaptive.prm > output/packed-bed-adaptive.log
for run in uniform adaptive; do
  /usr/bin/python3 - "$run" <<'PY'
import csv, sys
r = list(csv.DictReader(open(f"output/packed-bed-{sys.argv[1]}/statistics.csv")))[-1]
print(f"{sys.argv[1]:9s} cells {r['cells']:>5s}  fluid dofs {r['fluid_dofs']:>6s}  slab -dp/dz {float(r['slab_pressure_gradient']):9.2f} Pa/m"
      f"  slab eps {float(r['slab_void_fraction']):.5f}  dP bed {float(r['pressure_drop']):8.3f} Pa  wall {float(r['wall_time']):6.1f} s")
PY
done
