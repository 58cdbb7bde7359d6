#!/usr/bin/env bash
# The two README commands:
#   scripts/quickstart.sh run    install, build, run prm/default.prm (the weir scour demo, on
#                                all cores), draw it, say where the result is
#   scripts/quickstart.sh test   install, build, run the quick ctest suite (what CI runs)
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-run}
jobs=$(nproc)

scripts/install-dependencies.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
stage() { echo "== $1 ($(date +%H:%M:%S))"; }

stage "configure"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build-configure.log 2>&1 || { cat build-configure.log; exit 1; }
stage "build"
cmake --build build -j"$jobs"

case "$what" in
  run)
    # A fresh output folder each time: runs never overwrite each other.
    dir=output/default
    n=1
    while [ -e "$dir/statistics.csv" ]; do n=$((n + 1)); dir=output/default-$n; done
    scene=build/default-run.prm
    printf 'include %s/prm/default.prm\nsubsection Output\n  set Directory = %s\nend\n' "$PWD" "$dir" > "$scene"
    stage "run prm/default.prm (the weir scour demo) on $jobs MPI ranks"
    if [ "$jobs" -gt 1 ]; then
      mpirun -np "$jobs" build/vofdem "$scene"
    else
      build/vofdem "$scene"
    fi
    echo
    image="$dir/weir-scour.png"
    if /usr/bin/python3 benchmarks/weir-scour/plot.py flow "$dir" "$image" --weir-x 0.345 \
        --xlim 0.15 0.89 > /dev/null 2>&1; then
      /usr/bin/python3 benchmarks/weir-scour/plot.py scour "$dir/bed-profile.png" "$dir:demo" \
        --weir-x 0.345 --reference 0.3 > /dev/null 2>&1 || true
      echo "Picture: $PWD/$image (the flow and the grains), $PWD/$dir/bed-profile.png (the bed)"
    fi
    echo "Result: $PWD/$dir (statistics.csv, bed_profile.csv; open fields.pvd and particles.pvd in ParaView)"
    ;;
  test)
    stage "ctest (quick suite)"
    start=$(date +%s)
    ctest --test-dir build -L quick -j"$jobs" --output-on-failure
    echo "ctest took $(( $(date +%s) - start )) s"
    ;;
  *)
    echo "usage: scripts/quickstart.sh run|test" >&2
    exit 2
    ;;
esac
