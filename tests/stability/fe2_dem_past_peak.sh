#!/usr/bin/env bash
# Hard case: an FE² footing with DEM points pushed through the settlement
# where Newton stalls. examples/footing/footing_fe2.prm as it is (18 Q2 cells,
# 72 Gauss points, each a periodic cell of 150 dense dry spheres), 2 ranks,
# IMPL-EX (Macro/Solution strategy = impl-ex) in fixed 2 mm steps to 12 cm.
# Newton stalls on this problem at 7-10 cm once edge points soften
# (docs/notes/2026-12-18-past-the-stall.md); IMPL-EX has no iteration to
# stall in. Measured Dec 19 (docs/notes/2026-12-19-past-the-peak.md): 447 kPa
# at 12 cm, still rising at this step size, out-of-balance 4.7-9.6 % of the
# load scale per step. On the prm's FIRE relaxation (Dec 25,
# docs/notes/2026-12-25-main-job-on-fire.md): 447.3 kPa at 12 cm, at most 9.8 %
# (damping on the same build: 448.1 kPa, at most 11.1 %; the curves within
# 0.99 % mean / 3.2 % max; 0.38 of damping's DEM steps).
# Asserted:
#   - the run reaches the end of its ramp, every value of curve.csv finite;
#   - every step leaves at most 15 % of the load scale out of balance
#     (bounded: a step wrecked by a cell that lost all its contacts leaves
#     ~94 %, see the note);
#   - the headline is honest: the failure detection's verdict, read again here
#     from curve.csv by its rule (macro/limit_detection.h: a fall of more than
#     Limit drop 2 % plus the two steps' out-of-balance after the largest
#     pressure is a peak; a 2 cm plateau within +-1 %; else none), is
#     summary.json's limit_kind, and limit_pressure_Pa and
#     relative_error are written exactly when a limit was found;
#   - the envelope is the cells' own (Coupling/Envelope = calibrated): the
#     analytic reference uses their plane-strain peak angle (37-40 deg for
#     these dense cells, where Material/Friction angle says 28).
# Guards against a strategy that cannot pass Newton's stall, against a
# blow-up, and against a headline that reports a bound as a capacity.
# Not asserted (not yet reached at this step size, issue 17): a peak with a
# post-peak drop.
# Usage: fe2_dem_past_peak.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" --output out \
  --set "Macro/Solution strategy=impl-ex" \
  --set "Loading/Maximum settlement=0.12" --set "Loading/Stop at peak=false" \
  --set "Loading/Initial step=0.016667" --set "Loading/Maximum step=0.016667" \
  --set "Loading/Minimum step=0.016667" \
  --set "Output/Output every=0" --set "Output/Histories=false" > log.txt 2>&1 \
  || { echo "FAIL fe2 exit $?"; tail -20 log.txt; exit 1; }
python3 - <<'PY'
import csv, json, math, sys
rows = [r for r in csv.DictReader(l for l in open("out/curve.csv") if l[:1] != "#") if r["stage"] == "footing"]
js = json.load(open("out/summary.json"))
ok = True
def check(cond, msg):
    global ok
    print(("ok   " if cond else "FAIL ") + msg)
    ok = ok and cond
check(js["message"] == "end of stage reached", "reached the end of the ramp: " + js["message"])
check(all(math.isfinite(float(v)) for r in rows for k, v in r.items() if k != "stage"),
      "finite curve.csv")
worst = max(float(r["residual_ratio"]) for r in rows)
check(worst <= 0.15, f"every step out of balance by at most 15 % of the load scale (largest {worst:.3g})")
s = [float(r["settlement_m"]) for r in rows]
q = [float(r["pressure_Pa"]) for r in rows]
e = [float(r["residual_ratio"]) for r in rows]
p = q.index(max(q))
if any(q[k] < (0.98 - max(e[p], e[k])) * q[p] for k in range(p + 1, len(q))):
    kind = "peak"
else:
    tail = [v for x, v in zip(s, q) if x >= s[-1] - 0.02 - 1e-12]
    mean = sum(tail) / len(tail)
    kind = "plateau" if s[-1] - s[0] >= 0.02 and all(abs(v - mean) <= 0.01 * mean for v in tail) else "none"
check(js["limit_kind"] == kind, f"limit_kind {js['limit_kind']} is the curve's verdict {kind}: {js['limit_description']}")
found = kind != "none"
check(("limit_pressure_Pa" in js) == found and ("relative_error" in js) == found,
      "limit_pressure_Pa and relative_error written exactly when a limit was found")
phi = js["analytic_friction_angle_deg"]
check(37 < phi < 40, f"analytic reference at the cells' calibrated angle {phi:.2f} deg")
check(js["envelope"]["source"] == "calibrated", "envelope calibrated from the cells")
print(f"     largest {max(q)/1e3:.1f} kPa at {s[p]*100:.1f} cm, end {q[-1]/1e3:.1f} kPa; analytic "
      f"{js['analytic']/1e3:.1f} kPa, at the residual angle {js['analytic_residual']/1e3:.1f} kPa; "
      f"{len(rows)} steps, {js['wall_time_s']:.0f} s")
sys.exit(0 if ok else 1)
PY
