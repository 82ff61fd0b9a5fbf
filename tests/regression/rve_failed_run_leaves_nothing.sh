#!/usr/bin/env bash
# A run that fails after work has started (the loading path cannot reach its
# target within Control/Max steps) exits 1 with a message naming the entry,
# and leaves no history.csv, summary.json, used.prm nor *.tmp behind; the
# saved packing (Packing/Save as) is not written either. A packing saved by a
# successful run loads back (Packing/Packing source = file) and gives the same
# initial porosity (HDF5 round trip).
# Usage: rve_failed_run_leaves_nothing.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
common=(--set "Packing/Number of spheres=200" --set "Output/Progress=false"
        --set "Loading/Target strain=0.005")
"$bin/rve" "$src/examples/rve/triaxial_dry.prm" --output "$work/bad" "${common[@]}" \
  --set "Control/Max steps=2000" --set "Loading/Target strain=0.5" \
  --set "Packing/Save as=p.h5" > bad.log 2>&1
rc=$?
[ $rc -eq 1 ] || { echo "FAIL: exit $rc, expected 1"; cat bad.log; fail=1; }
grep -q "Max steps" bad.log || { echo "FAIL: message does not name Control/Max steps"; cat bad.log; fail=1; }
left=$(ls -A "$work/bad" 2>/dev/null)
[ -z "$left" ] || { echo "FAIL: files left after a failed run: $left"; fail=1; }
# round trip of a saved packing
"$bin/rve" "$src/examples/rve/triaxial_dry.prm" --output "$work/good" "${common[@]}" \
  --set "Packing/Save as=p.h5" > good.log 2>&1 || { echo "FAIL: good run"; cat good.log; fail=1; }
[ -s "$work/good/p.h5" ] || { echo "FAIL: packing not saved"; fail=1; }
"$bin/rve" "$src/examples/rve/triaxial_dry.prm" --output "$work/load" "${common[@]}" \
  --set "Packing/Packing source=file" --set "Packing/File=$work/good/p.h5" > load.log 2>&1 ||
  { echo "FAIL: load run"; cat load.log; fail=1; }
a=$(grep '"initial_porosity"' "$work/good/summary.json")
b=$(grep '"initial_porosity"' "$work/load/summary.json")
[ "$a" = "$b" ] || { echo "FAIL: loaded packing differs: $a vs $b"; fail=1; }
"$bin/rve" "$src/examples/rve/triaxial_dry.prm" --output "$work/missing" "${common[@]}" \
  --set "Packing/Packing source=file" --set "Packing/File=$work/nope.h5" > missing.log 2>&1
[ $? -eq 2 ] && grep -q "nope.h5" missing.log || { echo "FAIL: missing packing file not named"; cat missing.log; fail=1; }
[ $fail -eq 0 ] && echo "ok"
exit $fail
