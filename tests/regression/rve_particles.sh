#!/usr/bin/env bash
# Particle output of rve (Output/Particle interval, docs/rve.md "Particle
# output"): a wet and a dry triaxial of 120 spheres to 0.5 % strain and a wet
# wall box (0.2 %) write the cell every few history rows; tests/support/check_particles.py parses every
# .pvd and .vtu (xml.etree, the zlib arrays decoded) and checks, for each
# output, that the spheres are the cell's (summary.json "spheres"), that the
# lines are the row's contacts (coordination x N / 2 of history.csv) plus its
# bridges (history.csv "bridges"; distant ones by state), that the file's
# step is the row's, the VTK cell types, that each line runs from its
# sphere's centre over r1 + r2 + gap, the force signs (compression positive), the box
# volume (sum 4/3 pi r^3 / (1 - porosity), 1e-4). Also: history.csv is byte
# for byte that of the run without particle output; a negative interval is
# an input error naming the entry (exit 2); a failing run (Control/Max steps
# exceeded) leaves no particle file.
# Usage: rve_particles.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
check="$src/tests/support/check_particles.py"
fail=0
small=(--set "Packing/Number of spheres=120" --set "Output/Progress=false"
       --set "Output/History rows=10" --set "Loading/Target strain=0.005"
       --set "Capillary bridges/Table cache directory=$work/tables")
run() { # name prm interval [args...]
  local name=$1 prm=$2 every=$3; shift 3
  "$bin/rve" "$src/examples/rve/$prm.prm" --output "$work/$name" "${small[@]}" \
    --set "Output/Particle interval=$every" "$@" > "$name.log" 2>&1
}
if run wet triaxial_wet 3; then
  if /usr/bin/python3 "$check" "$work/wet" --wet --interval 3; then echo "ok   wet"
  else echo "FAIL wet: particle files"; fail=1; fi
else echo "FAIL wet: rve failed"; cat wet.log; fail=1; fi
if run dry triaxial_dry 4; then
  if /usr/bin/python3 "$check" "$work/dry" --interval 4; then echo "ok   dry"
  else echo "FAIL dry: particle files"; fail=1; fi
else echo "FAIL dry: rve failed"; cat dry.log; fail=1; fi
# a wet wall box: the box is the walls, the spheres inside the host cell
if run walls triaxial_walls_wet 2 --set "Output/History rows=5" \
     --set "Loading/Target strain=0.002"; then
  if /usr/bin/python3 "$check" "$work/walls" --wet --interval 2; then echo "ok   walls"
  else echo "FAIL walls: particle files"; fail=1; fi
else echo "FAIL walls: rve failed"; cat walls.log; fail=1; fi
# the output does not change the run
if run dry_off triaxial_dry 0 && cmp -s dry/history.csv dry_off/history.csv &&
   [ ! -e dry_off/particles ]; then
  echo "ok   history.csv unchanged by particle output"
else echo "FAIL history.csv differs with particle output (or files without it)"; fail=1; fi
# bad input: exit 2 before any work, naming the entry
run bad triaxial_dry -1
rc=$?
if [ $rc -eq 2 ] && grep -q "Particle interval" bad.log && [ ! -e bad ]; then
  echo "ok   negative interval rejected"
else echo "FAIL negative interval: exit $rc"; cat bad.log; fail=1; fi
# a failing run leaves no particle file
run failed triaxial_dry 1 --set "Control/Max steps=500"
rc=$?
if [ $rc -ne 0 ] && [ -z "$(find "$work/failed" -name '*.vtu' -o -name '*.pvd' 2>/dev/null)" ]; then
  echo "ok   failed run leaves no particle file"
else echo "FAIL failed run: exit $rc, files: $(find "$work/failed" 2>/dev/null)"; fail=1; fi
exit $fail
