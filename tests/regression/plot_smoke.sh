#!/usr/bin/env bash
# Smoke test of the plot scripts on short real runs: examples/plot/plot_rve.py on
# a dry and a wet rve history (120 spheres, 0.5 % strain) and on a calibration's
# three histories, examples/plot/plot_fe2.py on the continuum footing pushed 6 mm
# (one rank), and examples/plot/plot_fields.py on that run's last fields (the
# DEM-only field dem_past_peak reported absent; a directory without fields is an
# error). Each writes its PNG files (checked by their 8-byte signature); the
# dry history gives no decomposition figure; a CSV that is not a history is an
# error naming the missing column (exit != 0). About 15 s.
# Usage: plot_smoke.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$(cd "$1" && pwd); src=$(cd "$2" && pwd); work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
py=/usr/bin/python3
fail=0
png() { head -c 8 "$1" 2> /dev/null | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a"; }
small=(--set "Packing/Number of spheres=120" --set "Output/Progress=false"
       --set "Output/History rows=20" --set "Loading/Target strain=0.005"
       --set "Capillary bridges/Table cache directory=$work/tables")
for ex in triaxial_dry triaxial_wet; do
  "$bin/rve" "$src/examples/rve/$ex.prm" --output "$ex" "${small[@]}" > "$ex.log" 2>&1 \
    || { echo "FAIL rve $ex"; cat "$ex.log"; fail=1; continue; }
  $py "$src/examples/plot/plot_rve.py" "$ex" || { echo "FAIL plot_rve.py $ex"; fail=1; }
  for f in rve_stress_path rve_q_over_p rve_volumetric rve_overview; do
    png "$ex/$f.png" || { echo "FAIL $ex/$f.png"; fail=1; }
  done
done
png triaxial_wet/rve_decomposition.png || { echo "FAIL wet decomposition figure"; fail=1; }
[ ! -e triaxial_dry/rve_decomposition.png ] || { echo "FAIL dry run has a decomposition figure"; fail=1; }
"$bin/rve" "$src/examples/rve/calibration_dry.prm" --output calibration "${small[@]}" \
  --set "Loading/Calibration pressures=50e3, 100e3" > calibration.log 2>&1 \
  || { echo "FAIL rve calibration"; cat calibration.log; fail=1; }
$py "$src/examples/plot/plot_rve.py" calibration/history_1.csv calibration/history_2.csv \
  --output calibration_figs || { echo "FAIL plot_rve.py on two histories"; fail=1; }
png calibration_figs/rve_overview.png || { echo "FAIL calibration overview"; fail=1; }
"$bin/fe2" "$src/examples/footing/footing_continuum.prm" --output footing \
  --set "Loading/Maximum settlement=0.006" > fe2.log 2>&1 \
  || { echo "FAIL fe2"; tail -20 fe2.log; fail=1; }
$py "$src/examples/plot/plot_fe2.py" footing || { echo "FAIL plot_fe2.py"; fail=1; }
png footing/fe2_load_settlement.png || { echo "FAIL footing/fe2_load_settlement.png"; fail=1; }
$py "$src/examples/plot/plot_fields.py" footing --output fields_figs > fields.log 2>&1 \
  || { echo "FAIL plot_fields.py"; cat fields.log; fail=1; }
for f in deviatoric_strain mc_utilisation u; do
  png "fields_figs/fields_$f.png" || { echo "FAIL fields_figs/fields_$f.png"; fail=1; }
done
grep -q "no field dem_past_peak" fields.log || { echo "FAIL continuum: dem_past_peak not reported as absent"; fail=1; }
if $py "$src/examples/plot/plot_fields.py" calibration > bad_fields.log 2>&1 \
   || ! grep -q "no fields_" bad_fields.log; then
  echo "FAIL plot_fields.py on a directory without fields"; cat bad_fields.log; fail=1
fi
if $py "$src/examples/plot/plot_rve.py" footing/curve.csv > bad.log 2>&1; then
  echo "FAIL plot_rve.py accepted a curve.csv"; fail=1
elif ! grep -q "column p missing" bad.log; then
  echo "FAIL plot_rve.py message"; cat bad.log; fail=1
fi
[ $fail = 0 ] && echo "ok: plots of rve (dry, wet, calibration) and fe2 runs"
exit $fail
