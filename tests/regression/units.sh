#!/usr/bin/env bash
# Units in every output file (issue #22 "Units and provenance"; docs/design.md,
# "Units in every file"): tests/support/check_units.py on the files of short
# real runs:
# - rve: a wet triaxial (history.csv with the wet columns, the saved packing
#   packing.h5, the bridge table of the cache, and a copy of its checkpoint.h5
#   taken while it runs: rve removes it at the end), a dry wall box (the wall
#   columns), a calibration (history_1.csv);
# - fe2: the DEM footing smoke setting with histories, particle points and its
#   checkpoint (curve.csv with the DEM columns, particles/points.csv,
#   histories.h5, checkpoint.h5). The strength-reduction curve's columns are
#   checked by unit/csv_units.
# Each CSV has "# units:" after its header with one known unit per column;
# each HDF5 dataset a "units" attribute, counts and flags as integers. The
# units of a few columns are compared with docs/rve.md and docs/fe2.md
# (the reference: the tables there).
# Usage: units.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
check="/usr/bin/python3 $src/tests/support/check_units.py"
fail=0
small=(--set "Packing/Number of spheres=120" --set "Output/Progress=false"
       --set "Output/History rows=8" --set "Loading/Target strain=0.003"
       --set "Capillary bridges/Table cache directory=$work/tables")
"$bin/rve" "$src/examples/rve/triaxial_wet.prm" --output wet "${small[@]}" \
  --set "Packing/Save as=packing.h5" --set "Output/Checkpoint interval=100" > wet.log 2>&1 &
pid=$!
while [ ! -e wet/checkpoint.h5 ] && kill -0 $pid 2>/dev/null; do sleep 0.02; done
# (published by a rename: a copy reads a complete file)
cp wet/checkpoint.h5 rve_checkpoint.h5 2>/dev/null || { echo "FAIL rve wet: no checkpoint.h5 seen"; fail=1; }
wait $pid || { echo "FAIL rve wet"; tail -5 wet.log; fail=1; }
"$bin/rve" "$src/examples/rve/triaxial_walls_dry.prm" --output walls "${small[@]}" \
  > walls.log 2>&1 || { echo "FAIL rve walls"; tail -5 walls.log; fail=1; }
"$bin/rve" "$src/examples/rve/calibration_dry.prm" --output cal "${small[@]}" \
  --set "Loading/Calibration pressures=50e3, 100e3" > cal.log 2>&1 ||
  { echo "FAIL rve calibration"; tail -5 cal.log; fail=1; }
$check wet/history.csv wet/packing.h5 tables/*.h5 rve_checkpoint.h5 walls/history.csv \
  cal/history_1.csv || fail=1

prm="$src/examples/footing/footing_fe2.prm"
mpiexec -n 2 --oversubscribe "$bin/fe2" "$prm" --output fe2 \
  --set "Loading/Maximum settlement=0.001" --set "Loading/Initial step=0.5" \
  --set "Loading/Maximum step=0.5" --set "Macro/Cells beside footing=2" \
  --set "Macro/Cells in depth=2" --set "Output/Write fields=false" \
  --set "Output/Histories=true" --set "Output/Particle interval=1" \
  --set "Output/Particle points=0" > fe2.log 2>&1 || { echo "FAIL fe2"; tail -10 fe2.log; fail=1; }
$check fe2/curve.csv fe2/particles/points.csv fe2/histories.h5 fe2/checkpoint.h5 || fail=1

# a few units against the documentation's tables (docs/rve.md, docs/fe2.md)
/usr/bin/python3 - <<'PY' || fail=1
def units(path):
    lines = open(path).read().splitlines()
    return dict(zip(lines[0].split(","), lines[1][len("# units: "):].split(",")))
w, c = units("wet/history.csv"), units("fe2/curve.csv")
want = [(w, "time", "s"), (w, "sig_yy", "Pa"), (w, "eps_yy", "-"), (w, "lode_deg", "deg"),
        (w, "kinetic_energy", "J"), (w, "sigc_p", "Pa"), (w, "Sr", "-"), (w, "suction", "Pa"),
        (w, "bridges", "-"), (units("walls/history.csv"), "box_x", "m"),
        (c, "settlement_m", "m"), (c, "reaction", "N/m"), (c, "pressure_Pa", "Pa"),
        (c, "stage", "text"), (c, "dem_s_max", "s"), (c, "particle_steps_per_s", "1/s")]
bad = [(k, d[k], u) for d, k, u in want if d.get(k) != u]
assert not bad, "units differ from the docs (column, file, docs): %s" % bad
print("ok   %d units as documented" % len(want))
PY
[ $fail -eq 0 ] && echo "units: all checks passed"
exit $fail
