#!/usr/bin/env bash
# A slope's collapse with quasi-static explicit dynamics (issue 17). The
# vertical cut of examples/slope/slope_continuum.prm (3 m high, Q2 reduced,
# Mohr-Coulomb phi = psi = 30 deg, suction stress 20 kPa, 1 rank) under a
# gravity increase in load steps of 0.15 (Initial = Maximum step = 0.05 of
# the maximum factor 3).
# Reference: the same mesh and material with Newton (the program's own
# verified solver, collapse bracketed by its step cuts to the minimum step):
# limit gravity factor 1.6875, displacement rate 66 x its initial value in
# the next step. Chen's log-spiral upper bound at the material's angle is
# 1.571; the coarse mesh (0.75 m cells) stands above it, for both strategies.
# Asserted:
#   - explicit dynamics, 100 time steps per load step and a hold to
#     Macro/Explicit tolerance = 5e-4 (at most 5,000 time steps), finds a
#     collapse (limit_kind collapse in summary.json) within one load step
#     (0.15) of Newton's limit gravity factor;
#   - with a loose hold (5e-3) fe2 warns, naming Macro/Explicit tolerance:
#     the out-of-balance is measured over the whole domain while the
#     mechanism is local, and the slope creeps on "in equilibrium" past its
#     collapse (measured Dec 22: limit at 2.25 with 5e-3, 1.8 with 1e-3, 1.65
#     with 5e-4 and 2e-4); with 5e-4 it does not warn.
# Guards against a hold whose tolerance hides a collapse, and against the
# collapse detection missing the runaway of explicit steps.
# Measured Dec 22: Newton 1.6875; explicit 5e-4: 1.65 (the step to 1.8 ran
# 5,100 time steps and moved 2.0 m). About 3 + 10 s.
# Usage: fe2_explicit_slope_collapse.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
prm="$src/examples/slope/slope_continuum.prm"
common=(--set "Output/Output every=0" --set "Output/Write fields=false")
explicit=(--set "Macro/Solution strategy=explicit" --set "Macro/Explicit substeps=100"
          --set "Macro/Explicit hold substeps=5000")
"$bin/fe2" "$prm" --output newton "${common[@]}" > newton.txt 2>&1 \
  || { echo "FAIL fe2 (newton) exit $?"; tail -20 newton.txt; exit 1; }
"$bin/fe2" "$prm" --output tight "${common[@]}" "${explicit[@]}" \
  --set "Macro/Explicit tolerance=5e-4" > tight.txt 2>&1 \
  || { echo "FAIL fe2 (explicit 5e-4) exit $?"; tail -20 tight.txt; exit 1; }
"$bin/fe2" "$prm" --output loose "${common[@]}" "${explicit[@]}" \
  --set "Macro/Explicit tolerance=5e-3" --set "Loading/Maximum gravity factor=0.3" \
  > loose.txt 2>&1 || { echo "FAIL fe2 (explicit 5e-3) exit $?"; tail -20 loose.txt; exit 1; }
fail=0
if grep -q "warning: Macro/Explicit tolerance" tight.txt; then
  echo "FAIL explicit 5e-4 warns about its tolerance"; fail=1
fi
if grep -q "warning: Macro/Explicit tolerance = 0.005" loose.txt; then
  echo "ok   explicit 5e-3: warned, naming Macro/Explicit tolerance"
else
  echo "FAIL explicit 5e-3: no warning naming Macro/Explicit tolerance"; grep "\[fe2\]" loose.txt; fail=1
fi
python3 - <<'PY' || fail=1
import json, sys
n, e = (json.load(open(d + "/summary.json")) for d in ("newton", "tight"))
ok = True
for name, j in (("newton", n), ("explicit 5e-4", e)):
    if j["limit_kind"] != "collapse":
        print("FAIL %s: limit_kind %s (%s)" % (name, j["limit_kind"], j["limit_description"]))
        ok = False
if ok:
    ln, le = n["limit_gravity_factor"], e["limit_gravity_factor"]
    if abs(le - ln) <= 0.15 + 1e-9:
        print("ok   collapse: explicit 5e-4 at %.4g, Newton at %.4g (one load step is 0.15)" % (le, ln))
    else:
        print("FAIL collapse: explicit 5e-4 at %.4g, Newton at %.4g: more than one load step (0.15) apart" % (le, ln))
        ok = False
sys.exit(0 if ok else 1)
PY
exit $fail
