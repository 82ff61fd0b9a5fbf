#!/usr/bin/env bash
# Smoke test of examples/slope/slope_fe2.prm (wet DEM cells at s = 100 kPa,
# gravity increase) on 2 ranks, cut to gravity factor 0.5 on a 1 m mesh:
# fe2 exits 0, curve.csv has gravity steps up to 0.5 with DEM trials, the
# cells carry liquid bridges (dem_Sr > 0 in the fields, suction stress in
# histories.h5 between 1 and 50 kPa: 8-11 kPa were measured at the
# default mesh), summary.json names the full fidelity and the analytic value.
# Usage: fe2_dem_slope_smoke.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/slope/slope_fe2.prm" --output out \
  --set "Macro/Cell size=1" --set "Loading/Maximum gravity factor=0.5" \
  --set "Loading/Initial step=0.5" --set "Loading/Maximum step=0.5" --set "Capillary bridges/Table cache directory=tables" \
  --set "Output/Output every=1" > log.txt 2>&1 \
  || { echo "FAIL fe2 exit $?"; tail -20 log.txt; exit 1; }
fail=0
for f in curve.csv summary.json fields.pvd histories.h5 used.prm; do
  [ -s "out/$f" ] || { echo "FAIL missing out/$f"; fail=1; }
done
python3 - <<'PY' || fail=1
import csv, json
rows = [r for r in csv.DictReader(l for l in open("out/curve.csv") if l[:1] != "#") if r["stage"] == "gravity"]
assert rows and abs(float(rows[-1]["gravity_factor"]) - 0.5) < 1e-12, rows
for r in rows:
    assert float(r["dem_trials"]) > 0, r
j = json.load(open("out/summary.json"))
assert j["fidelity"] == "full", j["fidelity"]
assert abs(j["limit_gravity_factor"] - 0.5) < 1e-12, j["limit_gravity_factor"]
# the analytic value from the cells' own suction stress (not Material's, which is 0)
assert j["analytic"] > 0.5 and "DEM cells" in j["analytic_name"], (j["analytic"], j["analytic_name"])
print("ok   %d gravity steps, DEM %.3g s" % (len(rows), j["wall_time_split_s"]["dem"]))
PY
# histories.h5 with h5py of Debian's python3-h5py (as regression/fe2_restart.sh)
/usr/bin/python3 - <<'PY' || fail=1
import h5py, numpy as np
f = h5py.File("out/histories.h5", "r")
ps = f["state/suction_stress"][-1, :]
assert np.all((ps > 1e3) & (ps < 5e4)), ps
print("ok   %d suction stresses in [1, 50] kPa, mean %.0f Pa" % (ps.size, ps.mean()))
PY
grep -q "dem_Sr" out/fields_0000.0.vtu || { echo "FAIL no dem_Sr field"; fail=1; }
exit $fail
