#!/usr/bin/env bash
# Mesh study of the vertical cut (examples/slope/slope_continuum.prm: c' = 0,
# phi' = psi = 30 deg, p_s = 20 kPa, H = 3 m, gravity increase to collapse) on
# three meshes (0, 1, 2 global refinements: 128, 512, 2048 cells) for FE_Q(1)
# (full integration, and B-bar) and FE_Q(2) (full and reduced integration).
# Prints the critical gravity factor, its error against the log-spiral upper
# bound of Chen (1975) (summary.json "analytic") and the wall time per run.
# Usage (repository root): bash examples/slope/mesh_study.sh [BIN_DIR] [NP] [OUT]
# Takes about 15 min on a loaded 2-core machine (FE_Q(2) full, 2048 cells: 7 min).
set -euo pipefail
bin=${1:-build/bin}; np=${2:-1}; out=${3:-out/slope_mesh_study}
here=$(cd "$(dirname "$0")" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$out"
printf "%-6s %-8s %4s %6s %6s %10s %10s %9s %9s\n" degree variant ref cells dofs lambda_FE bound error_% wall_s
for variant in "1 full false" "1 b-bar true" "2 full false" "2 reduced false"; do
  set -- $variant; deg=$1; name=$2; bbar=$3
  quad=full; [ "$name" = reduced ] && quad=reduced
  for r in 0 1 2; do
    dir=$out/q${deg}_${name}_r$r
    mpiexec -n "$np" --oversubscribe "$bin/fe2" "$here/slope_continuum.prm" \
      --output "$dir" --set "Macro/Global refinements=$r" --set "Output/Write fields=false" \
      --set "Macro/Finite element degree=$deg" --set "Macro/Quadrature=$quad" \
      --set "Macro/B-bar=$bbar" > "$dir.log" 2>&1 || { echo "run $dir failed, see $dir.log"; exit 1; }
    python3 - "$dir/summary.json" "$deg" "$name" "$r" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print("%-6s %-8s %4s %6d %6d %10.4f %10.4f %+9.2f %9.1f" % (sys.argv[2], sys.argv[3], sys.argv[4],
      s["cells"], s["dofs"], s["limit_gravity_factor"], s["analytic"], 100 * s.get("relative_error", float("nan")),
      s["wall_time_s"]))
PY
  done
done
