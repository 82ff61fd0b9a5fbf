#!/usr/bin/env bash
# Rolling resistance from the .prm (Material/Rolling resistance coefficient,
# coupling/point/scenes.h) raises the peak friction angle of an rve cell.
# Quantity: peak mobilised friction angle (summary.json
# peak_friction_angle_deg) of a drained triaxial (250 spheres, D50 = 1 mm,
# size ratio 3, 100 kPa, I = 1e-3, axial strain to 10 %) on one packing
# (seed 1, generated identically: rolling does not enter the generation),
# at mu_r = 0 and mu_r = 0.1.
# Reference: rolling resistance raises the peak strength of sphere packings
# (Iwashita & Oda 1998, Fig. 9; Estrada, Taboada & Radjai 2008, PRE 78:021301).
# Tolerance: the rise must exceed 3.6 deg, the packing-to-packing scatter of
# this cell's peak angle at mu_r = 0 (standard deviation over seeds 1-4:
# 15.0, 23.0, 21.2, 17.6 deg). Measured (seeds 1-4): rises 9.4, 5.0, 8.4,
# 8.4 deg from mu_r = 0 to 0.1 (seed 1: 15.0 -> 24.4 deg).
# Also: mu_r = 0 runs the dry scene (no scene line on stderr), mu_r = 0.1
# says its scene; out-of-range entries and rolling with bridges are input
# errors (exit 2) naming the entry.
# Usage: rve_rolling_friction_angle.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
cat > cell.prm <<'EOF'
subsection Packing
  set Number of spheres = 250
  set Seed              = 1
  set D50               = 1e-3
  set Size ratio        = 3
  set Packing pressure  = 100e3
end
subsection Material
  set Inter-particle friction angle = 26.565
  set Damping        = 0.2
end
subsection Loading
  set Path               = triaxial
  set Confining pressure = 100e3
  set Inertial number    = 1e-3
  set Target strain      = 0.10
end
subsection Output
  set Progress = false
end
EOF
fail=0
for mu in 0 0.1; do
  "$bin/rve" cell.prm --output "mu$mu" --set "Material/Rolling resistance coefficient=$mu" \
    > "mu$mu.log" 2>&1 || { echo "FAIL rve mu_r = $mu exit $?"; tail -5 "mu$mu.log"; exit 1; }
done
grep -q "^scene:" mu0.log && { echo "FAIL mu_r = 0 did not run the dry scene"; fail=1; }
grep -q "^scene: contacts with Rolling resistance" mu0.1.log \
  || { echo "FAIL mu_r = 0.1 did not say its scene"; fail=1; }
python3 - <<'PY' || fail=1
import json
a = json.load(open("mu0/summary.json"))
b = json.load(open("mu0.1/summary.json"))
assert a["generation"] == b["generation"], "not the same packing"
pa, pb = a["peak_friction_angle_deg"], b["peak_friction_angle_deg"]
print("peak friction angle: mu_r = 0: %.2f deg, mu_r = 0.1: %.2f deg (rise %.2f)" % (pa, pb, pb - pa))
assert pb - pa > 3.6, "rise %.2f deg not above the scatter 3.6 deg" % (pb - pa)
PY
expect_input_error() { # name, grep pattern, rve arguments...
  local name=$1 pattern=$2; shift 2
  "$bin/rve" cell.prm --output bad "$@" > bad.log 2>&1
  local rc=$?
  if [ $rc -ne 2 ] || ! grep -q "$pattern" bad.log; then
    echo "FAIL $name: exit $rc, expected 2 and '$pattern'"; cat bad.log; fail=1
  fi
}
expect_input_error "coefficient 1.5" "Rolling resistance coefficient" \
  --set "Material/Rolling resistance coefficient=1.5"
expect_input_error "coefficient -0.1" "Rolling resistance coefficient" \
  --set "Material/Rolling resistance coefficient=-0.1"
expect_input_error "stiffness ratio 0" "Material/Rolling stiffness ratio = 0.* is out of range" \
  --set "Material/Rolling stiffness ratio=0"
expect_input_error "with bridges" "Rolling resistance is not available with capillary bridges" \
  --set "Material/Rolling resistance coefficient=0.1" --set "Capillary bridges/Enabled=true"
[ $fail -eq 0 ] && echo "ok"
exit $fail
