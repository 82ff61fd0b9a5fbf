#!/usr/bin/env bash
# The FE² footing of footing_fe2.prm dry and at two suctions, each beside the
# continuum surrogate calibrated from the same DEM cells (Coupling/Fidelity =
# continuum) and the analytic value; writes out/footing_suction/table.csv
# and prints it (columns: docs/fe2.md, "Footing suction study"). Usage (from the repository root):
#   bash examples/footing/suction_study.sh [BIN_DIR] [RANKS] [SUCTIONS...]
#   (defaults: build/bin, 2, 20e3 100e3; as root export
#    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1)
#   RAMP (default 0.25 m) is the settlement ramp of the FE² runs; they run the
#   long-ramp protocol of
#   docs/notes/2026-12-18-why-the-footing-stalls.md: steps accepted at their best iterate up to 6 % of the residual
#   scale (Newton patience 3, stagnation ratio 0.98), no peak stop.
#   Every curve is also read at a settlement of 10 % of the footing width
#   (the s/B = 10 % criterion of a footing without a clear peak); the
#   continuum runs go to SB (default 0.10 m = 10 % of the 1 m footing) without
#   a peak stop, so that they reach it. Each suction also runs the continuum
#   calibrated further: softening from the cells' peak to their residual
#   friction angle (Coupling/Calibration softening plastic strain = KR,
#   default 0.03), E and nu from the tests' secant at half the peak
#   (Coupling/Calibration stiffness = true).
# Analytic value (weightless soil under the surcharge q, Prandtl-Reissner):
#   q_u = c N_c + q N_q with the calibrated friction angle phi (plane-strain
#   tests: Coupling/Calibration test = auto in 2D) and the
#   apparent cohesion c = p_s tan phi of the calibrated suction stress p_s
#   (docs/physics.md §4); taken from the continuum run's summary.json.
# Cost (Dec 18, 2 ranks, quiet): FE² dry 6 min, wet 4-6 min (they stall
#   earlier); the continuum runs 5-10 s each (most of it the calibration);
#   16 min in all.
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
full=(--set "Loading/Maximum settlement=${RAMP:-0.25}" --set "Loading/Initial step=0.006"
      --set "Loading/Maximum step=0.02" --set "Loading/Minimum step=1.2e-3"
      --set "Macro/Newton noise tolerance=6e-2" --set "Macro/Newton stagnation ratio=0.98"
      --set "Macro/Newton patience=3" --set "Loading/Stop at peak=false")
run dry_full "${full[@]}"
# the continuum has no DEM noise: Newton to its own tolerance (no noise acceptance)
cont=(--set "Coupling/Fidelity=continuum" --set "Macro/Newton noise tolerance=0"
      --set "Macro/Max Newton iterations=30" --set "Loading/Maximum settlement=${SB:-0.10}"
      --set "Loading/Stop at peak=false")
run dry_continuum "${cont[@]}"
soft=(--set "Coupling/Calibration softening plastic strain=${KR:-0.03}"
      --set "Coupling/Calibration stiffness=true")
run dry_softening "${cont[@]}" "${soft[@]}"
for s in $suctions; do
  wet=(--set "Capillary bridges/Enabled=true" --set "Loading/Suction=$s")
  run "wet_${s}_full" "${wet[@]}" "${full[@]}"
  run "wet_${s}_continuum" "${wet[@]}" "${cont[@]}"
  run "wet_${s}_softening" "${wet[@]}" "${cont[@]}" "${soft[@]}"
done
python3 - "$out" $suctions <<'PY'
import csv, json, math, sys
out, suctions = sys.argv[1], ["0"] + sys.argv[2:]
def curve(name):
    # (settlement, pressure) of the footing stage's steps
    return [(float(x["settlement_m"]), float(x["pressure_Pa"]))
            for x in csv.DictReader(l for l in open(f"{out}/{name}/curve.csv") if l[:1] != "#")
            if x["stage"] == "footing"]
def tail(name, span=0.03):
    # FE² curve over its last `span` of settlement: mean pressure and the slope
    # of a least-squares line, as a share of that mean per cm
    r = curve(name)
    t = [p for p in r if p[0] >= r[-1][0] - span]
    n = len(t); ms = sum(p[0] for p in t) / n; mq = sum(p[1] for p in t) / n
    sxx = sum((p[0] - ms) ** 2 for p in t)
    slope = sum((p[0] - ms) * (p[1] - mq) for p in t) / sxx if sxx > 0 else float("inf")
    return mq, slope * 0.01 / mq
def footing_width(name):
    for line in open(f"{out}/{name}/used.prm"):
        w = line.split("#")[0].split()
        if w[:3] == ["set", "Footing", "width"]:
            return float(w[4])
    raise SystemExit(f"no Footing width in {out}/{name}/used.prm")
def at(name, s_read):
    # pressure at the settlement s_read, linear between the two steps around
    # it; nan when the run ended before it
    r = [(0.0, 0.0)] + curve(name)
    for (s0, q0), (s1, q1) in zip(r, r[1:]):
        if s0 <= s_read <= s1 and s1 > s0:
            return q0 + (q1 - q0) * (s_read - s0) / (s1 - s0)
    return float("nan")
rows = ["suction_Pa,q_full_Pa,q_full_tail_mean_Pa,full_settlement_m,full_plateau,q_continuum_Pa,q_analytic_Pa,phi_deg,p_s_Pa,c_app_Pa,full_wall_s,continuum_wall_s,q_full_10pctB_Pa,q_continuum_10pctB_Pa,q_softening_Pa,q_softening_10pctB_Pa,q_analytic_residual_Pa,phi_residual_deg,E_secant_Pa"]
for s in suctions:
    tag = "dry" if s == "0" else "wet_" + s
    f = json.load(open(f"{out}/{tag}_full/summary.json"))
    c = json.load(open(f"{out}/{tag}_continuum/summary.json"))
    r = json.load(open(f"{out}/{tag}_softening/summary.json"))
    cal = c["calibration"]; phi = math.radians(cal["friction_angle_deg"])
    ps = 0.0
    if s != "0":
        ps = float(cal["suction_stress_table"].split(",")[-1].split(":")[1])
    capp = ps * math.tan(phi) + cal["cohesion"]
    # full_plateau 1: the FE² curve levelled off over its last 3 cm (the fitted
    # line rises by less than 2 % of its mean per cm: a capacity, read
    # q_full_tail_mean_Pa); 0: still rising, q_full_Pa is a lower bound
    tmean, trate = tail(f"{tag}_full")
    s_b = 0.1 * footing_width(f"{tag}_full")
    plateau = 1 if trate < 0.02 else 0
    rows.append(f"{float(s):g},{f['peak_pressure_Pa']:.6g},{tmean:.6g},{f['settlement_at_end_m']:.4g},{plateau},"
                f"{c['peak_pressure_Pa']:.6g},{c['analytic']:.6g},"
                f"{cal['friction_angle_deg']:.4g},{ps:.5g},{capp:.5g},{f['wall_time_s']:.4g},{c['wall_time_s']:.4g},"
                f"{at(tag + '_full', s_b):.6g},{at(tag + '_continuum', s_b):.6g},"
                f"{r['peak_pressure_Pa']:.6g},{at(tag + '_softening', s_b):.6g},{r['analytic_residual']:.6g},"
                f"{min(r['calibration']['residual_friction_angle_deg'], cal['friction_angle_deg']):.4g},"
                f"{r['calibration']['youngs_modulus']:.4g}")
# the units line of every CSV of the project (docs/design.md): from the names' suffixes
units = [next((u for suf, u in (("_Pa", "Pa"), ("_m", "m"), ("_s", "s"), ("_deg", "deg"))
               if c.endswith(suf)), "-") for c in rows[0].split(",")]
rows.insert(1, "# units: " + ",".join(units))
open(f"{out}/table.csv", "w").write("\n".join(rows) + "\n")
print("\n".join(rows))
PY
