#!/usr/bin/env bash
# What accuracy costs in time: six measured trade-offs of an FE² run, one
# command, a CSV and a Pareto plot per study, and the report
# docs/accuracy-vs-time.md (issue #20).
#
#   examples/accuracy/run.sh [--quick | --full | --smoke] [--build DIR] [--out DIR]
#                            [--docs DIR] [--np N] [--studies "1 2 ..."] [--no-report]
#
#   --quick    all six studies with small sweeps (the mode of the committed
#              report; the sweeps are listed in the report)
#   --full     the sweeps of the issue (hours: the report of a quick run states
#              the estimate from the quick timings)
#   --smoke    a smaller variant for ctest (tests/regression/accuracy_smoke.sh);
#              numbers not meaningful; writes the report to OUT/docs
#   --build    build directory holding bin/rve, bin/fe2, bin/trial_cost
#              (default build)
#   --out      run directory (default out/accuracy/MODE): one cases/NAME/ per
#              run; a finished case (cases/NAME/.done) is kept, so an
#              interrupted run resumes where it stopped
#   --docs     where the CSVs, PNGs and the report go (default
#              docs/accuracy-vs-time/ and docs/accuracy-vs-time.md for --quick
#              and --full; OUT/docs for --smoke)
#   --np       MPI ranks of the fe2 runs (default 2; 1 runs fe2 without mpiexec)
#   --studies  run only these studies (default "1 2 3 4 5 6")
#   --no-report  run the cases only
#
# Studies (each: a reference, a sweep, error and wall time per point):
#   1 cell size: spheres per periodic cell (dry triaxial at 20 kPa: peak and
#     residual friction angle, secant stiffness E50; wet suction path
#     100 -> 20 kPa: suction stress p_s), several packings; FE² footing
#     pressure with cells of several sizes
#   2 quasi-static control: inertial number of the cell's loading (rve) and
#     the unbalanced-force tolerance and inertial number of the FE² point's
#     relaxation (trial_cost: error of each trial against a tight reference)
#   3 capillary model: single-bridge force error (rve bridge: table, approx
#     against exact); cell p_s, s chi, B and wet peak strength for approx and
#     tables of three resolutions against the finest table
#   4 tangent of the FE² points: Newton iterations, cuts, failures, wall time
#     per load step, curve error against the tightest run
#   5 fidelity (full, adaptive at utilisation thresholds and strain bounds,
#     calibrated continuum) and solution strategy (newton, impl-ex, explicit):
#     footing curve error against full Newton, wall time, DEM cell calls
#   6 mesh: continuum footing capacity against the finest mesh (and the
#     Prandtl-Reissner value), FE² cost per mesh (cells x points x time)
# Progress on stderr: study, case, elapsed time, ETA (the mean time of the
# cases run so far times the cases left: an estimate).
# Run it at low priority on a shared machine: nice -n 10 examples/accuracy/run.sh --quick
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
mode=quick
build="$root/build"
out=""
docs=""
np=2
studies="1 2 3 4 5 6"
report=true
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) mode=quick ;;
    --full) mode=full ;;
    --smoke) mode=smoke ;;
    --build) build=$2; shift ;;
    --out) out=$2; shift ;;
    --docs) docs=$2; shift ;;
    --np) np=$2; shift ;;
    --studies) studies=$2; shift ;;
    --no-report) report=false ;;
    -h|--help) sed -n '2,47p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
case $np in ''|*[!0-9]*|0) echo "run.sh: --np $np: a whole number >= 1 is allowed" >&2; exit 2 ;; esac
for s in $studies; do
  case $s in [1-6]) ;; *) echo "run.sh: --studies: $s is not a study (1 to 6)" >&2; exit 2 ;; esac
done
build=$(cd "$build" 2> /dev/null && pwd) || { echo "run.sh: no build directory $build" >&2; exit 2; }
bin="$build/bin"
for x in rve fe2; do
  [ -x "$bin/$x" ] || { echo "run.sh: no $x executable at $bin/$x (build it, or --build)" >&2; exit 2; }
done
out=${out:-$root/out/accuracy/$mode}
if [ -z "$docs" ]; then
  if [ "$mode" = smoke ]; then docs="$out/docs"; else docs="$root/docs"; fi
fi
mkdir -p "$out/cases" "$out/logs" "$docs"
out=$(cd "$out" && pwd)
docs=$(cd "$docs" && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# copies of the base parameters: editing them during a run changes nothing
cp "$here/cell.prm" "$out/cell.prm"
cp "$root/examples/footing/footing_fe2.prm" "$out/footing_fe2.prm"
cell_prm="$out/cell.prm"
fe2_prm="$out/footing_fe2.prm"
tables="$out/bridge_tables"
fe2_extra=()

# ---------------------------------------------------------------- the sweeps
# S1: spheres per cell (rve), their reference, seeds, strain of the triaxial,
#     the wet cells (suction path; the largest is the reference of p_s);
#     FE² cells and their reference; the settlement of every FE² run
# S2: inertial numbers (rve) and reference, the cell and its seeds;
#     trial_cost methods (tol = unbalanced-force tolerance, inertial = max
#     inertial number of the point), sphere counts, steps
# S3: cell size and seeds of the wet cells, bridge-force sample size
# S4-S6: tangents, fidelities, meshes (names below)
case $mode in
  smoke)
    s1_n="100 1000"; s1_ref=""; s1_seeds="1 2 3 4"; strain=0.03; s1_wet_n="100"
    s1_fe2_n=""; s1_fe2_ref=""
    s2_n=300; s2_seeds="1"; s2_i="1e-2 1e-3"; s2_ref=2.5e-4
    tc_spheres=150; tc_steps=3; tc_methods="damping:inertial=1e-2,damping:inertial=3e-4"
    s3_n=100; s3_seeds="1"; s3_tables="coarse"; s3_ref=default; s3_bridges=4
    settle=0.002; fe2_step=0.001
    s4_tangents="mm_s0.5"; s5_fid="full adaptive_u0.8_b1e-3"; s5_strat=""
    s6_ref=2; s6_r="0 1"; s6_fe2_r="0"
    # no envelope calibration (seconds per fe2 run): the smoke checks files and trends
    fe2_extra=(--set "Coupling/Envelope=hand-set")
    ;;
  quick)
    s1_n="100 150 300 500 1000"; s1_ref=2000; s1_seeds="1 2 3"; strain=0.1; s1_wet_n="100 300 1000"
    s1_fe2_n="100 150"; s1_fe2_ref=300
    s2_n=500; s2_seeds="1 2"; s2_i="1e-2 3e-3 1e-3"; s2_ref=2.5e-4
    tc_spheres=150; tc_steps=6
    tc_methods="damping:tol=1e-2,damping:tol=1e-4,damping:tol=1e-5,damping:inertial=1e-2,damping:inertial=3e-3,damping:inertial=3e-4"
    s3_n=300; s3_seeds="1 2"; s3_tables="coarse default"; s3_ref=fine; s3_bridges=16
    settle=0.006; fe2_step=0.002
    s4_tangents="mm_s1 mm_s0.5 secant_s0.5 numerical_step algorithmic"
    s5_fid="full adaptive_u0.8_b1e-3 adaptive_u0.95_b1e-3 adaptive_u0.8_b1e-2 continuum continuum_stiffness"
    s5_strat="impl-ex explicit"
    s6_ref=2; s6_r="0 1"; s6_fe2_r="0 1"
    ;;
  full)
    s1_n="100 150 300 500 1000 2000 4000"; s1_ref=8000; s1_seeds="1 2 3 4 5"; strain=0.1
    s1_wet_n="100 300 1000 4000 8000"
    s1_fe2_n="150 500"; s1_fe2_ref=1000
    s2_n=1000; s2_seeds="1 2 3 4 5"; s2_i="1e-2 3e-3 1e-3 3e-4"; s2_ref=1e-4
    tc_spheres="150,500,1000"; tc_steps=10
    tc_methods="damping:tol=1e-2,damping:tol=3e-3,damping:tol=3e-4,damping:tol=1e-4,damping:tol=1e-5,damping:inertial=1e-2,damping:inertial=3e-3,damping:inertial=3e-4,fire,fire:inertial=2e-3"
    s3_n=1000; s3_seeds="1 2 3 4 5"; s3_tables="coarse default"; s3_ref=fine; s3_bridges=16
    settle=0.06; fe2_step=0.005
    s4_tangents="mm_s1 mm_s0.7 mm_s0.5 mm_s0.3 secant_s0.5 secant_s1 numerical_step numerical_iteration algorithmic"
    s5_fid="full adaptive_u0.6_b1e-3 adaptive_u0.8_b1e-3 adaptive_u0.95_b1e-3 adaptive_u0.8_b1e-4 adaptive_u0.8_b1e-2 continuum continuum_stiffness continuum_softening"
    s5_strat="impl-ex explicit"
    s6_ref=4; s6_r="0 1 2 3"; s6_fe2_r="0 1 2"
    ;;
esac
# table resolutions: ratio nodes, s* nodes per decade, gap nodes (the
# reference "fine" doubles the default in each direction)
table_set() {
  case $1 in
    coarse) echo "5 3 12" ;;
    default) echo "7 6 24" ;;
    fine) echo "13 12 48" ;;
  esac
}

# ------------------------------------------------------------- the case runner
t_start=$(date +%s)
cases_run=0
study_t0=0; study_done=0; study_total=0; study_spent=0; study_name=""
begin_study() {  # NUMBER TITLE TOTAL_CASES
  study_name="$1 ($2)"; study_total=$3; study_done=0; study_spent=0
  study_t0=$(date +%s)
  echo "[accuracy] study $study_name: $study_total cases (elapsed $(( $(date +%s) - t_start )) s)" >&2
}
now() { date +%s.%N; }
# CPU seconds (user + system) of the finished children of this shell so far;
# bash's times must run in this shell, so it goes through a file
cpu_mark() { times > "$out/.times"; }
cpu_read() {
  tail -1 "$out/.times" | awk '{ t = 0; for (i = 1; i <= 2; ++i) { split($i, a, "m"); t += a[1] * 60 + a[2] }
                                 printf "%.2f\n", t }'
}
# run_case NAME CMD...: runs CMD (stdout and stderr into logs/NAME.log) unless
# cases/NAME/.done exists; writes cases/NAME/wall_s (wall seconds of CMD) and
# cases/NAME/status (ok | failed EXIT). A failed case is recorded, not fatal:
# failures are a result of some studies (tangent, strategy).
run_case() {
  local name=$1; shift
  local dir="$out/cases/$name"
  study_done=$((study_done + 1))
  if [ -f "$dir/.done" ]; then
    echo "[accuracy] study $study_name [$study_done/$study_total] $name: done before, kept" >&2
    return 0
  fi
  local el=$(( $(date +%s) - t_start ))
  local eta="?"
  local ran=$((study_done - 1))
  if [ "$study_spent" != 0 ] && [ $ran -gt 0 ]; then
    eta=$(awk -v s="$study_spent" -v r="$ran" -v n="$study_total" -v d="$study_done" \
          'BEGIN { printf "%.0f", s / r * (n - d + 1) }')
  fi
  echo "[accuracy] study $study_name [$study_done/$study_total] $name: running (elapsed ${el} s, study ETA ~${eta} s)" >&2
  rm -rf "$dir"
  mkdir -p "$dir"
  cases_run=$((cases_run + 1))
  local t0 t1 c0 c1 rc=0
  cpu_mark; c0=$(cpu_read)
  t0=$(now)
  "$@" > "$out/logs/$name.log" 2>&1 || rc=$?
  t1=$(now)
  cpu_mark; c1=$(cpu_read)
  mkdir -p "$dir"   # a failed rve removes its output directory
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f\n", b - a }' > "$dir/wall_s"
  awk -v a="$c0" -v b="$c1" 'BEGIN { printf "%.2f\n", b - a }' > "$dir/cpu_s"
  if [ $rc = 0 ]; then echo ok > "$dir/status"; else
    echo "failed $rc" > "$dir/status"
    echo "[accuracy]   $name failed (exit $rc; log $out/logs/$name.log):" >&2
    tail -3 "$out/logs/$name.log" | sed 's/^/[accuracy]     /' >&2
  fi
  cp "$out/logs/$name.log" "$dir/log.txt" 2> /dev/null || true
  study_spent=$(awk -v s="$study_spent" -v w="$(cat "$dir/wall_s")" 'BEGIN { print s + w }')
  touch "$dir/.done"
}
rve() { "$bin/rve" "$@"; }
fe2() {
  if [ "$np" = 1 ]; then "$bin/fe2" "$@"; else mpiexec -n "$np" --oversubscribe "$bin/fe2" "$@"; fi
}
common_rve=(--set "Capillary bridges/Table cache directory=$tables")
# a packing per (spheres, seed), generated once and loaded by every case
packing() {  # N SEED -> case pk_N_sS
  local n=$1 s=$2
  run_case "pk_n${n}_s${s}" rve "$cell_prm" "${common_rve[@]}" --set "Packing/Number of spheres=$n" \
    --set "Packing/Seed=$s" --set "Loading/Path=isotropic" --set "Loading/Target strain=1e-6" \
    --set "Packing/Save as=packing.h5" --output "$out/cases/pk_n${n}_s${s}/run"
}
from_packing() {  # N SEED: the --set words that load that packing
  echo "--set" "Packing/Packing source=file" "--set" "Packing/File=$out/cases/pk_n$1_s$2/run/packing.h5"
}
triaxial() {  # NAME N SEED I [extra --set ...]
  local name=$1 n=$2 s=$3 i=$4; shift 4
  run_case "$name" rve "$cell_prm" "${common_rve[@]}" --set "Packing/Number of spheres=$n" \
    --set "Packing/Seed=$s" --set "Packing/Packing source=file" \
    --set "Packing/File=$out/cases/pk_n${n}_s${s}/run/packing.h5" \
    --set "Loading/Inertial number=$i" --set "Loading/Target strain=$strain" "$@" \
    --output "$out/cases/$name/run"
}
# the *_set helpers print one "Subsection/Entry=value" per line; to_sets turns
# them into --set words in the array SETS
to_sets() { SETS=(); local l; while IFS= read -r l; do [ -n "$l" ] && SETS+=(--set "$l"); done; }
wet_set() {  # MODEL: a wet cell with that model (approx | exact | a table resolution)
  echo "Capillary bridges/Enabled=true"
  case $1 in
    approx|exact) echo "Capillary bridges/Model=$1" ;;
    *) local a b c; read -r a b c <<< "$(table_set "$1")"
       echo "Capillary bridges/Model=table"
       echo "Capillary bridges/Table ratio nodes=$a"
       echo "Capillary bridges/Table s* nodes per decade=$b"
       echo "Capillary bridges/Table gap nodes=$c" ;;
  esac
}
suction_path() {  # NAME N SEED MODEL: consolidated wet at 100 kPa suction, then 20 kPa
  local name=$1 n=$2 s=$3 m=$4
  to_sets < <(wet_set "$m")
  run_case "$name" rve "$cell_prm" "${common_rve[@]}" --set "Packing/Number of spheres=$n" \
    --set "Packing/Seed=$s" --set "Packing/Packing source=file" \
    --set "Packing/File=$out/cases/pk_n${n}_s${s}/run/packing.h5" \
    "${SETS[@]}" --set "Capillary bridges/Suction=100e3" --set "Loading/Path=suction" \
    --set "Loading/Suction path=20e3" --set "Loading/Suction steps=1" \
    --output "$out/cases/$name/run"
}
# FE² footing: the example file to the accuracy settlement in fixed steps,
# no fields, no histories, no checkpoints; extra --set words follow
step_share=$(awk -v a="$fe2_step" -v b="$settle" 'BEGIN { printf "%.6g", a / b }')
fe2_common=(--set "Loading/Maximum settlement=$settle" --set "Loading/Initial step=$step_share"
            --set "Loading/Maximum step=$step_share" --set "Loading/Stop at peak=false"
            --set "Output/Write fields=false" --set "Output/Histories=false"
            --set "Output/Checkpoint interval=0" --set "Capillary bridges/Table cache directory=$tables"
            ${fe2_extra[@]+"${fe2_extra[@]}"})
footing() {  # NAME [extra --set ...]
  local name=$1; shift
  run_case "$name" fe2 "$fe2_prm" "${fe2_common[@]}" "$@" --output "$out/cases/$name/run"
}
tangent_set() {  # a tangent case name
  case $1 in
    mm_s*) echo "Coupling/Tangent=micromechanical"; echo "Coupling/Tangent scale=${1#mm_s}" ;;
    secant_s*) echo "Coupling/Tangent=secant"; echo "Coupling/Tangent scale=${1#secant_s}" ;;
    numerical_step) echo "Coupling/Tangent=numerical"; echo "Coupling/Tangent update=step"
                    echo "Coupling/Perturbation scheme=forward" ;;
    numerical_iteration) echo "Coupling/Tangent=numerical"; echo "Coupling/Tangent update=iteration" ;;
    algorithmic) echo "Coupling/Tangent=algorithmic" ;;
    tight) echo "Macro/Newton tolerance=5e-4"; echo "Macro/Newton noise tolerance=5e-3" ;;
  esac
}
fidelity_set() {
  case $1 in
    full) echo "Coupling/Fidelity=full" ;;
    continuum) echo "Coupling/Fidelity=continuum" ;;
    continuum_stiffness) echo "Coupling/Fidelity=continuum"; echo "Coupling/Calibration stiffness=true" ;;
    continuum_softening) echo "Coupling/Fidelity=continuum"; echo "Coupling/Calibration stiffness=true"
                         echo "Coupling/Calibration softening plastic strain=0.03" ;;
    adaptive_u*) local u=${1#adaptive_u}; local b=${u#*_b}; u=${u%%_b*}
                 echo "Coupling/Fidelity=adaptive"; echo "Coupling/Adaptive utilisation=$u"
                 echo "Coupling/Adaptive strain bound=$b" ;;
  esac
}
strategy_set() {
  case $1 in
    impl-ex) echo "Macro/Solution strategy=impl-ex"; echo "Coupling/Tangent without contacts=last" ;;
    explicit) echo "Macro/Solution strategy=explicit"; echo "Macro/Explicit substeps=50"
              echo "Macro/Explicit tolerance=0.005"; echo "Coupling/Max relaxation steps=25"
              echo "Coupling/Tangent without contacts=last" ;;
  esac
}
# bridge_sample FILE: single-bridge forces of the three models at a sample of
# (radius ratio, suction, gap/rupture gap) points, r1 = D50/2 of cell.prm
bridge_sample() {
  local file=$1 k=$2
  echo "ratio,suction_Pa,gap_share,gap_m,model,force_N,exact_force_N" > "$file.tmp"
  local r1=1e-5 shares="0 0.5 0.9 0.99" i=0
  for ratio in 1 1.9; do
    for suction in 20e3 100e3; do
      local r2; r2=$(awk -v a=$r1 -v b=$ratio 'BEGIN { printf "%.6g", a * b }')
      local rupt
      rupt=$("$bin/rve" bridge --r1 $r1 --r2 "$r2" --gap 0 --suction $suction --gamma 0.0728 --theta 0 --model exact \
             | awk -F, 'NR == 2 { print $6 }')
      for share in $shares; do
        i=$((i + 1)); [ $i -gt "$k" ] && break
        local gap; gap=$(awk -v a="$rupt" -v b="$share" 'BEGIN { printf "%.9g", a * b }')
        local fe=""
        for model in exact table approx; do
          local f
          f=$("$bin/rve" bridge --r1 $r1 --r2 "$r2" --gap "$gap" --suction $suction --gamma 0.0728 --theta 0 \
                --model $model --table-cache "$tables" | awk -F, 'NR == 2 { print $1 }')
          [ $model = exact ] && fe=$f
          echo "$ratio,$suction,$share,$gap,$model,$f,$fe" >> "$file.tmp"
        done
      done
    done
  done
  mv "$file.tmp" "$file"
}

count() { echo $#; }
# warm_table MODEL N SEED: a first wet case that builds the bridge table of
# MODEL into the cache, so that no timed case pays for the build (the table
# depends on its resolution and range, not on the packing)
warm_table() { [ "$1" = approx ] || suction_path "warm_$1" "$2" "$3" "$1"; }
run_s1() {
  local all="$s1_n $s1_ref" nseeds; nseeds=$(count $s1_seeds)
  local wet="$s1_wet_n"
  local fe2n="$s1_fe2_n $s1_fe2_ref"
  begin_study 1 "cell size" $(( ($(count $all) * 2 + $(count $wet)) * nseeds + $(count $fe2n) + 1 ))
  for n in $all; do for s in $s1_seeds; do
    packing "$n" "$s"
    triaxial "tx_n${n}_s${s}_I1e-3" "$n" "$s" 1e-3
  done; done
  local w1 s1; w1=$(echo $wet | cut -d' ' -f1); s1=$(echo $s1_seeds | cut -d' ' -f1)
  warm_table default "$w1" "$s1"
  for n in $wet; do for s in $s1_seeds; do
    suction_path "ps_n${n}_s${s}_default" "$n" "$s" default
  done; done
  for n in $fe2n; do
    if [ "$n" = 150 ]; then footing fe2_base; else footing "fe2_n$n" --set "Micro/Number of spheres=$n"; fi
  done
}
run_s2() {
  local nseeds; nseeds=$(count $s2_seeds)
  local tc=0; [ -x "$bin/trial_cost" ] && tc=1
  begin_study 2 "quasi-static control" $(( nseeds * (1 + $(count $s2_i $s2_ref)) + tc ))
  for s in $s2_seeds; do
    packing "$s2_n" "$s"
    for i in $s2_i $s2_ref; do triaxial "tx_n${s2_n}_s${s}_I$i" "$s2_n" "$s" "$i"; done
  done
  if [ $tc = 1 ]; then
    run_case trial_cost "$bin/trial_cost" "$fe2_prm" --spheres "$tc_spheres" --scenes dry \
      --methods "damping,$tc_methods" --steps "$tc_steps"
  else
    echo "[accuracy] study 2: no $bin/trial_cost (build target trial_cost): the FE² point's tolerance sweep is skipped" >&2
  fi
}
run_s3() {
  local nseeds; nseeds=$(count $s3_seeds)
  local models="approx $s3_tables $s3_ref"
  local first; first=$(echo $s3_seeds | cut -d' ' -f1)
  begin_study 3 "capillary model" $(( 1 + nseeds * (2 + 2 * $(count $models)) + $(count $s3_tables $s3_ref) ))
  run_case bridge_forces bridge_sample "$out/cases/bridge_forces/forces.csv" "$s3_bridges"
  packing "$s3_n" "$first"
  study_done=$((study_done - 1))  # counted again in the loop below
  for m in $s3_tables $s3_ref; do warm_table "$m" "$s3_n" "$first"; done
  for s in $s3_seeds; do
    packing "$s3_n" "$s"
    triaxial "tx_n${s3_n}_s${s}_I1e-3" "$s3_n" "$s" 1e-3
    for m in $models; do
      to_sets < <(wet_set "$m")
      triaxial "wtx_n${s3_n}_s${s}_$m" "$s3_n" "$s" 1e-3 "${SETS[@]}" --set "Capillary bridges/Suction=100e3"
      suction_path "ps_n${s3_n}_s${s}_$m" "$s3_n" "$s" "$m"
    done
  done
}
run_s4() {
  begin_study 4 "tangent" $(( $(count $s4_tangents) + 1 ))
  for t in $s4_tangents tight; do
    if [ "$t" = mm_s0.5 ]; then footing fe2_base; continue; fi
    to_sets < <(tangent_set "$t")
    footing "fe2_t_$t" "${SETS[@]}"
  done
}
run_s5() {
  begin_study 5 "fidelity and strategy" $(( $(count $s5_fid $s5_strat) ))
  for f in $s5_fid; do
    if [ "$f" = full ]; then footing fe2_base; continue; fi
    to_sets < <(fidelity_set "$f")
    footing "fe2_f_$f" "${SETS[@]}"
  done
  for st in $s5_strat; do
    to_sets < <(strategy_set "$st")
    footing "fe2_st_$st" "${SETS[@]}"
  done
}
run_s6() {
  begin_study 6 "mesh" $(( $(count $s6_r $s6_ref $s6_fe2_r) ))
  # continuum (the file's Mohr-Coulomb, phi = psi = 28 deg) to its capacity, Newton
  # to 1e-4 without the noise acceptance of the DEM runs (the curve ends at the
  # first step without equilibrium at the minimum step: the collapse)
  for r in $s6_r $s6_ref; do
    run_case "mesh_c_r$r" fe2 "$fe2_prm" --set "Coupling/Fidelity=material" --set "Macro/Global refinements=$r" \
      --set "Loading/Maximum settlement=0.1" --set "Output/Write fields=false" --set "Output/Histories=false" \
      --set "Output/Checkpoint interval=0" --set "Macro/Newton noise tolerance=0" \
      --set "Macro/Newton tolerance=1e-4" --output "$out/cases/mesh_c_r$r/run"
  done
  # FE² on the same meshes: the cost per load step (finer meshes: one step)
  for r in $s6_fe2_r; do
    if [ "$r" = 0 ]; then footing fe2_base; continue; fi
    footing "fe2_r$r" --set "Macro/Global refinements=$r" --set "Loading/Maximum settlement=$fe2_step" \
      --set "Loading/Initial step=1" --set "Loading/Maximum step=1"
  done
}

{
  echo "mode $mode"
  echo "start_utc $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "loadavg_start $(cut -d' ' -f1-3 /proc/loadavg 2> /dev/null || echo nan)"
  echo "nice $(nice)"
  echo "cores $(nproc 2> /dev/null || echo nan)"
  echo "cpu $(grep -m1 "model name" /proc/cpuinfo 2> /dev/null | sed 's/.*: *//')"
  echo "host $(hostname 2> /dev/null || echo unknown)"
  echo "np $np"
  echo "git $(git -C "$root" describe --always --dirty 2> /dev/null || echo unknown)"
  echo "studies $studies"
} > "$out/run_info.new"
for s in $studies; do "run_s$s"; done
# the run conditions of the call that ran the cases (a resumed call that ran
# nothing keeps the earlier run_info.txt: its times are those of the cases)
if [ $cases_run -gt 0 ] || [ ! -f "$out/run_info.txt" ]; then
  mv "$out/run_info.new" "$out/run_info.start"
  {
  cat "$out/run_info.start"
  echo "end_utc $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "loadavg_end $(cut -d' ' -f1-3 /proc/loadavg 2> /dev/null || echo nan)"
  echo "wall_time_s $(( $(date +%s) - t_start ))"
  cpu_mark; echo "cpu_time_s $(cpu_read)"
  echo "cases_run $cases_run"
  } > "$out/run_info.txt"
fi
rm -f "$out/run_info.new"
rm -f "$out/.times"
echo "[accuracy] all cases done in $(( $(date +%s) - t_start )) s" >&2
[ $report = false ] && exit 0
py=/usr/bin/python3
[ -x "$py" ] || py=python3
"$py" "$here/report.py" --mode "$mode" --out "$out" --docs "$docs" --studies "$studies" \
  --sweeps "s1_n=$s1_n;s1_ref=$s1_ref;s1_seeds=$s1_seeds;s1_wet_n=$s1_wet_n;s1_fe2_n=$s1_fe2_n;s1_fe2_ref=$s1_fe2_ref;strain=$strain;s2_n=$s2_n;s2_seeds=$s2_seeds;s2_i=$s2_i;s2_ref=$s2_ref;tc_spheres=$tc_spheres;tc_steps=$tc_steps;s3_n=$s3_n;s3_seeds=$s3_seeds;s3_tables=$s3_tables;s3_ref=$s3_ref;settle=$settle;fe2_step=$fe2_step;s4_tangents=$s4_tangents;s5_fid=$s5_fid;s5_strat=$s5_strat;s6_r=$s6_r;s6_ref=$s6_ref;s6_fe2_r=$s6_fe2_r;np=$np"
