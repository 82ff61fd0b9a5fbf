#!/usr/bin/env bash
# Restarts as a new user does them (issue 19). Guards against:
#  1. fe2 FILE --restart DIR writing into the .prm's Output/Directory (it had
#     overwritten another run's results): the restart writes into DIR, the
#     .prm's directory (here "decoy") is never created.
#  2. a restart of a finished run rewriting summary.json with doubled counts
#     (steps 4 and newton_iterations 12 where the run had 2 and 6): it exits 0
#     saying "already finished" and leaves every file byte for byte.
#  3. the summary.json dem block of a restarted DEM run counting only the
#     last invocation (360 trials instead of 648): trials, steps and warnings
#     of a run stopped after one step and restarted equal the uninterrupted
#     run's (integers: exact); preparations too.
#  4. a bad checkpoint (missing, truncated, other parameters) being found only
#     after the set-up: exit 2 naming the file, no output directory made.
# Quantities: summary.json without its wall times and provenance, curve.csv without the
# timing columns. Reference: the same run uninterrupted (same rank count: the
# restart is exact, regression/fe2_restart, regression/fe2_dem_restart).
# Usage: fe2_restart_faults.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
cont() { # OUT-ARGS...: the continuum footing, 4 steps with self weight
  "$bin/fe2" "$src/examples/footing/footing_continuum.prm" \
    --set "Loading/Maximum settlement=0.002" --set "Loading/Self weight=true" \
    --set "Macro/Finite element degree=1" --set "Macro/Quadrature=full" --set "Output/Write fields=false" "$@"
}
cont --output full > full.log 2>&1 || { echo "FAIL uninterrupted run"; tail -5 full.log; exit 1; }
cont --output split --set "Output/Stop after steps=2" > split.a.log 2>&1 \
  || { echo "FAIL stopped run"; tail -5 split.a.log; fail=1; }
# 1. the restart names only DIR; the .prm (here its --set) says "decoy"
cont --set "Output/Directory=decoy" --restart split > split.b.log 2>&1 \
  || { echo "FAIL restart"; tail -5 split.b.log; fail=1; }
if [ -e decoy ]; then echo "FAIL 1: the restart wrote into the .prm's Output/Directory"; fail=1
else echo "ok   1: fe2 --restart split wrote into split, not into Output/Directory"; fi
# 2. a finished run restarted: nothing rewritten
sums() { (cd full && md5sum curve.csv summary.json checkpoint.h5 histories.h5 used.prm); }
before=$(sums)
sleep 1
cont --restart full > again.log 2>&1; rc=$?
if [ $rc -ne 0 ] || ! grep -q "already finished" again.log || [ "$(sums)" != "$before" ]; then
  echo "FAIL 2: restart of a finished run: exit $rc, files changed: $( [ "$(sums)" != "$before" ] && echo yes || echo no)"
  cat again.log; fail=1
else echo "ok   2: restart of a finished run: exit 0, 'already finished', every file unchanged"; fi
# 4. bad checkpoints: exit 2 before any work, naming the file
mkdir -p trunc
head -c 5000 full/checkpoint.h5 > trunc/checkpoint.h5
for d in trunc missing; do
  cont --output "o_$d" --restart "$d" > "$d.log" 2>&1; rc=$?
  if [ $rc -ne 2 ] || ! grep -q "checkpoint file $d/checkpoint.h5" "$d.log" || [ -e "o_$d" ]; then
    echo "FAIL 4: $d checkpoint: exit $rc"; cat "$d.log"; fail=1
  else echo "ok   4: $d checkpoint: exit 2, $(head -1 "$d.log" | cut -c1-120)"; fi
done
cont --output o_other --restart split --set "Material/Cohesion=1234" > other.log 2>&1; rc=$?
if [ $rc -ne 2 ] || ! grep -q "written with other parameters.*Cohesion" other.log || [ -e o_other ]; then
  echo "FAIL 4: other parameters: exit $rc"; cat other.log; fail=1
else echo "ok   4: checkpoint of other parameters: exit 2 naming the entry"; fi

# 3. DEM: the footing smoke configuration cut to 2 steps, 1 rank, 60-sphere cells
dem() {
  "$bin/fe2" "$src/examples/footing/footing_fe2.prm" \
    --set "Loading/Maximum settlement=0.001" --set "Loading/Initial step=0.5" \
    --set "Loading/Maximum step=0.5" --set "Macro/Cells beside footing=2" \
    --set "Macro/Cells in depth=2" --set "Output/Write fields=false" \
    --set "Micro/Number of spheres=60" "$@"
}
dem --output dfull > dfull.log 2>&1 || { echo "FAIL DEM uninterrupted"; tail -5 dfull.log; exit 1; }
dem --output dsplit --set "Output/Stop after steps=1" > dsplit.a.log 2>&1 \
  || { echo "FAIL DEM stopped run"; tail -5 dsplit.a.log; fail=1; }
dem --restart dsplit > dsplit.b.log 2>&1 || { echo "FAIL DEM restart"; tail -5 dsplit.b.log; fail=1; }
python3 - <<'PY' || fail=1
import csv, json
timing = {"wall_time_s", "dem_s_max", "dem_s_mean", "imbalance", "particle_steps_per_s",
          "weight_imbalance_before", "weight_imbalance_after", "weight_cell_max"}
def summary(d):
    j = json.load(open(d + "/summary.json"))
    for k in ["wall_time_s", "wall_time_split_s", "provenance"]:
        j.pop(k)
    for k in [] if "dem" not in j else ["seconds_all_ranks", "seconds_max_rank", "particle_steps_per_s_per_rank",
              "preparation_s_max_rank", "template_s", "imbalance_max",
              "imbalance_weighted_mean", "repartition_s_max_rank"]:
        j["dem"].pop(k, None)
    if "envelope" in j:
        j["envelope"].pop("seconds", None)  # the calibration's wall time
    return j
def curve(d):
    return [{k: v for k, v in r.items() if k not in timing} for r in csv.DictReader(l for l in open(d + "/curve.csv") if l[:1] != "#")]
for ref, got, what in [("full", "split", "continuum"), ("dfull", "dsplit", "DEM")]:
    a, b = summary(ref), summary(got)
    assert a == b, (what, {k: (a[k], b.get(k)) for k in a if a[k] != b.get(k)})
    assert curve(ref) == curve(got), what
    extra = ""
    if "dem" in a:
        extra = ": dem trials %d, steps %d, warnings %d" % (a["dem"]["trials"], a["dem"]["steps"], a["dem"]["warnings"])
    print("ok   3: %s restart: summary.json (%d members) and curve.csv equal the uninterrupted run's%s"
          % (what, len(a), extra))
PY
exit $fail
