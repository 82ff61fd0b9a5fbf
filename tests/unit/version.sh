#!/usr/bin/env bash
# `--version` of every executable: exit 0 before any other work (no parameter
# file, no MPI start), one line "NAME VERSION (git DESCRIBE)" with VERSION the
# project(VERSION) of CMakeLists.txt and DESCRIBE the `git describe --always
# --tags --dirty` of the source at configure time: "unknown" outside git,
# otherwise naming a commit of this repository (the hash after -g, the bare
# hash, or a tag). Also `rve FILE --version` prints the version only.
# Usage: version.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$(cd "$1" && pwd); src=$(cd "$2" && pwd); work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
version=$(sed -n 's/^project(unsat_fe2 VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
[ -n "$version" ] || { echo "FAIL: no project version in CMakeLists.txt"; exit 1; }
fail=0
for exe in rve fe2 dem_bench bridge_bench trial_roughness trial_cost; do
  out=$("$bin/$exe" --version 2> err.txt); rc=$?
  if [ $rc != 0 ] || [ -s err.txt ]; then
    echo "FAIL $exe --version: exit $rc, stderr: $(cat err.txt)"; fail=1; continue
  fi
  re="^$exe ${version//./\\.} \(git (.+)\)$"
  if [ "$(printf '%s\n' "$out" | wc -l)" != 1 ] || ! [[ $out =~ $re ]]; then
    echo "FAIL $exe --version printed '$out'"; fail=1; continue
  fi
  describe=${BASH_REMATCH[1]}
  if [ "$describe" = unknown ]; then
    if git -C "$src" rev-parse --git-dir > /dev/null 2>&1; then
      echo "FAIL $exe: 'unknown' although $src is a git tree"; fail=1
    fi
  else
    d=${describe%-dirty}
    if [[ $d =~ -g([0-9a-f]+)$ ]]; then ref=${BASH_REMATCH[1]}; else ref=$d; fi
    if ! git -C "$src" rev-parse --verify -q "$ref^{commit}" > /dev/null; then
      echo "FAIL $exe: '$describe' names no commit of $src"; fail=1
    fi
  fi
  echo "ok   $out"
done
out=$("$bin/rve" "$src/examples/rve/triaxial_wet.prm" --version)
[[ $out =~ ^rve\ $version ]] || { echo "FAIL rve FILE --version printed '$out'"; fail=1; }
exit $fail
