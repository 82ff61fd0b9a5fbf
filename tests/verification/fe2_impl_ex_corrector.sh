#!/usr/bin/env bash
# The IMPL-EX corrector (Macro/IMPL-EX iterations > 1) converges to the
# implicit solution, and Anderson mixing (Macro/IMPL-EX acceleration) gets
# there in fewer evaluations.
# Problem: the footing mesh of examples/footing/footing_fe2.prm (18 Q2 cells,
# reduced integration, 2 ranks) with the perfectly plastic Mohr-Coulomb
# continuum at the footing cells' calibrated plane-strain envelope (phi = psi
# = 38.04 deg, c' = 939 Pa), 10 kPa surcharge, fixed 2 mm steps to 2 cm.
# Reference: Newton (relative residual 1e-8) with the same 2 mm steps: the
# corrector iterates to the same backward-Euler equilibrium of each step, so
# its pressures must agree to within what the tolerance leaves (0.1 % of the
# load scale out of balance): asserted 1 % at 0.4, 0.8, ..., 2 cm.
# Asserted: with acceleration 4 (to 2 cm) and with the plain corrector
# (acceleration 0, the first step only: it does not reach the tolerance of
# the second within 100 iterations) every step ends in equilibrium to IMPL-EX
# tolerance = 1e-3 (curve.csv residual_ratio) and the pressures lie within
# 1 % of Newton's; on the first step acceleration 4 needs at most 0.7 x the
# plain corrector's evaluations (curve.csv newton_iterations). Measured
# Dec 22: 21 against 72 evaluations, 26-37 per step after it, largest
# difference from Newton 0.1 %. The committed matrix of a point at
# the envelope is its elastic one, so the plain corrector is the slow
# initial-stiffness iteration there.
# Guards against a corrector that stops short of its tolerance, a mixing that
# converges to another state than the equilibrium, and a mixing that costs
# more than it saves.
# Usage: fe2_impl_ex_corrector.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
f=0.1 # 2 mm of the 2 cm ramp
common=(--set "Coupling/Fidelity=material" --set "Material/Cohesion=938.9"
        --set "Material/Friction angle=38.04" --set "Material/Dilatancy angle=38.04"
        --set "Loading/Maximum settlement=0.02" --set "Loading/Stop at peak=false"
        --set "Loading/Initial step=$f" --set "Loading/Maximum step=$f" --set "Loading/Minimum step=$f"
        --set "Output/Output every=0" --set "Output/Write fields=false"
        --set "Output/Histories=false")
run() { # name extra...
  local name=$1; shift
  mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" --output "$name" \
    "${common[@]}" "$@" > "$name.txt" 2>&1 || { echo "FAIL fe2 ($name) exit $?"; tail -20 "$name.txt"; exit 1; }
}
run ref --set "Macro/Newton tolerance=1e-8" --set "Macro/Newton noise tolerance=0" \
  --set "Macro/Max Newton iterations=40"
corrector=(--set "Macro/Solution strategy=impl-ex" --set "Macro/IMPL-EX iterations=100"
           --set "Macro/IMPL-EX tolerance=1e-3")
run acc_4 "${corrector[@]}" --set "Macro/IMPL-EX acceleration=4"
# the plain corrector: the first 2 mm step only (it fails the second within
# 100 iterations)
run acc_0 "${corrector[@]}" --set "Macro/IMPL-EX acceleration=0" \
  --set "Loading/Maximum settlement=0.002" --set "Loading/Initial step=1" \
  --set "Loading/Maximum step=1" --set "Loading/Minimum step=1"
python3 - <<'PY'
import csv, json, sys
def curve(d):
    return [r for r in csv.DictReader(l for l in open(f"{d}/curve.csv") if l[:1] != "#") if r["stage"] == "footing"]
def at(rows, s):
    for r in rows:
        if abs(float(r["settlement_m"]) - s) < 1e-9:
            return float(r["pressure_Pa"])
    raise SystemExit(f"FAIL no row at settlement {s}")
ok = True
def check(cond, msg):
    global ok
    print(("ok   " if cond else "FAIL ") + msg)
    ok = ok and cond
ref = curve("ref")
marks = [0.004 * k for k in range(1, 6)]
first = {}
for m, marks_m in [("4", marks), ("0", [0.002])]:
    rows = curve("acc_" + m)
    js = json.load(open(f"acc_{m}/summary.json"))
    check(js["message"] == "end of stage reached", f"acceleration {m}: reached its end ({js['message']})")
    worst = max(float(r["residual_ratio"]) for r in rows)
    check(worst <= 1e-3, f"acceleration {m}: every step in equilibrium to 1e-3 (largest {worst:.3g})")
    e = max(abs(at(rows, s) / at(ref, s) - 1) for s in marks_m)
    check(e <= 0.01, f"acceleration {m}: within 1 % of Newton at every mark (largest {100*e:.3f} %)")
    first[m] = int(rows[0]["newton_iterations"])
check(first["4"] <= 0.7 * first["0"],
      f"first step: acceleration 4 needs {first['4']} evaluations, at most 0.7 x the plain corrector's {first['0']}")
sys.exit(0 if ok else 1)
PY
