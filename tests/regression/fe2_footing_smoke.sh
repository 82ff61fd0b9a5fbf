#!/usr/bin/env bash
# Smoke test of examples/footing/footing_continuum.prm on 2 ranks with a short
# settlement ramp: fe2 exits 0 and writes curve.csv (header of docs/fe2.md,
# settlement and pressure rising), summary.json (keys of docs/fe2.md),
# fields.pvd with .pvtu/.vtu pieces of both ranks, used.prm. Loading/Stop at
# peak: with Plateau ratio 0.9 the ramp stops early at a "peak load"; with
# Stop at peak = false the same run goes on to the end of its ramp.
# Usage: fe2_footing_smoke.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_continuum.prm" --output out \
  --set "Loading/Maximum settlement=0.006" --set "Output/Output every=2" > log.txt 2>&1 \
  || { echo "FAIL fe2 exit $?"; tail -20 log.txt; exit 1; }
fail=0
for f in curve.csv summary.json fields.pvd used.prm fields_0000.pvtu fields_0000.0.vtu fields_0000.1.vtu; do
  [ -s "out/$f" ] || { echo "FAIL missing out/$f"; fail=1; }
done
grep -q "ETA" log.txt || { echo "FAIL no progress with ETA"; fail=1; }
python3 - <<'PY' || fail=1
import csv, json, sys
rows = list(csv.DictReader(l for l in open("out/curve.csv") if l[:1] != "#"))
need = ["step", "stage", "load_factor", "gravity_factor", "settlement_m", "reaction", "pressure_Pa",
        "newton_iterations", "newton_at_floor", "residual_ratio", "cuts", "failed_share", "new_failed_share", "max_utilisation",
        "band_to_surface", "wall_time_s", "max_displacement_m", "kinetic_energy_ratio", "motion_ratio"]
assert list(rows[0].keys()) == need, rows[0].keys()
s = [float(r["settlement_m"]) for r in rows]; q = [float(r["pressure_Pa"]) for r in rows]
assert abs(s[-1] - 0.006) < 1e-12 and all(b > a for a, b in zip(q, q[1:])) and q[0] > 0, (s, q)
# a step not accepted at the noise floor met the Newton tolerance (1e-8 by default:
# footing_continuum.prm does not set it)
r = [(float(x["residual_ratio"]), x["newton_at_floor"]) for x in rows]
assert all(v <= 1e-8 for v, fl in r if fl == "0") and all(v >= 0 for v, _ in r), r
j = json.load(open("out/summary.json"))
for k in ["type", "cells", "dofs", "mpi_ranks", "limit_detected", "limit_kind",
          "limit_description", "peak_pressure_Pa", "analytic", "steps", "newton_iterations",
          "wall_time_s"]:
    assert k in j, k
# 6 mm of a rising curve: no limit, so no limit pressure and no relative error
assert j["limit_kind"] == "none" and not j["limit_detected"], j["limit_kind"]
assert "limit_pressure_Pa" not in j and "relative_error" not in j, j.keys()
assert j["limit_description"].startswith("settlement no limit reached at 0.006"), j["limit_description"]
assert j["mpi_ranks"] == 2 and j["steps"] == len(rows)
print("ok   curve.csv (%d rows), summary.json, fields" % len(rows))
PY
for stop in true false; do
  mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_continuum.prm" --output "peak_$stop" \
    --set "Loading/Maximum settlement=0.006" --set "Loading/Plateau ratio=0.9" \
    --set "Loading/Stop at peak=$stop" > "peak_$stop.txt" 2>&1 \
    || { echo "FAIL fe2 (Stop at peak = $stop) exit $?"; tail -20 "peak_$stop.txt"; fail=1; }
done
python3 - <<'PY' || fail=1
import json
a = json.load(open("peak_true/summary.json")); b = json.load(open("peak_false/summary.json"))
assert a["message"].startswith("peak load") and a["settlement_at_end_m"] < 0.006 - 1e-9, a["message"]
assert b["message"] == "end of stage reached" and abs(b["settlement_at_end_m"] - 0.006) < 1e-12, b["message"]
print("ok   Stop at peak: stops at %.4g m; false: reaches %.4g m" % (a["settlement_at_end_m"], b["settlement_at_end_m"]))
PY
exit $fail
