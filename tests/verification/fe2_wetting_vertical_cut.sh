#!/usr/bin/env bash
# A vertical cut that fails by wetting (examples/slope/slope_wetting_linear.prm:
# c' = 0, phi' = psi = 30 deg, H = 3 m, FE_Q(2) with reduced 2x2 integration,
# Global refinements = 1: 512 cells; suction steps of 0.005 of the stage, i.e.
# 0.5 kPa). It stands at gravity factor 1 at a
# uniform suction of 100 kPa; the suction is then lowered uniformly to 0
# (Loading/Type = suction change), p_s(s) = s / 2 (linear), S_r(s) from the
# example's retention table, so gamma(s) = g [(1-n) rho_s + n S_r(s) rho_w].
# Quantity: the failure suction s_f (summary.json suction_change.failure_suction_Pa,
#   the last suction that stood before the displacement ran away).
# Reference: the suction s_c at which the log-spiral upper bound of a vertical
#   cut, H_c = N_s c(s) / gamma(s), equals H (Chen 1975, N_s = 6.687 at
#   phi = 30 deg: macro/limit_analysis.h, the bound of verification/
#   macro_vertical_cut; Chen's fit 3.83 tan(45 + phi/2) = 6.634 is 0.8 % lower),
#   c(s) = p_s(s) tan(phi). Computed here from the example's tables, not read
#   from fe2. The exact collapse lies a little below the bound (the cut is
#   weaker: it fails at a higher suction), the FE limit converges to it from
#   the strong side (a coarse mesh fails at a lower suction). Measured
#   (docs/fe2.md): 128 cells -3.4 %, 512 cells -1.6 %, 2048 cells +0.3 %.
# Tolerances: |s_f / s_c - 1| <= 3 %, and the bound at the failure suction,
#   H_c(s_f), within 3 % of H; fe2's own reference (summary "analytic") agrees
#   with this script's s_c to 1e-4 (N_s is given here to 4 digits).
# Also: the 128-cell mesh (Global refinements = 0) fails at a lower suction than
#   the 512-cell one (measured 26.5 vs 27.0 kPa): the coarser mesh is stronger,
#   so the test sees the discretisation; and the unit weight at failure in the
#   summary is gamma(s_f) of the retention table (to 1e-6).
# Usage: fe2_wetting_vertical_cut.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
mkdir -p "$work"; cd "$work" || exit 1
rm -rf m512 m128
prm=$src/examples/slope/slope_wetting_linear.prm
common=(--set "Output/Write fields=false" --set "Output/Histories=false")
"$bin/fe2" "$prm" --output m512 "${common[@]}" --set "Macro/Global refinements=1" > m512.log 2>&1 \
  || { echo "FAIL run m512"; tail -5 m512.log; exit 1; }
"$bin/fe2" "$prm" --output m128 "${common[@]}" --set "Macro/Global refinements=0" > m128.log 2>&1 \
  || { echo "FAIL run m128"; tail -5 m128.log; exit 1; }
grep "failure suction" m512.log m128.log
python3 - <<'PY'
import json, math, sys
m512 = json.load(open("m512/summary.json")); m128 = json.load(open("m128/summary.json"))
# the example's tables (examples/slope/slope_wetting_linear.prm)
H, phi, g = 3.0, math.radians(30.0), 9.81
n, rho_s, rho_w = 0.4, 2650.0, 1000.0
Ns = 6.687  # Chen (1975) log-spiral bound at 30 deg (macro/limit_analysis.h)
def ps(s): return 0.5 * s
def Sr(s):
    t = [(0.0, 1.0), (10e3, 0.6), (100e3, 0.2)]
    if s >= t[-1][0]: return t[-1][1]
    for (a, va), (b, vb) in zip(t, t[1:]):
        if s <= b: return va + (vb - va) * (s - a) / (b - a)
def gamma(s): return g * ((1 - n) * rho_s + n * Sr(s) * rho_w)
def Hc(s): return Ns * ps(s) * math.tan(phi) / gamma(s)
lo, hi = 0.0, 100e3
for _ in range(200):
    mid = 0.5 * (lo + hi)
    (lo, hi) = (mid, hi) if Hc(mid) < H else (lo, mid)
sc = 0.5 * (lo + hi)
fail = 0
for name, r in (("m512", m512), ("m128", m128)):
    sc_run = r["suction_change"]
    print("%s: %s; failure suction %.1f Pa, gamma %.1f N/m^3, H_c there %.4f m"
          % (name, r["limit_kind"], sc_run["failure_suction_Pa"],
             sc_run.get("unit_weight_at_failure_N_m3", float("nan")),
             sc_run.get("critical_height_at_failure_m", float("nan"))))
sf = m512["suction_change"]["failure_suction_Pa"]
print("bound: s_c = %.1f Pa (gamma %.1f N/m^3); m512 s_f / s_c - 1 = %+.4f (allowed +-0.03)"
      % (sc, gamma(sc), sf / sc - 1))
print("bound at s_f: H_c(s_f) / H - 1 = %+.4f (allowed +-0.03)" % (Hc(sf) / H - 1))
if m512["limit_kind"] != "collapse": print("FAIL m512: no collapse"); fail = 1
if abs(sf / sc - 1) > 0.03: print("FAIL failure suction vs bound"); fail = 1
if abs(Hc(sf) / H - 1) > 0.03: print("FAIL critical height at the failure suction"); fail = 1
if abs(m512["analytic"] / sc - 1) > 1e-4: print("FAIL fe2's reference %.3f differs" % m512["analytic"]); fail = 1
gf = m512["suction_change"]["unit_weight_at_failure_N_m3"]
if abs(gf / gamma(sf) - 1) > 1e-6: print("FAIL unit weight at failure %.2f, gamma(s_f) = %.2f" % (gf, gamma(sf))); fail = 1
sf_coarse = m128["suction_change"]["failure_suction_Pa"]
if not sf_coarse < sf: print("FAIL the 128-cell mesh (%.1f Pa) does not fail at a lower suction than the 512-cell one (%.1f Pa)" % (sf_coarse, sf)); fail = 1
sys.exit(fail)
PY
