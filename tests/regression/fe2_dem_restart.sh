#!/usr/bin/env bash
# Restart of a DEM run equals the uninterrupted run (issue 6). Setting: the
# footing smoke configuration of fe2_dem_footing_smoke.sh (footing_fe2.prm,
# Fidelity = full, 8 cells, 32 DEM cells of 150 spheres) shortened to two
# footing steps of 0.5 mm; the restarted run stops after the first step
# (Output/Stop after steps = 1) and continues with fe2 --restart, so the
# second footing step runs on DEM cells read back from checkpoint.h5
# (micro::CellState of every cell, coupling/cell_state_io) that have already
# been loaded once (springs, sliding contacts, stretched bridges).
# Quantity: every deterministic column of curve.csv (all but wall_time_s and
# the DEM timing columns dem_s_max, dem_s_mean, imbalance,
# particle_steps_per_s, weight_*), and summary.json's pressures, steps and
# Newton iterations. Reference: the same run
# uninterrupted. Tolerances: identical text (bit for bit at the printed 10
# digits) on the same rank count (2), dry and wet (s = 100 kPa: the capillary
# bridges, their existence flags and rupture gaps, must survive the
# checkpoint); a 2-rank checkpoint continued on 1 rank: relative 2e-4 (another
# partition changes the summation order of assembly and MUMPS at round-off;
# in a loaded step that can move a cell's relaxation stop by one check
# interval (dem_steps differ: 48413 vs 48355 measured), and the stress of a
# cell relaxed to the unbalanced ratio 1e-3 is only defined to that level:
# measured 1.9e-5 on the reaction; a partition-dependent seed, rotation or
# preparation differs by 1e-3 or more, mpi/fe2_dem_ranks).
# Usage: fe2_dem_restart.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
prm="$src/examples/footing/footing_fe2.prm"
run() { # NP OUT [args]
  local np=$1 out=$2; shift 2
  mpiexec -n "$np" --oversubscribe "$bin/fe2" "$prm" --output "$out" \
    --set "Loading/Maximum settlement=0.001" --set "Loading/Initial step=0.5" \
    --set "Loading/Maximum step=0.5" --set "Macro/Cells beside footing=2" \
    --set "Macro/Cells in depth=2" --set "Output/Write fields=false" "$@"
}
wet=(--set "Capillary bridges/Enabled=true" --set "Loading/Suction=100e3")
fail=0
for case in dry wet; do
  extra=()
  [ "$case" = wet ] && extra=("${wet[@]}")
  run 2 "$case.full" "${extra[@]}" > "$case.full.log" 2>&1 \
    || { echo "FAIL $case uninterrupted run exit $?"; tail -20 "$case.full.log"; exit 1; }
  run 2 "$case.split" "${extra[@]}" --set "Output/Stop after steps=1" > "$case.a.log" 2>&1 \
    || { echo "FAIL $case run stopped after 1 step"; tail -5 "$case.a.log"; fail=1; }
  grep -q "continue with fe2 --restart" "$case.a.log" || { echo "FAIL $case: no stop message"; fail=1; }
  # continued into another directory: the checkpoint after 1 step stays for the 1-rank case
  run 2 "$case.cont" "${extra[@]}" --restart "$case.split" > "$case.b.log" 2>&1 \
    || { echo "FAIL $case restart exit $?"; tail -5 "$case.b.log"; fail=1; }
done
# the 2-rank checkpoint after 1 step continued on 1 rank
run 1 dry.r1b --restart dry.split > dry.r1.b.log 2>&1 || { echo "FAIL 1-rank restart"; tail -5 dry.r1.b.log; fail=1; }
python3 - <<'PY' || fail=1
import csv, json
timing = {"wall_time_s", "dem_s_max", "dem_s_mean", "imbalance", "particle_steps_per_s",
          "weight_imbalance_before", "weight_imbalance_after", "weight_cell_max"}
def curve(d):
    return [{k: v for k, v in r.items() if k not in timing} for r in csv.DictReader(l for l in open(d + "/curve.csv") if l[:1] != "#")]
keys = ["peak_pressure_Pa", "limit_reaction", "settlement_at_end_m", "steps", "newton_iterations"]
dem_keys = ["trials", "steps", "warnings"]
def summary(d):
    j = json.load(open(d + "/summary.json"))
    return {k: j[k] for k in keys}, {k: j["dem"][k] for k in dem_keys}, j
for case in ["dry", "wet"]:
    ref, got = curve(case + ".full"), curve(case + ".cont")
    assert len(ref) == 2 and ref[0]["stage"] == "footing" and ref[1]["stage"] == "footing", ref
    assert got == ref, (case, got, ref)
    s_ref, d_ref, j = summary(case + ".full")
    s_got, d_got, _ = summary(case + ".cont")
    assert s_got == s_ref, (case, s_got, s_ref)
    assert j["dem"]["wet"] == (case == "wet"), j["dem"]
    # the analytic value takes the cells' calibrated envelope (c' = the dry fit's
    # intercept) plus, wet, the cells' own suction stress: c larger wet than c'
    c_prime = j["envelope"]["cohesion_Pa"]
    assert j["envelope"]["source"] == "calibrated", j["envelope"]
    assert (j["analytic_cohesion_Pa"] > c_prime) == (case == "wet"), (j["analytic_cohesion_Pa"], c_prime)
    assert j["analytic_cohesion_Pa"] >= c_prime, (j["analytic_cohesion_Pa"], c_prime)
    print("ok   %s: restart after footing step 1 on 2 ranks: curve.csv (%d rows, %d columns "
          "compared) and summary.json identical; footing step 2 %s Pa, %s Newton iterations, "
          "%s DEM trials" % (case, len(ref), len(ref[0]), ref[1]["pressure_Pa"],
                             ref[1]["newton_iterations"], ref[1]["dem_trials"]))
ref = curve("dry.full"); got = curve("dry.r1b")
assert len(got) == len(ref)
worst = 0.0
for a, b in zip(got, ref):
    for k in a:
        if k == "stage": assert a[k] == b[k]; continue
        if k == "dem_trials" or k == "dem_steps": continue  # Newton iterations may differ
        # the residual left at the accepted iterate is a difference of nearly equal
        # forces: its relative round-off between rank counts is not bounded by the
        # solution's (it is compared exactly on the same rank count above)
        if k == "residual_ratio": continue
        x, y = float(a[k]), float(b[k])
        worst = max(worst, abs(x - y) / abs(y) if y else abs(x))
print("     2-rank checkpoint continued on 1 rank: max relative difference %.2g" % worst)
assert worst < 2e-4, worst
PY
exit $fail
