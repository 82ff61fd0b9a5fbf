#!/usr/bin/env bash
# fe2 rejects bad input before any work (no curve.csv written), with a clear
# message: an unknown .prm entry (names entry, file, line; exit 2), a suction
# stress table that is not monotonic (names the entry; exit 2), a mesh file
# with an inverted (self-intersecting) cell (names the mesh; exit != 0); a
# suction stage (Loading/Type = suction change) with a negative Final suction
# (names the file, the entry and the range; exit 2), one whose wet-cell
# calibration suctions fall outside the bridge table's s* range (names
# Loading/Final suction and the s* range; exit 2, before the calibration),
# a water-table stage on a uniform field (names both entries; exit 2), an
# FE² suction stage that would dry the cells (below Coupling/Minimum suction)
# and one with adaptive fidelity (names the allowed fidelities); an
# inter-particle friction angle out of range (names the file, the entry and
# the range [0, 89]; exit 2) and one given with the deprecated friction
# coefficient (names both entries; exit 2).
# Usage: fe2_bad_input.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; work=$3
mkdir -p "$work"; cd "$work" || exit 1
rm -rf o*
fail=0
check() { # name expected-exit-code(or "nonzero") pattern outdir command...
  local name=$1 code=$2 pat=$3 outdir=$4; shift 4
  "$@" >out.txt 2>err.txt; local rc=$?
  if [ "$code" = nonzero ]; then [ "$rc" -ne 0 ] || { echo "FAIL $name: exit 0"; fail=1; return; }
  elif [ "$rc" -ne "$code" ]; then echo "FAIL $name: exit $rc, expected $code"; cat err.txt; fail=1; return; fi
  if ! grep -qi -- "$pat" err.txt out.txt; then echo "FAIL $name: output lacks '$pat'"; cat err.txt; fail=1; return; fi
  if [ -e "$outdir/curve.csv" ]; then echo "FAIL $name: work was done ($outdir/curve.csv exists)"; fail=1; return; fi
  echo "ok   $name"
}
printf 'subsection Macro\n  set Dimension = 2\n  set Cells under footng = 4\nend\nsubsection Output\n  set Directory = o1\nend\n' > unknown.prm
check "unknown entry named" 2 "Cells under footng" o1 "$bin/fe2" unknown.prm
check "unknown entry file" 2 "unknown.prm" o1 "$bin/fe2" unknown.prm
check "unknown entry line" 2 "3" o1 "$bin/fe2" unknown.prm
printf 'subsection Material\n  set Suction stress table = 0:0, 20e3:10e3, 10e3:12e3\nend\nsubsection Output\n  set Directory = o2\nend\n' > table.prm
check "non-monotonic suction table" 2 "Suction stress table" o2 "$bin/fe2" table.prm
# Two quads in UCD format; the second has its vertices in bow-tie order.
cat > bad.ucd <<'UCD'
6 2 0 0 0
1 0 0 0
2 1 0 0
3 2 0 0
4 0 1 0
5 1 1 0
6 2 1 0
1 0 quad 1 2 5 4
2 0 quad 2 3 5 6
UCD
printf 'subsection Macro\n  set Mesh file = bad.ucd\nend\nsubsection Loading\n  set Self weight = false\nend\nsubsection Output\n  set Directory = o3\nend\n' > mesh.prm
check "inverted mesh cell" nonzero "mesh" o3 "$bin/fe2" mesh.prm
# suction stages (examples/slope/slope_wetting_linear.prm, slope_fe2.prm)
ex=$2/examples
sed -e 's/Final suction *= *0/Final suction = -5e3/' -e 's|out/slope_wetting_linear|o4|' \
  "$ex/slope/slope_wetting_linear.prm" > negative.prm
check "negative final suction: entry" 2 "Final suction" o4 "$bin/fe2" negative.prm
check "negative final suction: file" 2 "negative.prm" o4 "$bin/fe2" negative.prm
check "negative final suction: range" 2 "Double 0\.\.\.MAX_DOUBLE" o4 "$bin/fe2" negative.prm
check "negative final suction (--set): range" 2 "Double 0\.\.\.MAX_DOUBLE" o4 "$bin/fe2" \
  "$ex/slope/slope_wetting_linear.prm" --output o4 --set "Loading/Final suction=-5e3"
# D50 = 20 um: s* = s R / gamma = 0.027 at 200 Pa, below Table smallest s* = 0.1
sstar=(--output o5 --set "Coupling/Fidelity=continuum" --set "Loading/Type=suction change"
       --set "Loading/Final suction=200" --set "Capillary bridges/Table cache directory=")
check "suction stage outside s* range: entry" 2 "Loading/Final suction" o5 "$bin/fe2" "$ex/slope/slope_fe2.prm" "${sstar[@]}"
check "suction stage outside s* range: range" 2 "s\*" o5 "$bin/fe2" "$ex/slope/slope_fe2.prm" "${sstar[@]}"
if grep -q "calibrating" err.txt; then echo "FAIL s* range: checked only after the calibration"; fail=1; fi
# FE² cells must stay wet: Final suction below Coupling/Minimum suction (100 Pa)
full=(--output o7 --set "Coupling/Fidelity=full" --set "Loading/Type=suction change"
      --set "Loading/Final suction=50" --set "Capillary bridges/Table cache directory=")
check "FE² suction stage below Minimum suction: entry" 2 "Loading/Final suction" o7 "$bin/fe2" "$ex/slope/slope_fe2.prm" "${full[@]}"
check "FE² suction stage below Minimum suction: range" 2 "Minimum suction = 100 Pa" o7 "$bin/fe2" "$ex/slope/slope_fe2.prm" "${full[@]}"
check "adaptive suction stage" 2 "material, continuum or full" o7 "$bin/fe2" "$ex/slope/slope_fe2.prm" \
  --output o7 --set "Coupling/Fidelity=adaptive" --set "Loading/Type=suction change"
check "water table stage on a uniform field" 2 "Suction distribution" o6 "$bin/fe2" "$ex/slope/slope_wetting_linear.prm" \
  --output o6 --set "Loading/Suction change=water table"
# the DEM cell's friction (docs/architecture.md, "One vocabulary")
fric=(--output o8 --set "Coupling/Fidelity=full")
check "friction angle out of range: entry" 2 "Inter-particle friction angle" o8 "$bin/fe2" "$ex/footing/footing_fe2.prm" \
  "${fric[@]}" --set "Micro/Inter-particle friction angle=95"
check "friction angle out of range: range" 2 "Double 0\.\.\.89" o8 "$bin/fe2" "$ex/footing/footing_fe2.prm" \
  "${fric[@]}" --set "Micro/Inter-particle friction angle=95"
sed -e 's|^subsection Micro|subsection Micro\n  set Inter-particle friction angle = 95|' \
  -e 's|out/footing_fe2|o8|' "$ex/footing/footing_fe2.prm" > friction.prm
check "friction angle out of range: file" 2 "friction.prm" o8 "$bin/fe2" friction.prm
check "friction angle and coefficient: angle" 2 "Micro/Inter-particle friction angle = 30" o8 "$bin/fe2" \
  "$ex/footing/footing_fe2.prm" "${fric[@]}" --set "Micro/Inter-particle friction angle=30" \
  --set "Micro/Friction coefficient=0.3"
check "friction angle and coefficient: coefficient" 2 "Micro/Inter-particle friction coefficient = 0.3" o8 "$bin/fe2" \
  "$ex/footing/footing_fe2.prm" "${fric[@]}" --set "Micro/Inter-particle friction angle=30" \
  --set "Micro/Friction coefficient=0.3"
exit $fail
