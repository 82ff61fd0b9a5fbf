#!/usr/bin/env bash
# Threads across Gauss points (Macro/Threads per rank, issue #21): a rank's
# mesh cells, and so its points' trials (the DEM cells), run on several
# threads; their contributions are added in the cells' order. Quantity: every
# curve.csv column except the wall and DEM-time columns. Reference: the same
# run with 1 thread. Tolerance: identical text (bit for bit).
#   (a) the continuum footing (footing_continuum.prm, 1 rank): 2 and 3 threads;
#   (b) the DEM footing of the smoke setting (32 DEM cells of 150 spheres, one
#       1 mm step after the geostatic step): 1 rank x 2 threads, and 2 ranks x
#       2 threads against 2 ranks x 1 thread.
# Before the cells ran in fixed blocks, each thread's FEValues reused the
# mapping data of a different cell before (deal.II's CellSimilarity), and the
# DEM stresses differed from 1 thread in the 12th digit.
# Usage: fe2_threads.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
cont() { # NAME THREADS
  mpiexec -n 1 "$bin/fe2" "$src/examples/footing/footing_continuum.prm" --output "$1" \
    --set "Loading/Maximum settlement=0.004" --set "Output/Write fields=false" \
    --set "Output/Histories=false" --set "Macro/Threads per rank=$2" > "$1.log" 2>&1 \
    || { echo "FAIL $1 exit $?"; tail -5 "$1.log"; fail=1; }
}
dem() { # NP NAME THREADS
  mpiexec -n "$1" --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" --output "$2" \
    --set "Loading/Maximum settlement=0.001" --set "Loading/Initial step=1" \
    --set "Loading/Maximum step=1" --set "Macro/Cells beside footing=2" \
    --set "Macro/Cells in depth=2" --set "Output/Write fields=false" \
    --set "Output/Histories=false" --set "Macro/Threads per rank=$3" > "$2.log" 2>&1 \
    || { echo "FAIL $2 exit $?"; tail -5 "$2.log"; fail=1; }
}
cont c1 1; cont c2 2; cont c3 3
dem 1 d1 1; dem 1 d2 2; dem 2 e1 1; dem 2 e2 2
python3 - <<'PY' || fail=1
import csv
def curve(d):
    skip = ("wall_time_s", "dem_s_max", "dem_s_mean", "imbalance", "particle_steps_per_s")
    return [{k: v for k, v in r.items() if k not in skip}
            for r in csv.DictReader(l for l in open(d + "/curve.csv") if l[:1] != "#")]
for ref, other in [("c1", "c2"), ("c1", "c3"), ("d1", "d2"), ("e1", "e2")]:
    a, b = curve(ref), curve(other)
    assert len(a) >= 1 and len(a) == len(b), (ref, other, len(a), len(b))
    for i, (x, y) in enumerate(zip(a, b)):
        assert x == y, (ref, other, "row", i, {k: (x[k], y[k]) for k in x if x[k] != y[k]})
    print("ok   %s = %s: curve.csv identical (%d rows)" % (other, ref, len(a)))
PY
exit $fail
