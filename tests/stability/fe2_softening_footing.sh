#!/usr/bin/env bash
# Hard case: a strip footing on a Mohr-Coulomb soil that softens after its
# peak (phi 38 -> 34.4 deg over an accumulated plastic strain of 0.03,
# Material/Residual friction angle, Softening plastic strain; the strength of
# a step is that of its committed plastic strain). The load passes a peak and
# falls; Newton must stay converged through it. On the mesh of
# examples/footing/footing_fe2.prm (18 Q2 cells, 2 ranks, 10 cm settlement):
#   - the run reaches the end of its ramp, every step converged to the Newton
#     tolerance 2e-3 (no noise acceptance), no NaN;
#   - the curve has a peak and falls by more than 10 % after it (it softens);
#   - its end value is that of the perfectly plastic continuum at the residual
#     angle on the same mesh (the limit of the softening law at large plastic
#     strain; a separate run of the other model), within 3 %.
# Measured Dec 18: peak 458 kPa at 4 cm, 386 kPa at 10 cm, residual model
# 385 kPa.
# Usage: fe2_softening_footing.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
common=(--set "Coupling/Fidelity=material" --set "Material/Cohesion=938.9"
        --set "Macro/Newton noise tolerance=0" --set "Macro/Max Newton iterations=30"
        --set "Loading/Maximum settlement=0.10" --set "Loading/Stop at peak=false"
        --set "Output/Output every=0")
mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" --output soft \
  "${common[@]}" --set "Material/Friction angle=38.04" --set "Material/Dilatancy angle=38.04" \
  --set "Material/Residual friction angle=34.4" --set "Material/Softening plastic strain=0.03" \
  > soft.txt 2>&1 || { echo "FAIL fe2 (softening) exit $?"; tail -20 soft.txt; exit 1; }
mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" --output res \
  "${common[@]}" --set "Material/Friction angle=34.4" --set "Material/Dilatancy angle=34.4" \
  > res.txt 2>&1 || { echo "FAIL fe2 (residual) exit $?"; tail -20 res.txt; exit 1; }
python3 - <<'PY'
import csv, json, math, sys
def curve(d):
    return [r for r in csv.DictReader(l for l in open(f"{d}/curve.csv") if l[:1] != "#") if r["stage"] == "footing"]
soft, res = curve("soft"), curve("res")
js = json.load(open("soft/summary.json"))
ok = True
def check(cond, msg):
    global ok
    print(("ok   " if cond else "FAIL ") + msg)
    ok = ok and cond
check(js["message"] == "end of stage reached", "softening run reached its end: " + js["message"])
worst = max(float(r["residual_ratio"]) for r in soft)
check(worst <= 2e-3 * (1 + 1e-9), f"every step converged (largest residual ratio {worst:.3g} <= 2e-3)")
q = [float(r["pressure_Pa"]) for r in soft]
check(all(math.isfinite(v) for v in q), "finite pressures")
peak = max(q)
check(q[-1] < 0.9 * peak, f"softens: end {q[-1]/1e3:.1f} kPa < 0.9 x peak {peak/1e3:.1f} kPa")
qr = float(res[-1]["pressure_Pa"])
check(abs(q[-1] / qr - 1) < 0.03,
      f"end value {q[-1]/1e3:.1f} kPa within 3 % of the residual-angle model {qr/1e3:.1f} kPa")
sys.exit(0 if ok else 1)
PY
