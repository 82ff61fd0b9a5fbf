#!/usr/bin/env bash
# Hard case: a nearly incompressible response on the strip footing (issue 19).
# The rough rigid footing of examples/footing/footing_continuum.prm (B = 2 m,
# half domain 10 m x 6 m, 4 / 10 / 8 cells under / beside / in depth: 112
# cells, 1 rank), weightless, no suction. The Macro entries that cure
# volumetric locking must give a bounded, converged answer that does not
# lock; plain Q1 (full 2x2 integration, no B-bar) is run beside them to show
# that the checks tell a locking element from a sound one.
# Options: Q1 + B-bar (Macro/B-bar = true), Q2 reduced (Macro/Quadrature =
# reduced, 2x2), Q2 + B-bar (3x3).
# Quantities, references and tolerances:
#  1. Elastic (Material/Model = linear elastic, E = 20 MPa), one 1 mm
#     settlement step. The response of an elastic body has a finite limit as
#     nu -> 1/2 (the incompressible solution): for each option the footing
#     pressure at nu = 0.49999 is within [1, 1.01] x that at nu = 0.499
#     (measured 1.0048-1.0050), and the three options agree with each other
#     within 5 % (measured 3.3 %). Plain Q1 grows like 1 / (1 - 2 nu):
#     asserted > 10 x (measured 52.6 x; 226.7 kPa at nu = 0.4999 against
#     14.4 kPa).
#  2. Plastic flow without volume change: Mohr-Coulomb with phi = 1 deg,
#     psi = 0 (isochoric flow), c' = 20 kPa, nu = 0.4999, to 8 cm. Reference:
#     Prandtl, q_u = c N_c, N_c(1 deg) = 5.379 (107.6 kPa, summary.json
#     "analytic"; the flow rule's effect at phi = 1 deg is below the
#     tolerances). Every step converges to the Newton tolerance (residual
#     ratio <= 1e-8), the curve shows a plateau (summary.json limit_kind),
#     and its pressure lies above Prandtl (displacement FE limit loads are
#     upper bounds) and within +8 % for Q2 (reduced, B-bar; measured +3.7 %,
#     +5.2 %), +25 % for Q1 + B-bar (+17.5 %). One global refinement of
#     Q1 + B-bar (448 cells) brings it within +12 % (+8.9 %), the error
#     shrinking by a factor in [0.3, 0.7] (O(h): 0.51), i.e. it converges to
#     Prandtl. Plain Q1 locks: above 2 x Prandtl by 3 cm (measured 5.3 x, still
#     rising).
# Usage: fe2_nearly_incompressible.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
prm=$src/examples/footing/footing_continuum.prm
declare -A opt=(
  [q1full]='--set Macro/Finite\ element\ degree=1 --set Macro/Quadrature=full --set Macro/B-bar=false'
  [q1bbar]='--set Macro/Finite\ element\ degree=1 --set Macro/Quadrature=full --set Macro/B-bar=true'
  [q2red]='--set Macro/Finite\ element\ degree=2 --set Macro/Quadrature=reduced --set Macro/B-bar=false'
  [q2bbar]='--set Macro/Finite\ element\ degree=2 --set Macro/Quadrature=full --set Macro/B-bar=true'
)
run() { # DIR OPTION ARGS...
  local d=$1 o=$2; shift 2
  eval "set -- ${opt[$o]} \"\$@\""
  "$bin/fe2" "$prm" --output "$d" --set "Output/Write fields=false" \
    --set "Loading/Suction=0" "$@" > "$d.log" 2>&1 \
    || { echo "FAIL fe2 $d (exit $?)"; tail -5 "$d.log"; exit 1; }
}
elastic=(--set "Material/Model=linear elastic" --set "Loading/Maximum settlement=0.001"
         --set "Loading/Initial step=1" --set "Loading/Maximum step=1")
for o in q1full q1bbar q2red q2bbar; do
  for nu in 0.499 0.49999; do
    run "e_${o}_$nu" $o "${elastic[@]}" --set "Material/Poisson ratio=$nu"
  done
done
plastic=(--set "Material/Cohesion=20e3" --set "Material/Friction angle=1"
         --set "Material/Dilatancy angle=0" --set "Material/Poisson ratio=0.4999"
         --set "Loading/Maximum settlement=0.08" --set "Loading/Stop at peak=false")
run p_q2red q2red "${plastic[@]}"
run p_q2bbar q2bbar "${plastic[@]}"
run p_q1bbar q1bbar "${plastic[@]}"
run p_q1bbar_r1 q1bbar "${plastic[@]}" --set "Macro/Global refinements=1"
run p_q1full q1full "${plastic[@]}" --set "Loading/Maximum settlement=0.03"
python3 - <<'PY'
import csv, json, math, sys
ok = True
def check(cond, msg):
    global ok
    print(("ok   " if cond else "FAIL ") + msg)
    ok = ok and cond
def curve(d):
    return list(csv.DictReader(l for l in open(d + "/curve.csv") if l[:1] != "#"))
def pressure(d):
    return float(curve(d)[-1]["pressure_Pa"])
# 1. elastic
sound = ["q1bbar", "q2red", "q2bbar"]
for o in sound + ["q1full"]:
    a, b = pressure("e_%s_0.499" % o), pressure("e_%s_0.49999" % o)
    r = b / a
    print("elastic %-6s: %.1f Pa at nu 0.499, %.1f Pa at nu 0.49999, ratio %.4f" % (o, a, b, r))
    if o == "q1full":
        check(r > 10.0, "plain Q1 locks (ratio > 10): the check tells locking apart")
    else:
        check(1.0 <= r <= 1.01 and math.isfinite(b), o + ": bounded as nu -> 1/2 (ratio in [1, 1.01])")
ps = [pressure("e_%s_0.49999" % o) for o in sound]
check(max(ps) / min(ps) <= 1.05, "the sound options agree within 5 %% at nu = 0.49999 (%.4f)" % (max(ps) / min(ps)))
# 2. isochoric plastic flow
def plastic(d, lo, hi):
    j, c = json.load(open(d + "/summary.json")), curve(d)
    worst = max(float(r["residual_ratio"]) for r in c)
    finite = all(math.isfinite(float(r["pressure_Pa"])) for r in c)
    check(finite and worst <= 1e-8, "%s: %d steps converged (largest residual ratio %.2e <= 1e-8), finite" % (d, len(c), worst))
    check(j["limit_kind"] == "plateau", "%s: a plateau (limit_kind %s)" % (d, j["limit_kind"]))
    q = j["limit_pressure_Pa"] or 0.0
    r = q / j["analytic"]
    check(lo <= r <= hi, "%s: plateau %.0f Pa / Prandtl c N_c %.0f Pa = %.4f in [%g, %g]" % (d, q, j["analytic"], r, lo, hi))
    return r
plastic("p_q2red", 1.0, 1.08)
plastic("p_q2bbar", 1.0, 1.08)
r0 = plastic("p_q1bbar", 1.0, 1.25)
r1 = plastic("p_q1bbar_r1", 1.0, 1.12)
check(0.3 <= (r1 - 1) / (r0 - 1) <= 0.7, "Q1 + B-bar converges to Prandtl: error +%.1f %% -> +%.1f %% (factor %.2f in [0.3, 0.7])" % (100 * (r0 - 1), 100 * (r1 - 1), (r1 - 1) / (r0 - 1)))
j = json.load(open("p_q1full/summary.json"))
q = max(float(r["pressure_Pa"]) for r in curve("p_q1full"))
check(q / j["analytic"] > 2.0, "plain Q1 locks: %.0f Pa = %.2f x Prandtl by 3 cm (> 2)" % (q, q / j["analytic"]))
sys.exit(0 if ok else 1)
PY
