#!/usr/bin/env bash
# The FE² footing of footing_fe2.prm dry and at two suctions, each beside the
# continuum surrogate calibrated from the same DEM cells (Coupling/Fidelity =
# continuum) and the analytic value; writes out/footing_suction/table.csv
# and prints it (columns: docs/fe2.md, "Footing suction study"). Usage (from the repository root):
#   bash examples/footing/suction_study.sh [BIN_DIR] [RANKS] [SUCTIONS...]
#   (defaults: build/bin, 2, 20e3 100e3; as root export
#    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1)
#   WET_SETTLEMENT (default 0.08 m) is the settlement ramp of the wet runs
#   (their capacity is ~3x the dry one, so they need a longer ramp).
# Analytic value (weightless soil under the surcharge q, Prandtl-Reissner):
#   q_u = c N_c + q N_q with the calibrated friction angle phi (plane-strain
#   tests: Coupling/Calibration test = auto in 2D) and the
#   apparent cohesion c = p_s tan phi of the calibrated suction stress p_s
#   (PHYSICS.md §4); taken from the continuum run's summary.json.
# Cost: each DEM run is one footing_fe2 run (docs/fe2.md: ~6 min dry on 2
#   ranks), a wet one ~2-3x that.
set -eu
bin=${1:-build/bin}; np=${2:-2}; shift $(( $# > 2 ? 2 : $# )) || true
suctions=${*:-"20e3 100e3"}
out=out/footing_suction
mkdir -p "$out"
prm=examples/footing/footing_fe2.prm
run() { # name, extra --set arguments
  local name=$1; shift
  echo "== $name" >&2
  mpiexec -n "$np" --oversubscribe "$bin/fe2" "$prm" --output "$out/$name" "$@" \
    > "$out/$name.log" 2>&1 || { echo "fe2 failed, see $out/$name.log" >&2; exit 1; }
}
run dry_full
# the continuum has no DEM noise: Newton to its own tolerance (no noise acceptance)
cont=(--set "Coupling/Fidelity=continuum" --set "Macro/Newton noise tolerance=0"
      --set "Macro/Max Newton iterations=30")
run dry_continuum "${cont[@]}"
for s in $suctions; do
  wet=(--set "Capillary bridges/Enabled=true" --set "Loading/Suction=$s"
       --set "Loading/Maximum settlement=${WET_SETTLEMENT:-0.08}")
  run "wet_${s}_full" "${wet[@]}"
  run "wet_${s}_continuum" "${wet[@]}" "${cont[@]}"
done
python3 - "$out" $suctions <<'PY'
import json, math, sys
out, suctions = sys.argv[1], ["0"] + sys.argv[2:]
rows = ["suction_Pa,q_full_Pa,full_settlement_m,full_plateau,q_continuum_Pa,q_analytic_Pa,phi_deg,p_s_Pa,c_app_Pa,full_wall_s,continuum_wall_s"]
for s in suctions:
    tag = "dry" if s == "0" else "wet_" + s
    f = json.load(open(f"{out}/{tag}_full/summary.json"))
    c = json.load(open(f"{out}/{tag}_continuum/summary.json"))
    cal = c["calibration"]; phi = math.radians(cal["friction_angle_deg"])
    ps = 0.0
    if s != "0":
        ps = float(cal["suction_stress_table"].split(",")[-1].split(":")[1])
    capp = ps * math.tan(phi) + cal["cohesion"]
    # full_plateau 1: the FE² curve levelled off (a capacity); 0: q_full is the last
    # converged pressure (end of the ramp or Newton stalled), a lower bound
    plateau = 1 if f["message"].startswith("peak load") else 0
    rows.append(f"{float(s):g},{f['limit_pressure_Pa']:.6g},{f['settlement_at_end_m']:.4g},{plateau},"
                f"{c['limit_pressure_Pa']:.6g},{c['analytic']:.6g},"
                f"{cal['friction_angle_deg']:.4g},{ps:.5g},{capp:.5g},{f['wall_time_s']:.4g},{c['wall_time_s']:.4g}")
open(f"{out}/table.csv", "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
PY
