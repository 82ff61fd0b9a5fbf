#!/usr/bin/env bash
# Bad input files and unusable output directories are user errors, found
# before any work (issue 19). Guards against: exit 1 (a crash) instead of 2 for
# a non-HDF5, truncated or corrupt packing, an unwritable --output, a missing
# mesh, a corrupt or NaN-holding bridge table, an out-of-range .prm; messages
# that repeat their prefix ("rve: error: rve: ...") or omit the operating
# system's reason; a failed run that leaves an empty output directory or a
# lone used.prm; an input file that a failed run overwrites; a stack trace
# from trial_roughness --help. Each case: the exit code (2), the message names
# the file and entry (and the OS reason for files the OS refused), the output
# directory does not exist afterwards, the input file is unchanged (checksum).
# Usage: fault_bad_input_files.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
small=(--set "Packing/Number of spheres=60" --set "Output/Progress=false"
       --set "Loading/Target strain=0.002")
rve_prm="$src/examples/rve/triaxial_dry.prm"
fe2_prm="$src/examples/footing/footing_continuum.prm"
# check NAME CODE OUTDIR PATTERN... -- COMMAND...: exit CODE, every PATTERN in
# the output (grep -E), OUTDIR absent afterwards, no doubled "X: error: X:".
check() {
  local name=$1 code=$2 out=$3; shift 3
  local pats=()
  while [ "$1" != "--" ]; do pats+=("$1"); shift; done; shift
  "$@" > "$name.log" 2>&1; local rc=$?
  local bad=""
  [ "$rc" -eq "$code" ] || bad="exit $rc, expected $code"
  for p in "${pats[@]}"; do grep -qE -- "$p" "$name.log" || bad="$bad; lacks '$p'"; done
  grep -qE '(rve|fe2|trial_roughness): error: (rve|fe2|trial_roughness):' "$name.log" \
    && bad="$bad; repeated prefix"
  grep -q "Stacktrace" "$name.log" && bad="$bad; stack trace"
  [ -n "$out" ] && [ -e "$out" ] && bad="$bad; left $out: $(ls -A "$out" | tr '\n' ' ')"
  if [ -n "$bad" ]; then echo "FAIL $name: $bad"; cat "$name.log"; fail=1
  else echo "ok   $name: exit $code, $(grep -v -m1 -E 'micro::Cell|spheres, time step' "$name.log" | cut -c1-150)"; fi
}
# a real packing to corrupt (rve Packing/Save as)
"$bin/rve" "$rve_prm" --output good "${small[@]}" --set "Packing/Save as=p.h5" > good.log 2>&1 \
  || { echo "FAIL: the run that saves a packing"; cat good.log; exit 1; }
head -c 1500 good/p.h5 > trunc.h5
echo "not hdf5" > junk.h5
cp good/p.h5 nan.h5
/usr/bin/python3 - <<'PY' || { echo "FAIL: h5py"; fail=1; }
import h5py, numpy as np
with h5py.File("nan.h5", "r+") as f:
    r = f["radius"][:]; r[3] = np.nan; f["radius"][...] = r
PY
sums() { md5sum junk.h5 trunc.h5 nan.h5; }
before=$(sums)
for f in junk trunc nan; do
  check "rve packing $f" 2 "o_$f" "Packing/File" "$f.h5" -- \
    "$bin/rve" "$rve_prm" --output "o_$f" "${small[@]}" \
    --set "Packing/Packing source=file" --set "Packing/File=$f.h5"
done
[ "$(sums)" = "$before" ] || { echo "FAIL: an input packing changed"; fail=1; }

# unwritable output: under a regular file, and a read-only directory (root
# may write anywhere: the check is skipped for root then)
touch plain
check "rve --output under a file" 2 "" "plain/x" "Not a directory" -- \
  "$bin/rve" "$rve_prm" --output plain/x "${small[@]}"
check "fe2 --output under a file" 2 "" "plain/x" "Not a directory" -- \
  "$bin/fe2" "$fe2_prm" --output plain/x
mkdir -p ro; chmod 555 ro
if [ "$(id -u)" -ne 0 ]; then
  check "rve --output read-only" 2 "ro/x" "ro/x" "Permission denied" -- \
    "$bin/rve" "$rve_prm" --output ro/x "${small[@]}"
fi
# a missing mesh: exit 2, named with the OS reason, no output directory
check "fe2 missing mesh" 2 "o_mesh" "Macro/Mesh file" "nomesh.msh" "No such file" -- \
  "$bin/fe2" "$fe2_prm" --output o_mesh --set "Macro/Mesh file=nomesh.msh"
# a missing parameter file: the OS reason
check "rve missing .prm" 2 "" "missing.prm" "No such file" -- "$bin/rve" missing.prm
# out of range .prm entry: exit 2 naming file, entry and the allowed range
printf 'subsection Packing\n  set Number of spheres = -5\nend\n' > range.prm
check "rve out-of-range entry" 2 "" "range.prm" "Number of spheres" "Integer range" -- \
  "$bin/rve" range.prm
check "fe2 out-of-range --set" 2 "" "Loading/Maximum step" "Double 0...1" -- \
  "$bin/fe2" "$fe2_prm" --output o_range --set "Loading/Maximum step=-1"

# bridge table cache: a corrupt file and one with a NaN force are errors naming
# the file, and are not overwritten by a rebuilt table
wet=(--set "Capillary bridges/Enabled=true" --set "Capillary bridges/Model=table"
     --set "Capillary bridges/Table cache directory=$work/cache"
     --set "Capillary bridges/Suction=10e3")
"$bin/rve" "$rve_prm" --output wet "${small[@]}" "${wet[@]}" > wet.log 2>&1 \
  || { echo "FAIL: the wet run that caches a table"; tail -5 wet.log; fail=1; }
table=$(ls cache/*.h5 | head -1)
if [ -n "$table" ]; then
  cp "$table" table.orig
  /usr/bin/python3 - "$table" <<'PY' || { echo "FAIL: h5py table"; fail=1; }
import h5py, numpy as np, sys
with h5py.File(sys.argv[1], "r+") as f:
    d = f["force"][:]; d.flat[17] = np.nan; f["force"][...] = d
PY
  sum=$(md5sum < "$table")
  check "rve NaN in bridge table" 2 "o_nan_table" "Table cache directory" "force entry 17 is not finite" "$(basename "$table")" -- \
    "$bin/rve" "$rve_prm" --output o_nan_table "${small[@]}" "${wet[@]}"
  [ "$(md5sum < "$table")" = "$sum" ] || { echo "FAIL: the NaN table was overwritten"; fail=1; }
  head -c 3000 table.orig > "$table"
  sum=$(md5sum < "$table")
  check "rve truncated bridge table" 2 "o_trunc_table" "Table cache directory" "$(basename "$table")" -- \
    "$bin/rve" "$rve_prm" --output o_trunc_table "${small[@]}" "${wet[@]}"
  [ "$(md5sum < "$table")" = "$sum" ] || { echo "FAIL: the truncated table was overwritten"; fail=1; }
fi

# trial_roughness: --help prints its usage (exit 0), bad options exit 2
check "trial_roughness --help" 0 "" "usage: trial_roughness" "--pressure" -- \
  "$bin/trial_roughness" --help
check "trial_roughness bad number" 2 "" "--steps" -- \
  "$bin/trial_roughness" "$src/examples/footing/footing_fe2.prm" --steps x
check "trial_roughness missing .prm" 2 "" "nope.prm" -- "$bin/trial_roughness" nope.prm
exit $fail
