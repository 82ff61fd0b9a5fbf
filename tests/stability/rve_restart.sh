#!/usr/bin/env bash
# rve checkpoints and restarts (issue 19). Guards against a long rve run
# losing all its work when it is killed (it had no checkpoint), against a
# restart that continues differently, and against bad checkpoints being used.
# Setting: a 100-sphere triaxial to 4 % axial strain, dry and wet (pendular
# bridges at s = 10 kPa, table model: the bridges' state and rupture must
# survive the checkpoint), Output/Checkpoint interval = 3000 DEM steps; the
# run is killed (-9) once its first checkpoint.h5 is there and continued with
# rve FILE --restart DIR (no --output: it writes into DIR).
# Quantities and tolerances: history.csv identical to the uninterrupted run's
# (text at the printed 10 digits, bit for bit: micro::CellState restores the
# cell exactly), summary.json identical but for its wall time, speed and provenance; the
# restart starts after at least one history row (work kept), no
# checkpoint.h5 is left at the end. A restart of the finished run exits 0
# saying so and writes nothing; a truncated checkpoint and one of other
# parameters exit 2 naming the file.
# Usage: rve_restart.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
args=(--set "Packing/Number of spheres=100" --set "Output/Progress=false"
      --set "Loading/Target strain=0.04" --set "Output/Checkpoint interval=3000")
wet=(--set "Capillary bridges/Enabled=true" --set "Capillary bridges/Suction=10e3"
     --set "Capillary bridges/Table cache directory=$work/cache")
rve() { "$bin/rve" "$src/examples/rve/triaxial_dry.prm" "${args[@]}" "$@"; }
for case in dry wet; do
  extra=(); [ $case = wet ] && extra=("${wet[@]}")
  rve --output "$case.full" "${extra[@]}" > "$case.full.log" 2>&1 \
    || { echo "FAIL $case uninterrupted"; tail -5 "$case.full.log"; exit 1; }
  [ -e "$case.full/checkpoint.h5" ] && { echo "FAIL $case: checkpoint.h5 left by a finished run"; fail=1; }
  "$bin/rve" "$src/examples/rve/triaxial_dry.prm" "${args[@]}" --output "$case.k" "${extra[@]}" \
    > "$case.k.log" 2>&1 &
  pid=$!
  while [ ! -e "$case.k/checkpoint.h5" ] && kill -0 $pid 2>/dev/null; do sleep 0.02; done
  kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
  [ -e "$case.k/checkpoint.h5" ] || { echo "FAIL $case: no checkpoint before the end"; fail=1; continue; }
  [ -e "$case.k/summary.json" ] && { echo "FAIL $case: killed before the end yet summary.json"; fail=1; }
  rve --restart "$case.k" "${extra[@]}" > "$case.r.log" 2>&1 \
    || { echo "FAIL $case restart"; tail -5 "$case.r.log"; fail=1; continue; }
  rows=$(sed -n 's/.*restart from .* (\([0-9]*\) history rows).*/\1/p' "$case.r.log")
  [ -n "$rows" ] && [ "$rows" -ge 1 ] || { echo "FAIL $case: restart kept no row"; cat "$case.r.log"; fail=1; }
  cmp -s "$case.full/history.csv" "$case.k/history.csv" || { echo "FAIL $case: history.csv differs"; fail=1; }
  [ -e "$case.k/checkpoint.h5" ] && { echo "FAIL $case: checkpoint.h5 left"; fail=1; }
  python3 - "$case" <<'PY' || fail=1
import json, sys
c = sys.argv[1]
def s(d):
    j = json.load(open(d + "/summary.json"))
    for k in ["wall_time", "particle_steps_per_second", "provenance"]: j.pop(k)
    return j
a, b = s(c + ".full"), s(c + ".k")
assert a == b, {k: (a[k], b.get(k)) for k in a if a[k] != b.get(k)}
n = sum(1 for _ in open(c + ".full/history.csv")) - 1
print("ok   %s: killed after the first checkpoint, restarted: history.csv (%d rows) identical, "
      "summary.json identical (peak q %.6g Pa, %d steps)" % (c, n, a["peak_q"], a["steps"]))
PY
done
# the finished run: nothing to do
sum=$(md5sum dry.k/*)
rve --restart dry.k > fin.log 2>&1; rc=$?
[ $rc -eq 0 ] && grep -q "already finished" fin.log && [ "$(md5sum dry.k/*)" = "$sum" ] \
  && echo "ok   restart of a finished run: exit 0, 'already finished', nothing written" \
  || { echo "FAIL finished restart: exit $rc"; cat fin.log; fail=1; }
# bad checkpoints: a truncated file and one of other parameters
"$bin/rve" "$src/examples/rve/triaxial_dry.prm" "${args[@]}" --output bad > bad.log 2>&1 &
pid=$!
while [ ! -e bad/checkpoint.h5 ] && kill -0 $pid 2>/dev/null; do sleep 0.02; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
mkdir -p trunc; head -c 3000 bad/checkpoint.h5 > trunc/checkpoint.h5
rve --restart trunc > trunc.log 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "trunc/checkpoint.h5" trunc.log \
  && echo "ok   truncated checkpoint: exit 2, $(head -1 trunc.log)" || { echo "FAIL truncated: exit $rc"; cat trunc.log; fail=1; }
rve --restart bad --set "Material/Friction angle=20" > other.log 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "other parameters" other.log \
  && echo "ok   checkpoint of other parameters: exit 2" || { echo "FAIL other parameters: exit $rc"; cat other.log; fail=1; }
exit $fail
