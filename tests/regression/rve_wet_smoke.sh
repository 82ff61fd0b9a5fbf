#!/usr/bin/env bash
# Smoke test of the wet rve examples (examples/rve/*_wet.prm) reduced with
# --set (120 spheres, 0.5 % strain): each run exits 0; history.csv has every
# wet column of docs/rve.md; at every row identity_residual < 1e-3 (the
# accuracy the table model is built for: relative force error <= 1e-3,
# docs/capillary.md; the identity sigma_cap = -(s chi + B + M + clamp) holds
# to round-off with the exact model), S_r > 0 and sigtot equals sig (the
# dry columns, the Love-Weber stress of all forces) to 1e-6 relative;
# sigtot = sigc + sigcap to 1e-6 relative; summary.json has the capillary
# block with initial_saturation > 0. With Model = exact the identity
# residual is < 1e-10 (round-off). A dry run of the same file
# (Capillary bridges/Enabled = false) has no wet column.
# Usage: rve_wet_smoke.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
small=(--set "Packing/Number of spheres=120" --set "Output/Progress=false"
       --set "Output/History rows=10" --set "Loading/Target strain=0.005"
       --set "Capillary bridges/Table cache directory=$work/tables")
for ex in triaxial_wet simple_shear_wet; do
  out="$work/$ex"
  if ! "$bin/rve" "$src/examples/rve/$ex.prm" --output "$out" "${small[@]}" > "$ex.log" 2>&1; then
    echo "FAIL $ex: rve failed"; cat "$ex.log"; fail=1; continue
  fi
  if ! python3 - "$out/history.csv" "$out/summary.json" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if l[:1] != "#"))
need = [t + "_" + k for t in ("sigc", "sigcap", "schi", "B", "M", "clamp", "sigtot", "sigeff")
        for k in ("xx", "yy", "zz", "xy", "xz", "yz", "p", "dyx")]
need += ["Sr", "liquid_fraction", "bridges", "contact_bridges", "distant_bridges",
         "overlapping_menisci", "suction", "identity_residual"]
missing = [c for c in need if c not in rows[0]]
assert not missing, "missing columns %s" % missing
assert len(rows) >= 3, "history too short"
for r in rows:
    f = {k: float(v) for k, v in r.items()}
    assert f["identity_residual"] < 1e-3, "identity_residual %g" % f["identity_residual"]
    assert f["Sr"] > 0, "S_r = %g" % f["Sr"]
    assert f["bridges"] == f["contact_bridges"] + f["distant_bridges"], "bridge counts"
    scale = abs(f["sigtot_p"])
    for k in ("xx", "yy", "zz"):
        assert abs(f["sigtot_" + k] - f["sig_" + k]) <= 1e-6 * scale, "sigtot != sig"
        assert abs(f["sigtot_" + k] - f["sigc_" + k] - f["sigcap_" + k]) <= 1e-6 * scale, "sigtot != sigc + sigcap"
s = json.load(open(sys.argv[2]))
assert s["capillary"]["initial_saturation"] > 0, "initial_saturation"
print("rows %d, max identity_residual %.3g, S_r %.3g" % (
    len(rows), max(float(r["identity_residual"]) for r in rows), float(rows[-1]["Sr"])))
PY
  then echo "FAIL $ex: history/summary check"; fail=1; continue; fi
  echo "ok   $ex"
done
# Model = exact (60 spheres, 0.05 % strain): the identity holds to round-off
# (docs/physics.md §3; the per-bridge closed forms are exact), residual < 1e-10.
ex="$work/exact"
if "$bin/rve" "$src/examples/rve/triaxial_wet.prm" --output "$ex" "${small[@]}" \
     --set "Packing/Number of spheres=60" --set "Loading/Target strain=0.0005" \
     --set "Output/History rows=3" --set "Capillary bridges/Model=exact" > exact.log 2>&1; then
  if python3 - "$ex/history.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if l[:1] != "#"))
res = max(float(r["identity_residual"]) for r in rows)
print("exact: rows %d, max identity_residual %.3g" % (len(rows), res))
assert len(rows) >= 2 and res < 1e-10
PY
  then echo "ok   exact model identity at round-off"
  else echo "FAIL exact: identity_residual not at round-off"; fail=1; fi
else echo "FAIL exact: rve failed"; cat exact.log; fail=1; fi
dry="$work/dry"
if "$bin/rve" "$src/examples/rve/triaxial_wet.prm" --output "$dry" "${small[@]}" \
     --set "Capillary bridges/Enabled=false" > dry.log 2>&1; then
  if head -1 "$dry/history.csv" | grep -q "identity_residual"; then
    echo "FAIL dry: wet columns in a dry run"; fail=1
  else echo "ok   dry run has no wet column"; fi
else echo "FAIL dry: rve failed"; cat dry.log; fail=1; fi
exit $fail
