#!/usr/bin/env bash
# Packing/Save state (docs/rve.md, "Output files"): which packing Save as writes.
# A 200-sphere dry triaxial to 2 % strain saves its packing twice:
# - initial (the default): loaded back, its initial porosity is the run's own
#   (summary.json initial_porosity, the same digits: HDF5 round trip);
# - final: loaded back, its initial porosity is the porosity of the first
#   run's last history row (that row is measured at the last step of the path;
#   the packing is saved after it: tolerance 1e-4 absolute) and differs from the
#   initial porosity by more than 10 times that tolerance (a final state that
#   is not the initial one: the 2 % strain changes the porosity by ~1e-2).
# Save state = final with Loading/Path = calibration is an input error (exit 2)
# naming the entry.
# Usage: rve_save_state.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
prm="$src/examples/rve/triaxial_dry.prm"
common=(--set "Packing/Number of spheres=200" --set "Output/Progress=false"
        --set "Loading/Target strain=0.02")
for st in initial final; do
  "$bin/rve" "$prm" --output "$work/$st" "${common[@]}" --set "Packing/Save as=p.h5" \
    --set "Packing/Save state=$st" > "$st.log" 2>&1 || { echo "FAIL: $st run"; cat "$st.log"; exit 1; }
  "$bin/rve" "$prm" --output "$work/load_$st" "${common[@]}" --set "Packing/Packing source=file" \
    --set "Packing/File=$work/$st/p.h5" > "load_$st.log" 2>&1 ||
    { echo "FAIL: load of the $st packing"; cat "load_$st.log"; exit 1; }
done
python3 - "$work" <<'PY' || fail=1
import csv, json, os, sys
w = sys.argv[1]
s = lambda d: json.load(open(os.path.join(w, d, "summary.json")))
rows = list(csv.DictReader(l for l in open(os.path.join(w, "final", "history.csv")) if l[:1] != "#"))
last = float(rows[-1]["porosity"])
n0, ni, nf = s("initial")["initial_porosity"], s("load_initial")["initial_porosity"], s("load_final")["initial_porosity"]
ok = True
if ni != n0:
    print("FAIL: initial state: loaded porosity %r, run's %r" % (ni, n0)); ok = False
if abs(nf - last) > 1e-4:
    print("FAIL: final state: loaded porosity %.6f, last row %.6f" % (nf, last)); ok = False
if abs(nf - n0) <= 1e-3:
    print("FAIL: final state: loaded porosity %.6f is the initial one %.6f" % (nf, n0)); ok = False
print("save state: initial %.6f loaded %.6f; final row %.6f loaded %.6f" % (n0, ni, last, nf))
sys.exit(0 if ok else 1)
PY
"$bin/rve" "$prm" --output "$work/cal" "${common[@]}" --set "Loading/Path=calibration" \
  --set "Packing/Save as=p.h5" --set "Packing/Save state=final" > cal.log 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "Save state" cal.log || { echo "FAIL: calibration + final: exit $rc"; cat cal.log; fail=1; }
[ $fail -eq 0 ] && echo "rve_save_state: ok"
exit $fail
