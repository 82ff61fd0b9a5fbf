#!/usr/bin/env bash
# Quasi-static explicit dynamics (Macro/Solution strategy = explicit) is
# quasi-static. The footing of examples/footing/footing_fe2.prm (18 Q2 cells,
# 2 ranks) on the perfectly plastic Mohr-Coulomb continuum at the cells'
# envelope (phi = psi = 38.04 deg, c' = 939 Pa), pushed 1 cm in four 2.5 mm
# load steps of N time steps each.
# Asserted (references: quasi-statics itself, and the Newton solution):
#   - at N = 400, kinetic energy / external work <= 1e-3 at every load step
#     (curve.csv kinetic_energy_ratio) and every step in equilibrium to 0.5 %
#     of the load scale (residual_ratio: inertia and damping forces);
#   - halving the loading rate (N = 200 -> 400) changes the pressure at 5, 7.5
#     and 10 mm by less than 2 % (at the first step, 2.5 mm, the slower run is
#     3 % lower: the start of a ramp is the least quasi-static);
#   - the N = 400 curve lies within 3 % of Newton (tolerance 1e-8, the same
#     load steps) at 5, 7.5 and 10 mm.
# Measured Dec 19: N = 400 largest kinetic ratio 5.7e-4, largest
# out-of-balance 0.37 %; N = 200 -> 400 moves the curve by 0.75 / 0.15 /
# 0.12 %; N = 400 within 0.5 % of Newton. 11 and 18 s.
# And a bad input: Macro/Explicit mass safety = 1 (the Gershgorin bound of
# the central-difference step is only marginal there) is refused before any
# work with exit 2, naming the entry.
# Guards against a mass scaling or damping that breaks quasi-statics, and
# against a time step that is not stable.
# Usage: fe2_explicit_quasi_static.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
common=(--set "Coupling/Fidelity=material" --set "Material/Cohesion=938.9"
        --set "Material/Friction angle=38.04" --set "Material/Dilatancy angle=38.04"
        --set "Loading/Maximum settlement=0.01" --set "Loading/Stop at peak=false"
        --set "Loading/Initial step=0.25" --set "Loading/Maximum step=0.25"
        --set "Loading/Minimum step=0.25"
        --set "Output/Output every=0" --set "Output/Write fields=false"
        --set "Output/Histories=false")
run() { # name extra...
  local name=$1; shift
  mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" --output "$name" \
    "${common[@]}" "$@" > "$name.txt" 2>&1
}
run ref --set "Macro/Newton tolerance=1e-8" --set "Macro/Newton noise tolerance=0" \
  --set "Macro/Max Newton iterations=40" || { echo "FAIL fe2 (newton) exit $?"; tail -20 ref.txt; exit 1; }
for n in 200 400; do
  run "ex_$n" --set "Macro/Solution strategy=explicit" --set "Macro/Explicit substeps=$n" \
    || { echo "FAIL fe2 (explicit $n) exit $?"; tail -20 "ex_$n.txt"; exit 1; }
done
fail=0
run bad --set "Macro/Solution strategy=explicit" --set "Macro/Explicit mass safety=1"
rc=$?
if [ $rc -ne 2 ] || ! grep -q "Explicit mass safety" bad.txt || [ -e bad/curve.csv ]; then
  echo "FAIL mass safety 1: exit $rc (want 2, the entry named, no curve.csv)"; cat bad.txt; fail=1
else
  echo "ok   Explicit mass safety = 1 refused before any work (exit 2, entry named)"
fi
python3 - <<'PY' || fail=1
import csv, sys
def curve(d):
    return [r for r in csv.DictReader(l for l in open(f"{d}/curve.csv") if l[:1] != "#") if r["stage"] == "footing"]
def at(rows, s):
    for r in rows:
        if abs(float(r["settlement_m"]) - s) < 1e-9:
            return float(r["pressure_Pa"])
    raise SystemExit(f"FAIL no row at settlement {s}")
ref, a, b = curve("ref"), curve("ex_200"), curve("ex_400")
marks = [0.005, 0.0075, 0.01]
ok = True
def check(cond, msg):
    global ok
    print(("ok   " if cond else "FAIL ") + msg)
    ok = ok and cond
ke = max(float(r["kinetic_energy_ratio"]) for r in b)
check(ke <= 1e-3, f"N = 400: kinetic energy / external work <= 1e-3 at every step (largest {ke:.3g})")
rr = max(float(r["residual_ratio"]) for r in b)
check(rr <= 5e-3, f"N = 400: every step in equilibrium to 0.5 % of the load scale (largest {rr:.3g})")
d = max(abs(at(a, s) / at(b, s) - 1) for s in marks)
check(d < 0.02, f"halving the loading rate moves the curve by {100*d:.2f} % (< 2 %) from 5 mm on")
e = max(abs(at(b, s) / at(ref, s) - 1) for s in marks)
check(e < 0.03, f"N = 400 within {100*e:.2f} % of Newton (< 3 %)")
for s in [0.0025] + marks:
    print(f"     {s*1e3:.1f} mm: Newton {at(ref, s)/1e3:.1f} kPa, explicit N=200 {at(a, s)/1e3:.1f}, N=400 {at(b, s)/1e3:.1f}")
sys.exit(0 if ok else 1)
PY
exit $fail
