#!/usr/bin/env bash
# Hard case: a slope at failure, its factor of safety found by bisection to a
# stated tolerance (issue 19). The vertical cut of
# examples/slope/slope_continuum.prm (H = 3 m, c' = 0, phi' = psi = 30 deg,
# p_s = 20 kPa: c = p_s tan(phi) = 11.5 kPa, gamma = 16.4 kN/m^3; 128 Q2
# cells, reduced 2x2 integration, 1 rank), Loading/Type = strength reduction:
# each trial F ramps gravity to 1 with c/F, tan(phi)/F and is stable when
# the ramp ends; the bisection on [1.0, 1.8] stops when the bracket is below
# Loading/FS tolerance and reports its stable end.
# Quantities, references and tolerances:
#  1. The bisection is what it says: the trials are monotone (every stable F
#     below every unstable F), the reported FS is the largest stable trial,
#     and the smallest unstable trial lies within (FS, FS + tol] (tol = 0.04,
#     then 0.02).
#  2. Stable against the bracket tolerance: FS at tol = 0.02 lies in
#     [FS(0.04) - 0.02, FS(0.04) + 0.04] (both brackets hold the critical F
#     when the trial verdicts are deterministic and monotone; so the two
#     differ by less than the coarser tolerance).
#  3. Stable against the load step of a trial: with the gravity steps halved
#     (Initial and Maximum step 0.05 -> 0.025, Minimum step 1e-3), FS at
#     tol = 0.04 changes by at most 0.04 (one bracket). A verdict that
#     depends on the step (Newton giving up on a large step of a stable
#     trial) would move it.
#  4. Against an independent reference: the F with H_c(c/F, phi_F) = H from
#     Chen's (1975) log-spiral upper bound, N_s = 6.687 at phi = 30 deg
#     (macro/limit_analysis.h, summary.json "analytic" = 1.3665):
#     1.0 <= FS / bound <= 1.08 (a displacement FE limit load lies above the
#     exact one, and the exact one below the bound by ~1.4 % at phi = 0;
#     measured +2.9 % at tol 0.05, tests/verification/macro_vertical_cut.sh).
#     Fully integrated Q2 locks: with Macro/Quadrature = full, FS = 1.65 at
#     tol 0.04, 1.21 x the bound (measured), and the test fails.
# Usage: fe2_slope_factor_of_safety.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
prm=$src/examples/slope/slope_continuum.prm
common=(--set "Output/Write fields=false" --set "Macro/Quadrature=reduced"
        --set "Loading/Type=strength reduction" --set "Loading/FS lower bound=1.0"
        --set "Loading/FS upper bound=1.8")
run() { # DIR ARGS...
  "$bin/fe2" "$prm" --output "$1" "${common[@]}" "${@:2}" > "$1.log" 2>&1 \
    || { echo "FAIL fe2 $1 (exit $?)"; tail -5 "$1.log"; exit 1; }
}
run t04 --set "Loading/FS tolerance=0.04"
run t02 --set "Loading/FS tolerance=0.02"
run h04 --set "Loading/FS tolerance=0.04" --set "Loading/Initial step=0.025" \
  --set "Loading/Maximum step=0.025"
python3 - <<'PY'
import csv, json, sys
ok = True
def check(cond, msg):
    global ok
    print(("ok   " if cond else "FAIL ") + msg)
    ok = ok and cond
def case(d, tol):
    j = json.load(open(d + "/summary.json"))
    rows = list(csv.DictReader(l for l in open(d + "/curve.csv") if l[:1] != "#"))
    f = [(float(r["strength_reduction_factor"]), r["stable"] == "1") for r in rows]
    stable = [x for x, s in f if s]
    unstable = [x for x, s in f if not s]
    fs = j["factor_of_safety"]
    print("%s: FS = %.4f (tol %g), %d trials: %s" % (d, fs, tol, len(f),
          " ".join("%.4f%s" % (x, "s" if s else "u") for x, s in f)))
    check(len(stable) > 0 and len(unstable) > 0, d + ": stable and unstable trials")
    check(max(stable) < min(unstable), d + ": monotone (every stable F below every unstable F)")
    check(fs == max(stable), d + ": FS is the largest stable trial")
    check(fs < min(unstable) <= fs + tol * (1 + 1e-9),
          d + ": smallest unstable trial %.4f within (FS, FS + %g]" % (min(unstable), tol))
    return fs, j["analytic"]
a, bound = case("t04", 0.04)
b, _ = case("t02", 0.02)
c, _ = case("h04", 0.04)
check(a - 0.02 - 1e-9 <= b <= a + 0.04 + 1e-9,
      "tolerance halved: FS %.4f vs %.4f, within [FS - 0.02, FS + 0.04]" % (b, a))
check(abs(c - a) <= 0.04 + 1e-9, "gravity steps halved: FS %.4f vs %.4f, within 0.04" % (c, a))
for d, x in (("t04", a), ("t02", b), ("h04", c)):
    check(1.0 <= x / bound <= 1.08,
          "%s: FS / log-spiral bound %.4f = %.4f in [1.0, 1.08]" % (d, bound, x / bound))
sys.exit(0 if ok else 1)
PY
