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
#   - a loose force hold (5e-3) with a motion hold (Macro/Explicit motion
#     tolerance = 0.1: the hold runs until the largest nodal velocity is at
#     most 0.1 of the loading's) finds the collapse within one load step of
#     Newton's as well, without a warning, and stops at the step that did
#     not come to rest ("no rest at load factor" in the output, and no step
#     beyond it in curve.csv); every step before it ends with motion_ratio
#     <= 0.1 (measured Dec 24: 1.65; the step to 1.8 stopped its hold after
#     500 time steps, 5 x the loading's, still at 15.4 times the loading's
#     velocity: a runaway, reported as the collapse before it);
#   - with a loose hold (5e-3) fe2 warns, naming Macro/Explicit tolerance:
#     the out-of-balance is measured over the whole domain while the
#     mechanism is local, and the slope creeps on "in equilibrium" past its
#     collapse (measured Dec 22: limit at 2.25 with 5e-3, 1.8 with 1e-3, 1.65
#     with 5e-4 and 2e-4); with 5e-4 it does not warn.
# Guards against a hold whose tolerance hides a collapse, and against the
# collapse detection missing the runaway of explicit steps.
# Measured Dec 22: Newton 1.6875; explicit 5e-4: 1.65 (the step to 1.8 ran
# 5,100 time steps and moved 2.0 m). About 3 + 10 + 7 s.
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
"$bin/fe2" "$prm" --output motion "${common[@]}" "${explicit[@]}" \
  --set "Macro/Explicit tolerance=5e-3" --set "Macro/Explicit motion tolerance=0.1" \
  > motion.txt 2>&1 || { echo "FAIL fe2 (explicit 5e-3, motion 0.1) exit $?"; tail -20 motion.txt; exit 1; }
"$bin/fe2" "$prm" --output loose "${common[@]}" "${explicit[@]}" \
  --set "Macro/Explicit tolerance=5e-3" --set "Loading/Maximum gravity factor=0.3" \
  > loose.txt 2>&1 || { echo "FAIL fe2 (explicit 5e-3) exit $?"; tail -20 loose.txt; exit 1; }
fail=0
if grep -q "warning: Macro/Explicit tolerance" tight.txt; then
  echo "FAIL explicit 5e-4 warns about its tolerance"; fail=1
fi
if grep -q "warning: Macro/Explicit tolerance" motion.txt; then
  echo "FAIL explicit 5e-3 with a motion hold warns about its tolerance"; fail=1
fi
if grep -q "no rest at load factor" motion.txt; then
  echo "ok   motion hold: stopped at the step that did not come to rest"
else
  echo "FAIL motion hold: no 'no rest at load factor' in the output"; tail -5 motion.txt; fail=1
fi
if grep -q "warning: Macro/Explicit tolerance = 0.005" loose.txt; then
  echo "ok   explicit 5e-3: warned, naming Macro/Explicit tolerance"
else
  echo "FAIL explicit 5e-3: no warning naming Macro/Explicit tolerance"; grep "\[fe2\]" loose.txt; fail=1
fi
python3 - <<'PY' || fail=1
import json, sys
n, e, m = (json.load(open(d + "/summary.json")) for d in ("newton", "tight", "motion"))
ok = True
for name, j in (("newton", n), ("explicit 5e-4", e), ("explicit 5e-3 + motion 0.1", m)):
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
    lm = m["limit_gravity_factor"]
    if abs(lm - ln) <= 0.15 + 1e-9:
        print("ok   collapse: explicit 5e-3 + motion 0.1 at %.4g, Newton at %.4g" % (lm, ln))
    else:
        print("FAIL collapse: explicit 5e-3 + motion 0.1 at %.4g, Newton at %.4g: more than one load step apart" % (lm, ln))
        ok = False
rows = [l.rstrip("\n").split(",") for l in open("motion/curve.csv") if not l.startswith("#")]
h, rows = rows[0], rows[1:]
g, mr = h.index("gravity_factor"), h.index("motion_ratio")
before = [float(r[mr]) for r in rows[:-1]]
if rows and all(x <= 0.1 * (1 + 1e-9) for x in before) and float(rows[-1][mr]) >= 1.0:
    print("ok   motion_ratio: <= 0.1 in the %d steps at rest (max %.3g), %.3g in the last (gravity %s)"
          % (len(before), max(before), float(rows[-1][mr]), rows[-1][g]))
else:
    print("FAIL motion_ratio: %s" % [(r[g], r[mr]) for r in rows])
    ok = False
sys.exit(0 if ok else 1)
PY
exit $fail
