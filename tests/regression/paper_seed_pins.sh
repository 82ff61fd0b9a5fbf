#!/usr/bin/env bash
# Regression pins of the 500-sphere study reproduction (docs/paper/report.md).
# Runs seed 1 of three of its cases (examples/paper/run.sh --cases, 500
# spheres: the periodic dry triaxial and simple shear at 10 kPa, the wet wall
# triaxial at 10 kPa confinement and 10 kPa suction; ~30 s of one core) and
# checks each quantity against the committed docs/paper/results.json, which
# holds that quantity for every seed of the last full run: the value must lie
# in the 95 % prediction interval of one new seed,
#   mean +- t(0.975, n - 1) s sqrt(1 + 1/n)
# (n seeds, s their standard deviation). Quantities: the limit-state friction
# angle of the triaxial (uncorrected) and of the simple shear (uncorrected and
# with the Mohr-Coulomb, Matsuoka-Nakai and Lade-Duncan corrections of the
# rve, summary.json lode_limit_states), the wet case's initial S_r, its
# effective (sigma + s chi + B) limit-state angle and its overlapping menisci.
# A change of the DEM, the bridges or the limit-state logic that moves one of
# them beyond the seed scatter fails here; regenerate docs/paper with run.sh
# when such a change is meant.
# Usage: paper_seed_pins.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
ref="$src/docs/paper/results.json"
[ -f "$ref" ] || { echo "FAIL: no $ref"; exit 1; }
if ! "$src/examples/paper/run.sh" --seeds 1 --cases "tx_p_10 ss_p_10 wtx_w_10_10" --no-report \
     --bin "$bin" --out "$work/run" --docs "$work/docs" > "$work/run.log" 2>&1; then
  echo "FAIL: run.sh --cases failed"; tail -20 "$work/run.log"; exit 1
fi
python3 - "$work/run/seed1/cases" "$ref" <<'PY'
import csv, json, math, os, sys
cases, ref = sys.argv[1], json.load(open(sys.argv[2]))
T975 = {2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}
assert ref["spheres"] == 500 and 1 in ref["seeds"], (ref["spheres"], ref["seeds"])
def summary(n):
    return json.load(open(os.path.join(cases, n, "summary.json")))
def row0(n):
    return next(csv.DictReader(l for l in open(os.path.join(cases, n, "history.csv")) if l[:1] != "#"))
lls = lambda n, m, c: summary(n)["lode_limit_states"][m][c]["friction_angle_deg"]
got = {"case/tx_p_10/dry/none/phi_deg": lls("tx_p_10", "stress", "none")}
for c in ("none", "mohr_coulomb", "matsuoka_nakai", "lade_duncan"):
    got["case/ss_p_10/dry/%s/phi_deg" % c] = lls("ss_p_10", "stress", c)
got["case/wtx_w_10_10/effective/none/phi_deg"] = lls("wtx_w_10_10", "effective", "none")
got["case/wtx_w_10_10/Sr0"] = 100 * float(row0("wtx_w_10_10")["Sr"])
got["case/wtx_w_10_10/overlaps0"] = float(row0("wtx_w_10_10")["overlapping_menisci"])
bad = 0
for k, x in got.items():
    v = ref["stats"][k]["values"]
    n = len(v)
    assert n >= 3, "%s: %d seeds in %s" % (k, n, sys.argv[2])
    m = sum(v) / n
    s = math.sqrt(sum((y - m) ** 2 for y in v) / (n - 1))
    h = T975[n - 1] * s * math.sqrt(1 + 1 / n)
    ok = abs(x - m) <= h
    bad += not ok
    print("%-45s %10.5g  interval %.5g +- %.3g (%d seeds)  %s" % (k, x, m, h, n, "ok" if ok else "FAIL"))
sys.exit(1 if bad else 0)
PY
