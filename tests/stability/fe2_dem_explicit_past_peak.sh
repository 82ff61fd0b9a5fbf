#!/usr/bin/env bash
# Hard case: a small FE² footing with DEM points pushed past its peak, in
# equilibrium at every step. examples/footing/footing_fe2.prm on a coarse mesh
# (Cells under footing 1, beside 2, in depth 2: 6 Q2 cells, 24 Gauss points,
# each a periodic cell of 150 dense dry spheres), 2 ranks, quasi-static
# explicit dynamics (Macro/Solution strategy = explicit): 50 time steps per
# 5 mm load step, then the hold (Macro/Explicit tolerance = 0.005) until the
# step's out-of-balance is below 0.5 % of the load scale; to 11 cm.
# Measured Dec 22 (docs/notes/2026-12-22-explicit-past-the-peak.md), to 17.5 cm:
# every step 0.35-0.50 % out of balance, kinetic energy / external work
# <= 2.1e-4, 69-411 time steps per load step, peak 288.8 kPa at 8.5 cm, 245.6
# kPa at 10 cm (-15 %). That was damping relaxation; since Dec 25 the prm's
# cells relax with FIRE at I <= 2e-3 (docs/notes/2026-12-25-main-job-on-fire.md):
# here peak 302.7 kPa at 8.5 cm, -16.8 % after it, kinetic / work <= 2.3e-4
# (damping on the same build: 295.1 kPa at 7.5 cm, -33 %; the curves agree
# within 1-3 % to 7 cm and part past the peak; 0.63 of damping's DEM steps).
# Asserted:
#   - the run reaches the end of its ramp, every value of curve.csv finite;
#   - every step in equilibrium to the hold tolerance, 0.5 % of the load
#     scale (residual_ratio; the reference is static equilibrium itself);
#   - every step quasi-static: kinetic energy / external work <= 1e-3;
#   - the failure detection finds a peak (summary.json limit_kind = peak,
#     limit_pressure_Pa = the largest pressure of the curve) and the curve
#     drops after it by more than 5 %, beyond the detection's own 2 % plus
#     out-of-balance margin;
#   - the peak lies between 3 and 11 cm, where the default mesh has it
#     (8.5-10 cm), not at the first or last step.
# Guards against an unstable explicit step (the masses of DEM points once came
# from a halved tangent: a held step's residual grew from 3.5 to 65 %),
# against a hold that does not restore equilibrium, and against a strategy
# that stalls at the peak.
# Usage: fe2_dem_explicit_past_peak.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" --output out \
  --set "Macro/Cells under footing=1" --set "Macro/Cells beside footing=2" \
  --set "Macro/Cells in depth=2" \
  --set "Macro/Solution strategy=explicit" --set "Macro/Explicit substeps=50" \
  --set "Macro/Explicit tolerance=0.005" --set "Macro/Explicit hold substeps=2000" \
  --set "Coupling/Max relaxation steps=25" --set "Coupling/Tangent without contacts=last" \
  --set "Loading/Maximum settlement=0.11" --set "Loading/Stop at peak=false" \
  --set "Loading/Initial step=0.045455" --set "Loading/Maximum step=0.045455" \
  --set "Loading/Minimum step=0.045455" \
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
s = [float(r["settlement_m"]) for r in rows]
q = [float(r["pressure_Pa"]) for r in rows]
e = [float(r["residual_ratio"]) for r in rows]
kr = [float(r["kinetic_energy_ratio"]) for r in rows]
n = [int(r["newton_iterations"]) for r in rows]
check(max(e) <= 0.005 * (1 + 1e-9),
      f"every step in equilibrium to 0.5 % of the load scale (largest {max(e):.4f})")
check(max(kr) <= 1e-3, f"kinetic energy / external work <= 1e-3 (largest {max(kr):.2e})")
p = q.index(max(q))
check(js["limit_kind"] == "peak", f"limit_kind {js['limit_kind']}: {js['limit_description']}")
check(abs(js.get("limit_pressure_Pa", 0.0) - q[p]) <= 1e-6 * q[p],
      f"limit_pressure_Pa is the curve's largest pressure {q[p]/1e3:.1f} kPa")
drop = 1 - min(q[p + 1:] or [q[p]]) / q[p]
check(drop > 0.05, f"the curve drops {100*drop:.1f} % after its peak (> 5 %)")
check(0.03 <= s[p] <= 0.11 - 1e-9, f"peak at {100*s[p]:.1f} cm, inside (3, 11) cm")
print(f"     {len(rows)} steps, {sum(n)} time steps ({min(n)}-{max(n)} per step), "
      f"{js['wall_time_s']:.0f} s; analytic {js['analytic']/1e3:.1f} kPa at the cells' peak "
      f"angle {js['analytic_friction_angle_deg']:.2f} deg, {js['analytic_residual']/1e3:.1f} kPa "
      f"at the residual one")
sys.exit(0 if ok else 1)
PY
