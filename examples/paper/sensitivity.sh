#!/usr/bin/env bash
# Sensitivity of the study reproduction to the contact stiffness and the
# loading rate (issue 23): seed 1 of three cases of run.sh (periodic dry
# triaxial and simple shear at 10 kPa, wet wall triaxial at 10 kPa and 100 kPa
# suction), 500 spheres, once at the base parameters (paper.prm: E = 20 MPa,
# I = 1e-3) and once per variant: E = 100 MPa, 1 GPa; I = 1e-2, 1e-4.
# E = 100 MPa regenerates the packing with that E (same seed, same target
# porosity); E = 1 GPa loads the base packing (the generator does not reach
# equilibrium at 1 kPa within its 2e6 steps with grains that stiff), so it
# changes the stiffness alone. Writes DOCS/sensitivity.md (default docs/paper): per variant the
# packing porosity, the limit-state friction angles (triaxial uncorrected,
# simple shear uncorrected and Lade-Duncan-corrected, from the rve's
# summary.json lode_limit_states) and the wet case's initial S_r [%] and
# effective (sigma + s chi + B) limit-state angle, with the CPU seconds.
#
#   examples/paper/sensitivity.sh [--bin DIR] [--out DIR] [--docs DIR]
#
# Cost: ~8 min of one core (E = 1 GPa and I = 1e-4 take 7x and 10x the steps);
# finished variants are kept (run.sh resumes), so a rerun only writes the table.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin="$root/build/bin"
out="$root/out/sens"
docs="$root/docs/paper"
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin=$2; shift ;;
    --out) out=$2; shift ;;
    --docs) docs=$2; shift ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "sensitivity.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
cases="tx_p_10 ss_p_10 wtx_w_10_100"
variants=("base" "E1e8 Material/Young modulus=1e8" "E1e9 Material/Young modulus=1e9"
          "I1e-2 Loading/Inertial number=1e-2" "I1e-4 Loading/Inertial number=1e-4")
for v in "${variants[@]}"; do
  name=${v%% *}
  set_args=()
  [ "$name" != "$v" ] && set_args=(--set "${v#* }")
  echo "sensitivity.sh: $name" >&2
  if [ "$name" = E1e9 ] && [ ! -f "$out/$name/seed1/packing/packing.h5" ]; then
    mkdir -p "$out/$name/seed1/packing"
    cp "$out/base/seed1/packing/"{packing.h5,n,summary.json,cpu_s} "$out/$name/seed1/packing/"
  fi
  "$here/run.sh" --seeds 1 --cases "$cases" --no-report --bin "$bin" --out "$out/$name" \
    ${set_args[@]+"${set_args[@]}"} > "$out.$name.log" 2>&1 \
    || { echo "sensitivity.sh: $name failed (log: $out.$name.log)" >&2; tail -5 "$out.$name.log" >&2; exit 1; }
done
mkdir -p "$docs"
python3 - "$out" "$docs/sensitivity.md" "${variants[@]}" <<'PY'
import json, os, sys, csv
out, dst, variants = sys.argv[1], sys.argv[2], sys.argv[3:]
def case(v, n):
    d = os.path.join(out, v, "seed1", "cases", n)
    s = json.load(open(os.path.join(d, "summary.json")))
    r0 = next(csv.DictReader(l for l in open(os.path.join(d, "history.csv")) if l[:1] != "#"))
    cpu = float(open(os.path.join(d, "cpu_s")).read())
    return s, r0, cpu
L = ["# Sensitivity to the contact stiffness and the loading rate\n",
     "Written by `examples/paper/sensitivity.sh` (seed 1, 500 spheres; every value read from the runs' summary.json "
     "and history.csv). Angles [°] of the limit states (`lode_limit_states` of the rve): triaxial uncorrected, simple "
     "shear uncorrected and Lade-Duncan-corrected; S_r at the start of loading [%]; CPU seconds of the three cases "
     "(this machine, see run_info below).\n",
     "| variant | packing porosity | φ triaxial | φ simple shear | φ simple shear, Lade-Duncan | S_r wet [%] | φ' wet effective | CPU [s] |",
     "|---|---|---|---|---|---|---|---|"]
info = []
for v in variants:
    name = v.split(" ")[0]
    tx, _, c1 = case(name, "tx_p_10")
    ss, _, c2 = case(name, "ss_p_10")
    wt, r0, c3 = case(name, "wtx_w_10_100")
    pk = json.load(open(os.path.join(out, name, "seed1", "packing", "summary.json")))["generation"]
    f = lambda s, m, c: s["lode_limit_states"][m][c]["friction_angle_deg"]
    label = "base (paper.prm)" if name == "base" else v[len(name) + 1:]
    if name == "E1e9":
        label += " (base packing)"
    L.append(f"| {label} | {pk['porosity']:.4f} | {f(tx, 'stress', 'none'):.2f} | {f(ss, 'stress', 'none'):.2f} | "
             f"{f(ss, 'stress', 'lade_duncan'):.2f} | {100 * float(r0['Sr']):.3f} | {f(wt, 'effective', 'none'):.2f} | "
             f"{c1 + c2 + c3:.0f} |")
    ri = dict(l.strip().partition(" ")[::2] for l in open(os.path.join(out, name, "seed1", "run_info.txt")))
    info.append(f"- {label}: {ri.get('cpu', '?')}, nice {ri.get('nice', '?')}, load average (1 min) "
                f"{ri.get('loadavg_start', '?')} before, {ri.get('loadavg_end', '?')} after.")
L += ["", "One seed: the seed scatter of these angles at 500 spheres is in report.md (Dry limit states): a change "
      "smaller than that interval is not resolved here.", "", "Run conditions (last run.sh call per variant):", ""] + info
open(dst, "w").write("\n".join(L) + "\n")
print("sensitivity.sh: wrote", dst, file=sys.stderr)
PY
