#!/usr/bin/env bash
# rve Loading/Path = suction (docs/rve.md), on examples/rve/suction_cycle_wet.prm
# reduced with --set (120 spheres, 3 steps per leg: 100 -> 70 -> 40 -> 10 ->
# 40 -> 70 -> 100 kPa):
# - the run exits 0; history.csv has 7 rows whose suction column is exactly
#   those levels (reference: the path entries); every value finite; the held
#   total stress: every normal component within Control/Consolidation
#   tolerance (0.1 %) of 1 kPa at every row (the tolerance the relaxation
#   stops at); S_r at 10 kPa more than 10 times S_r at 100 kPa (bridge volume
#   ~ s^-2 at fixed geometry; measured ~55); summary.json "suction_path"
#   holds one entry per row and one DEM step count per suction step.
# - bad input: a suction of the path outside the bridge table's s* range
#   (10 Pa: s* ~ 1e-2 < 0.1) exits 2 before any work, naming the entry
#   (Loading/Suction path), the suction and both s* ranges, and leaves no
#   output directory; Path = suction of a dry scene exits 2 too.
# Usage: rve_suction_path.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
ex="$src/examples/rve/suction_cycle_wet.prm"
small=(--set "Packing/Number of spheres=120" --set "Output/Progress=false"
       --set "Loading/Suction steps=3"
       --set "Capillary bridges/Table cache directory=$work/tables")
if ! "$bin/rve" "$ex" --output "$work/cycle" "${small[@]}" > cycle.log 2>&1; then
  echo "FAIL: rve failed"; cat cycle.log; exit 1
fi
python3 - "$work/cycle/history.csv" "$work/cycle/summary.json" <<'PY' || fail=1
import csv, json, math, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if l[:1] != "#"))
levels = [100e3, 70e3, 40e3, 10e3, 40e3, 70e3, 100e3]
assert len(rows) == len(levels), "rows %d" % len(rows)
for r, s in zip(rows, levels):
    f = {k: float(v) for k, v in r.items()}
    assert all(math.isfinite(v) for v in f.values()), "non-finite value"
    assert f["suction"] == s, "suction %r, expected %r" % (f["suction"], s)
    for c in ("sig_xx", "sig_yy", "sig_zz"):
        assert abs(f[c] - 1e3) < 1e-3 * 1e3, "%s = %g" % (c, f[c])
    assert 0 < f["Sr"] < 0.1, "S_r %g" % f["Sr"]
sr = [float(r["Sr"]) for r in rows]
assert sr[3] > 10 * sr[0], "S_r %g at 10 kPa, %g at 100 kPa" % (sr[3], sr[0])
j = json.load(open(sys.argv[2]))["suction_path"]
assert len(j["saturation"]) == len(rows) and len(j["dem_steps"]) == len(rows) - 1
print("suction path: S_r", " ".join("%.3e" % v for v in sr))
print("suction stress", " ".join("%.1f" % v for v in j["suction_stress"]))
print("eps_v", " ".join("%.2e" % v for v in j["volumetric_strain"]))
PY
# bad input
"$bin/rve" "$ex" --output "$work/bad" "${small[@]}" --set "Loading/Suction path=10, 100e3" > bad.log 2>&1
rc=$?
if [ $rc -ne 2 ] || ! grep -q "Loading/Suction path" bad.log || ! grep -q "suction 10 Pa" bad.log \
   || ! grep -q "the table has \[0.1" bad.log || [ -e "$work/bad" ]; then
  echo "FAIL: out-of-table suction path: exit $rc"; cat bad.log; fail=1
else
  echo "out-of-table suction: $(grep -m1 "Suction path" bad.log)"
fi
"$bin/rve" "$ex" --output "$work/dry" "${small[@]}" --set "Capillary bridges/Enabled=false" > dry.log 2>&1
rc=$?
if [ $rc -ne 2 ] || ! grep -q "Path = suction needs Capillary bridges" dry.log; then
  echo "FAIL: dry suction path: exit $rc"; cat dry.log; fail=1
fi
[ $fail -eq 0 ] && echo "PASS"
exit $fail
