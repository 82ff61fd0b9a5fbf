#!/usr/bin/env bash
# A suction stage (Loading/Type = suction change) with quasi-static explicit
# dynamics and a motion hold finds the collapse by wetting (issue #24): the
# 3 m vertical cut of examples/slope/slope_wetting_linear.prm (c' = 0,
# phi' = psi = 30 deg, p_s(s) = s / 2, S_r(s) from its retention table), on
# its coarse mesh (Global refinements = 0: 128 Q2 cells, 1 rank), gravity to 1
# then 100 kPa -> 0 in steps of 0.01 (1 kPa), 100 time steps per step, hold to
# Macro/Explicit tolerance = 5e-3 and Macro/Explicit motion tolerance = 0.1.
# Quantity: the failure suction s_f (summary.json suction_change.
#   failure_suction_Pa), the last suction at which the cut was at rest.
# References: (1) the same mesh with Newton (the program's verified solver):
#   26.5 kPa in steps of 0.5 kPa (docs/fe2.md "Suction change", test
#   verification/fe2_wetting_vertical_cut); (2) the suction s_c = 27.43 kPa
#   at which Chen's (1975) log-spiral bound N_s c(s) / gamma(s) equals H
#   (fe2's summary "analytic", checked against an independent computation in
#   fe2_wetting_vertical_cut).
# Asserted:
#   - limit_kind collapse, found because the step after it did not come to
#     rest ("did not come to rest" in limit_description: the runaway marks the
#     collapse, StageResult::did_not_rest), and the stage stopped there (the
#     curve's last suction row is one step below s_f);
#   - |s_f - 26.5 kPa| <= 2 kPa (one explicit step of 1 kPa plus one Newton
#     step of 0.5 kPa and 0.5 kPa for the two strategies' different paths);
#   - |s_f / s_c - 1| <= 8 % (the coarse mesh stands 3.4 % beyond the bound
#     with Newton, and one step);
#   - every step before the runaway ended at rest: motion_ratio <= 0.1 in
#     every suction row but the last.
# Usage: fe2_wetting_explicit_collapse.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
prm="$src/examples/slope/slope_wetting_linear.prm"
"$bin/fe2" "$prm" --output ex --set "Output/Write fields=false" --set "Output/Histories=false" \
  --set "Macro/Global refinements=0" --set "Macro/Solution strategy=explicit" \
  --set "Macro/Explicit substeps=100" --set "Macro/Explicit tolerance=5e-3" \
  --set "Macro/Explicit hold substeps=2000" --set "Macro/Explicit motion tolerance=0.1" \
  --set "Loading/Initial step=0.01" --set "Loading/Maximum step=0.01" \
  --set "Loading/Minimum step=0.01" > ex.log 2>&1 \
  || { echo "FAIL run"; tail -5 ex.log; exit 1; }
grep "failure suction\|did not come to rest" ex.log | head -3
python3 - <<'PY'
import csv, json, sys
r = json.load(open("ex/summary.json"))
rows = [x for x in csv.DictReader(l for l in open("ex/curve.csv") if not l.startswith("#"))
        if x["stage"] == "suction"]
sf = r["suction_change"]["failure_suction_Pa"]
sc = r["analytic"]
print("explicit: %s, failure suction %.1f Pa (Newton 26500, bound s_c %.1f Pa: %+.3f); %s"
      % (r["limit_kind"], sf, sc, sf / sc - 1, r["limit_description"][:160]))
fail = 0
if r["limit_kind"] != "collapse": print("FAIL no collapse"); fail = 1
if "did not come to rest" not in r["limit_description"]:
    print("FAIL the collapse was not found from the runaway"); fail = 1
if abs(sf - 26.5e3) > 2e3: print("FAIL failure suction vs Newton's 26.5 kPa"); fail = 1
if abs(sf / sc - 1) > 0.08: print("FAIL failure suction vs the bound"); fail = 1
last = float(rows[-1]["suction_Pa"])
if abs(last - (sf - 1e3)) > 1.0:
    print("FAIL the stage did not stop at the step after the failure (last row %.1f Pa)" % last); fail = 1
worst = max(float(x["motion_ratio"]) for x in rows[:-1])
print("largest motion_ratio before the runaway %.3f, of the runaway %.1f"
      % (worst, float(rows[-1]["motion_ratio"])))
if worst > 0.1: print("FAIL a step before the runaway did not end at rest"); fail = 1
sys.exit(fail)
PY
