#!/usr/bin/env bash
# Smoke test of examples/footing/footing_fe2.prm (Coupling/Fidelity = full,
# every Gauss point a DEM cell) on 2 ranks, cut to 2 footing steps on 8 cells
# (32 points): fe2 exits 0, curve.csv has the DEM columns of docs/fe2.md
# with DEM trials > 0 and imbalance >= 1 in every step, summary.json has the
# wall time split and the dem block, the fields carry the DEM fields. The
# same cut footing with Coupling/Fidelity = continuum calibrates from
# plane-strain tests (Calibration test = auto in 2D) and says so; asked to
# soften (Calibration softening plastic strain), it reports the residual
# envelope of the example's dense cells below the peak one (they soften
# from 38 deg at 1.5 % to 34 deg at 3 % axial strain, docs/notes/2026-12-18-why-the-footing-stalls.md) and the
# analytic value at the residual angle below the one at the peak; asked to
# calibrate the stiffness, it uses the mean of the tests' secant E_50 and
# nu_50 (nu within [0, 0.49]).
# Usage: fe2_dem_footing_smoke.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" --output out \
  --set "Loading/Maximum settlement=0.001" --set "Loading/Initial step=0.5" --set "Loading/Maximum step=0.5" \
  --set "Macro/Cells beside footing=2" --set "Macro/Cells in depth=2" \
  --set "Output/Output every=1" > log.txt 2>&1 \
  || { echo "FAIL fe2 exit $?"; tail -20 log.txt; exit 1; }
fail=0
for f in curve.csv summary.json fields.pvd used.prm; do
  [ -s "out/$f" ] || { echo "FAIL missing out/$f"; fail=1; }
done
grep -q "imbalance" log.txt || { echo "FAIL no DEM progress"; fail=1; }
grep -q "dem_Sr" out/fields_0000.0.vtu || { echo "FAIL no DEM fields"; fail=1; }
python3 - <<'PY' || fail=1
import csv, json
rows = list(csv.DictReader(l for l in open("out/curve.csv") if l[:1] != "#"))
for c in ["dem_trials", "dem_steps", "dem_points_run", "dem_warnings", "dem_s_max",
          "dem_s_mean", "imbalance", "particle_steps_per_s"]:
    assert c in rows[0], c
assert len(rows) >= 2
for r in rows:
    assert float(r["dem_trials"]) > 0 and float(r["imbalance"]) >= 1.0 - 1e-12, r
fs = [r for r in rows if r["stage"] == "footing"]
assert fs and float(fs[-1]["pressure_Pa"]) > float(rows[0]["pressure_Pa"]), rows
j = json.load(open("out/summary.json"))
assert j["fidelity"] == "full" and j["mpi_ranks"] == 2
for k in ["dem", "assembly_without_dem", "linear_solver", "output"]:
    assert k in j["wall_time_split_s"], k
assert j["dem"]["trials"] > 0 and j["dem"]["preparations"] >= 1
print("ok   %d rows, DEM %.3g s, imbalance max %.3g" % (len(rows), j["wall_time_split_s"]["dem"], j["dem"]["imbalance_max"]))
PY
mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" --output cont \
  --set "Coupling/Fidelity=continuum" --set "Coupling/Calibration pressures=10e3, 20e3" \
  --set "Coupling/Calibration target strain=0.05" --set "Coupling/Calibration softening plastic strain=0.03" \
  --set "Coupling/Calibration stiffness=true" \
  --set "Loading/Maximum settlement=0.001" --set "Loading/Initial step=0.5" --set "Loading/Maximum step=0.5" \
  --set "Macro/Cells beside footing=2" --set "Macro/Cells in depth=2" > cont.txt 2>&1 \
  || { echo "FAIL fe2 continuum exit $?"; tail -20 cont.txt; exit 1; }
python3 - <<'PY' || fail=1
import json
c = json.load(open("cont/summary.json"))["calibration"]
assert c["test"] == "plane strain", c
assert 20.0 < c["friction_angle_deg"] < 60.0, c
assert c["softening_plastic_strain"] == 0.03, c
assert 15.0 < c["residual_friction_angle_deg"] < c["friction_angle_deg"], c
s = json.load(open("cont/summary.json"))
assert 0.0 < s["analytic_residual"] < s["analytic"], s
sec = c["secant_50"]
assert c["stiffness_calibrated"] and len(sec) == 2, c
e = sum(x["youngs_modulus"] for x in sec) / len(sec)
nu = sum(x["poisson_ratio"] for x in sec) / len(sec)
assert e > 0 and abs(c["youngs_modulus"] / e - 1) < 1e-8, c
assert abs(c["poisson_ratio"] - min(max(nu, 0.0), 0.49)) < 1e-8, c
print("ok   continuum: plane-strain calibration, phi %.2f deg, residual %.2f deg, E %.3g MPa, nu %.3f"
      % (c["friction_angle_deg"], c["residual_friction_angle_deg"], c["youngs_modulus"] / 1e6,
         c["poisson_ratio"]))
PY
exit $fail
