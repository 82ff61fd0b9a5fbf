#!/usr/bin/env bash
# IMPL-EX (Macro/Solution strategy = impl-ex) converges in the step size.
# Quantity: the footing pressure at settlements of 0.8, 1.6, 2.4, 3.2, 4 cm on the
# mesh of examples/footing/footing_fe2.prm (18 Q2 cells, reduced
# integration, 2 ranks) with the perfectly plastic Mohr-Coulomb continuum
# (phi = psi = 38.04 deg, c' = 939 Pa: the footing cells' calibrated
# plane-strain envelope) under the 10 kPa surcharge.
# Reference: Newton to a relative residual of 1e-8 with 0.5 mm steps (Newton
# converges on this perfectly plastic model; the reference is independent of
# its step to well below the errors measured here).
# Asserted: with fixed steps of 4, 2 and 1 mm the largest relative error
# falls with every halving (ratio > 1.05), the pressure lies above Newton's
# (the committed tangent of a perfectly plastic point is its elastic one, too
# stiff, so the interior lags behind the footing), and the largest
# out-of-balance force per step (curve.csv residual_ratio, carried into the
# next step) falls with the step too.
# Measured Dec 19: largest errors 35.2 / 30.9 / 26.6 % (at 4 cm), ratios
# 1.14 and 1.16; out-of-balance 13.2 / 11.1 / 8.9 %. IMPL-EX with the
# committed tangent converges, but slowly, on a perfectly plastic continuum:
# use Newton there (docs/notes/2026-12-19-past-the-peak.md). On the DEM
# footing, whose micromechanical tangent is much closer to the cells'
# response, the ratio is 1.8 (first order).
# Guards against an IMPL-EX that does not carry its out-of-balance force
# (its error then does not fall with the step) or drifts.
# Usage: fe2_impl_ex_convergence.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
common=(--set "Coupling/Fidelity=material" --set "Material/Cohesion=938.9"
        --set "Material/Friction angle=38.04" --set "Material/Dilatancy angle=38.04"
        --set "Loading/Maximum settlement=0.04" --set "Loading/Stop at peak=false"
        --set "Output/Output every=0" --set "Output/Write fields=false"
        --set "Output/Histories=false")
run() { # name strategy step[m] extra...
  local name=$1 strategy=$2 h=$3; shift 3
  local f; f=$(python3 -c "print($h / 0.04)")
  mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" --output "$name" \
    "${common[@]}" --set "Macro/Solution strategy=$strategy" \
    --set "Loading/Initial step=$f" --set "Loading/Maximum step=$f" --set "Loading/Minimum step=$f" \
    "$@" > "$name.txt" 2>&1 || { echo "FAIL fe2 ($name) exit $?"; tail -20 "$name.txt"; exit 1; }
}
run ref newton 0.0005 --set "Macro/Newton tolerance=1e-8" --set "Macro/Newton noise tolerance=0" \
  --set "Macro/Max Newton iterations=40"
for h in 0.004 0.002 0.001; do run "ix_$h" impl-ex "$h"; done
python3 - <<'PY'
import csv, sys
def curve(d):
    return [r for r in csv.DictReader(l for l in open(f"{d}/curve.csv") if l[:1] != "#") if r["stage"] == "footing"]
def at(rows, s):
    for r in rows:
        if abs(float(r["settlement_m"]) - s) < 1e-9:
            return float(r["pressure_Pa"])
    raise SystemExit(f"FAIL no row at settlement {s}")
ref = curve("ref")
marks = [0.008, 0.016, 0.024, 0.032, 0.04]
ok = True
errs, ratios = [], []
for h in ["0.004", "0.002", "0.001"]:
    rows = curve("ix_" + h)
    e = max(abs(at(rows, s) / at(ref, s) - 1) for s in marks)
    r = max(float(x["residual_ratio"]) for x in rows)
    errs.append(e); ratios.append(r)
    print(f"step {float(h)*1e3:.0f} mm: largest error {100*e:.3f} %, largest out-of-balance {r:.3g}")
for k in range(2):
    f = errs[k] / errs[k + 1]
    good = f > 1.05
    print(("ok   " if good else "FAIL ") + f"error ratio on halving {f:.2f} (> 1.05)")
    ok = ok and good
above = all(at(curve("ix_" + h), s) > at(ref, s) for h in ["0.004", "0.002", "0.001"] for s in marks)
print(("ok   " if above else "FAIL ") + "IMPL-EX lies above Newton at every mark (too stiff a tangent)")
ok = ok and above
good = ratios[0] > ratios[1] > ratios[2]
print(("ok   " if good else "FAIL ") + "the out-of-balance falls with the step: " +
      ", ".join(f"{r:.3g}" for r in ratios))
ok = ok and good
sys.exit(0 if ok else 1)
PY
