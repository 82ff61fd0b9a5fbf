#!/usr/bin/env bash
# Mesh study of the Prandtl check: examples/footing/footing_continuum.prm on
# three meshes (0, 1, 2 global refinements: 112, 448, 1792 cells, FE_Q(2)).
# Prints the limit pressure, the error against c N_c (Prandtl) and the wall
# time per mesh for associated flow (psi = phi = 20 deg), and fails (exit 1)
# unless the finest mesh is within 5 %; then the same meshes with a dilatancy
# angle psi = 5 deg < phi, reported only (Prandtl assumes associated flow).
# Usage (repository root):
#   bash examples/footing/mesh_study.sh [BIN_DIR] [NP] [OUT] [QUADRATURE]
# QUADRATURE: reduced (the example's, default) or full (locks: +14 % .. +3 %).
# Takes a few minutes with reduced integration (full: ~5 min more).
set -euo pipefail
bin=${1:-build/bin}; np=${2:-2}; out=${3:-out/footing_mesh_study}; quad=${4:-reduced}
here=$(cd "$(dirname "$0")" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$out"
printf "%-5s %-11s %8s %8s %14s %14s %9s %9s\n" psi refinements cells dofs q_FE_Pa cNc_Pa error_% wall_s
err=1
for psi in 20 5; do
  for r in 0 1 2; do
    dir=$out/psi${psi}_r$r
    mpiexec -n "$np" --oversubscribe "$bin/fe2" "$here/footing_continuum.prm" \
      --output "$dir" --set "Macro/Global refinements=$r" --set "Output/Write fields=false" \
      --set "Macro/Quadrature=$quad" --set "Material/Dilatancy angle=$psi" \
      > "$dir.log" 2>&1 || { echo "run $dir failed, see $dir.log"; exit 1; }
    python3 - "$dir/summary.json" "$r" "$psi" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print("%-5s %-11s %8d %8d %14.1f %14.1f %+9.2f %9.1f" % (sys.argv[3], sys.argv[2], s["cells"], s["dofs"],
      s.get("limit_pressure_Pa", float("nan")), s["analytic"], 100 * s.get("relative_error", float("nan")),
      s["wall_time_s"]))
PY
    [ "$psi" = 20 ] && err=$(python3 -c "import json;print(abs(json.load(open('$dir/summary.json')).get('relative_error', float('nan'))))")
  done
  if [ "$psi" = 20 ]; then
    python3 -c "import sys; sys.exit(0 if $err < 0.05 else 1)" && echo "finest mesh within 5 % of c N_c" \
      || { echo "finest mesh NOT within 5 % of c N_c"; exit 1; }
  fi
done
