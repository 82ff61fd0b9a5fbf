#!/usr/bin/env bash
# Smoke test of every examples/rve/*.prm with reduced parameters (--set):
# each run exits 0 and leaves history.csv (documented header, >= 3 rows),
# summary.json (peak_q, wall_time, particle_steps_per_second) and used.prm,
# and no *.tmp file. The calibration example also leaves calibration.json
# with a friction angle, the residual envelope's angle and a positive secant
# Young modulus with -1 < nu < 0.5. The plane-strain path (triaxial_dry.prm with
# Loading/Path = plane strain) keeps eps_zz = 0 exactly and sigma_xx at the
# confining pressure (servo, within 3 %), and summary.json gives the in-plane
# peak; a plane-strain calibration says so in calibration.json.
# Reference: docs/rve.md (file formats).
# Usage: rve_examples_smoke.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
small=(--set "Packing/Number of spheres=200" --set "Output/Progress=false"
       --set "Output/History rows=20")
header="step,time,eps_xx,eps_xy,eps_xz,eps_yx,eps_yy,eps_yz,eps_zx,eps_zy,eps_zz,sig_xx"
for ex in isotropic triaxial_dry simple_shear_dry calibration_dry; do
  out="$work/$ex"
  extra=(--set "Loading/Target strain=0.01")
  [ "$ex" = isotropic ] && extra=(--set "Loading/Target strain=0.002")
  [ "$ex" = calibration_dry ] && extra=(--set "Loading/Target strain=0.01"
                                        --set "Loading/Calibration pressures=50e3, 100e3")
  if ! "$bin/rve" "$src/examples/rve/$ex.prm" --output "$out" "${small[@]}" "${extra[@]}" \
       > "$ex.log" 2>&1; then
    echo "FAIL $ex: rve failed"; cat "$ex.log"; fail=1; continue
  fi
  hist="$out/history.csv"; [ "$ex" = calibration_dry ] && hist="$out/history_1.csv"
  for f in "$hist" "$out/summary.json" "$out/used.prm"; do
    [ -s "$f" ] || { echo "FAIL $ex: $f missing"; fail=1; }
  done
  head -1 "$hist" | grep -q "^$header" || { echo "FAIL $ex: bad header"; head -1 "$hist"; fail=1; }
  [ "$(grep -vc '^#' "$hist")" -ge 4 ] || { echo "FAIL $ex: history too short"; fail=1; }
  # the units line after the header (coupling/io/csv_units.h): one known unit per column
  sed -n 2p "$hist" | grep -q "^# units: " || { echo "FAIL $ex: no units line"; fail=1; }
  [ "$(sed -n 2p "$hist" | sed 's/^# units: //' | awk -F, '{print NF}')" = "$(head -1 "$hist" | awk -F, '{print NF}')" ] &&
    ! sed -n 2p "$hist" | grep -q '?' || { echo "FAIL $ex: units line does not match the header"; fail=1; }
  for key in peak_q wall_time particle_steps_per_second; do
    grep -q "\"$key\"" "$out/summary.json" || { echo "FAIL $ex: summary lacks $key"; fail=1; }
  done
  if ls "$out"/*.tmp > /dev/null 2>&1; then echo "FAIL $ex: temporary files left"; fail=1; fi
  [ "$ex" = calibration_dry ] && { python3 - "$out/calibration.json" <<'PY' || fail=1; }
import json, sys
c = json.load(open(sys.argv[1]))
for k in ["friction_angle_deg", "residual_friction_angle_deg"]:
    assert k in c, "calibration.json lacks " + k
assert c["secant_youngs_modulus"] > 0 and -1 < c["secant_poisson_ratio"] < 0.5, c
PY
  echo "ok   $ex"
done

out="$work/plane_strain"
if "$bin/rve" "$src/examples/rve/triaxial_dry.prm" --output "$out" "${small[@]}" \
     --set "Loading/Path=plane strain" --set "Loading/Target strain=0.01" \
     > plane_strain.log 2>&1; then
  # columns: 11 eps_zz, 12 sig_xx (header above); rows after the first (line 2: units)
  awk -F, 'NR > 3 { if ($11 != 0) bad = "eps_zz " $11;
                    if ($12 < 0.97e5 || $12 > 1.03e5) bad = "sig_xx " $12 }
           END { if (bad != "") { print "FAIL plane strain: " bad; exit 1 } }' \
      "$out/history.csv" || fail=1
  grep -q '"peak_inplane_friction_angle_deg"' "$out/summary.json" ||
    { echo "FAIL plane strain: summary lacks peak_inplane_friction_angle_deg"; fail=1; }
  echo "ok   plane strain"
else
  echo "FAIL plane strain: rve failed"; cat plane_strain.log; fail=1
fi
out="$work/calibration_plane"
if "$bin/rve" "$src/examples/rve/calibration_dry.prm" --output "$out" "${small[@]}" \
     --set "Loading/Calibration test=plane strain" --set "Loading/Target strain=0.05" \
     --set "Loading/Calibration pressures=50e3, 100e3" > calibration_plane.log 2>&1; then
  grep -q '"model": "Mohr-Coulomb, t = s sin phi + c cos phi, plane strain"' \
      "$out/calibration.json" && grep -q '"t":' "$out/calibration.json" ||
    { echo "FAIL calibration plane strain: calibration.json"; cat "$out/calibration.json"; fail=1; }
  echo "ok   calibration plane strain"
else
  echo "FAIL calibration plane strain: rve failed"; cat calibration_plane.log; fail=1
fi
exit $fail
