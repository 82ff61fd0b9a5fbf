#!/usr/bin/env bash
# Reproduction of the effective-stress study (docs/paper/report.md), end to end:
# packings of several seeds, every loading case of the study on each, the
# figures and the report (means and 95 % intervals over the seeds).
#
#   examples/paper/run.sh [--full | --smoke] [--spheres N] [--seeds K] [--bin DIR]
#                         [--out DIR] [--docs DIR] [--compare FILE]
#                         [--cases "NAME ..."] [--no-report] [--set "S/E=V"]...
#
#   (default)  500 spheres, every case, seeds 1..5; ~5 min of one core per
#              seed (docs/paper/report.md gives the measured times); writes
#              the figures and report.md to docs/paper/
#   --full     the study's 20,000 spheres (hours: the report states the
#              estimate from the measured scaling); writes to out/paper/full/docs
#   --smoke    150 spheres, 1 % strain, a subset of the cases (the ctest smoke
#              test; numbers not meaningful); writes to OUT/docs
#   --spheres  override the sphere count of the mode
#   --seeds    number of packings (Packing/Seed = 1..K; default 5, --full and
#              --smoke 1); each in OUT/seedS/, a finished seed or case is kept
#   --cases    run only these cases of the mode's list (names below)
#   --no-report  run the cases, write no report (e.g. with --cases)
#   --set      an extra parameter for every rve call of the run, packing
#              included (e.g. "Material/Young modulus=1e8"; repeatable; use a
#              separate --out: finished cases of another setting are kept)
#   --bin      directory of the rve executable (default build/bin)
#   --out      run directory (default out/paper/MODE; one seedS/ per seed)
#   --docs     where the report and the figures go
#   --compare  results.json of a larger run (e.g. --spheres 2000 --docs D:
#              D/results.json): the report sets its numbers beside this run's
#              and scales the 20,000-sphere time from the two
#
# Strains: triaxial to eps_yy = 10 %; simple shear to gamma = 30 % dry, 15 % wet
# (the dry limit states are at gamma < 10 %; a periodic wet cell measures every
# step under its stress servo, which costs more per step than the dry path).
# Cases (Loading/Path, Cell/Boundary, confinement, suction; see paper.prm):
#   dry:  periodic triaxial at 2, 5, 10, 20 kPa; wall triaxial at 5, 10, 20 kPa;
#         periodic simple shear at 5, 10, 20 kPa
#   wet:  wall triaxial at 10 kPa x s = 10, 50, 100, 300 kPa and at 5 kPa x
#         s = 100, 300 kPa; periodic simple shear at 10 kPa x the four suctions
#   bias (default mode; --smoke: the two at 100 kPa suction; --full: none), the origin
#         of the wet effective states' offset from the dry states of their path
#         (report.md "Where the signed bias comes from"), for each wet case W:
#     eff_W  dry, W's path and boundary, at W's effective confinement: W's
#            confinement plus s chi + B of the held components at W's effective
#            limit state (examples/paper/case_tools.py confinement; in
#            eff_W/confinement.json)
#     fab_W  the same, from W's wet fabric: W's consolidation (prep_W: wet,
#            isotropic, 1e-6 strain, Packing/Save state = final) saved and
#            loaded dry (a wall box compacted to the effective confinement with
#            the material friction, so the loaded fabric is not rebuilt)
#            (OUT/seedS/prep/W: its summary and prepared.h5)
#   Wet cases (not --full) also write their particles at every history row,
#   reduced to distant.json (the distant bridges at the limit state:
#   case_tools.py distant) and removed.
# A packing is generated per seed (periodic, 1 kPa, porosity 0.36) and loaded by
# every case. Run directory of a seed, OUT/seedS: packing/ and cases/NAME/ (each
# rve's summary.json, history.csv, docs/rve.md; plus cpu_s, the CPU seconds of
# that rve run), NAME.log, run_info.txt ("key value" lines: mode, spheres, loadavg_start,
# loadavg_end (1-min load average), nice, cores, cpu, wall_time_s and
# cpu_time_s of the whole script). The report needs python3 with matplotlib and numpy
# (Debian: apt-get install python3-matplotlib python3-numpy); without them
# report.py writes report.md and says the figures are missing.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
mode=default
spheres=""
seeds=""
only=""
report=true
extra=()
bin="$root/build/bin"
out=""
docs=""
compare=""
while [ $# -gt 0 ]; do
  case "$1" in
    --full) mode=full ;;
    --smoke) mode=smoke ;;
    --spheres) spheres=$2; shift ;;
    --seeds) seeds=$2; shift ;;
    --cases) only=$2; shift ;;
    --no-report) report=false ;;
    --set) extra+=(--set "$2"); shift ;;
    --bin) bin=$2; shift ;;
    --out) out=$2; shift ;;
    --docs) docs=$2; shift ;;
    --compare) compare=$2; shift ;;
    -h|--help) sed -n '2,62p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
case $mode in
  default) n=500; strain=0.1; shear=0.3; wet_shear=0.15; docs=${docs:-$root/docs/paper} ;;
  full) n=20000; strain=0.1; shear=0.3; wet_shear=0.15 ;;
  smoke) n=150; strain=0.01; shear=0.02; wet_shear=0.02 ;;
esac
[ -n "$spheres" ] && n=$spheres
if [ -z "$seeds" ]; then
  seeds=5
  [ "$mode" != default ] && seeds=1
fi
case $seeds in
  ''|*[!0-9]*|0) echo "run.sh: --seeds $seeds: a whole number >= 1 is allowed" >&2; exit 2 ;;
esac
out=${out:-$root/out/paper/$mode}
docs=${docs:-$out/docs}
rve="$bin/rve"
[ -x "$rve" ] || { echo "run.sh: no rve executable at $rve (build first, or --bin)" >&2; exit 2; }
py=${PYTHON:-}
if [ -z "$py" ]; then
  for c in python3 /usr/bin/python3; do
    if command -v "$c" > /dev/null && "$c" -c 'import matplotlib, numpy' 2> /dev/null; then
      py=$c; break
    fi
  done
  py=${py:-python3}
fi
mkdir -p "$out" "$docs"
# a copy of the base parameters: editing paper.prm during a run changes nothing
cp "$here/paper.prm" "$out/paper.prm"
prm="$out/paper.prm"
tables="$out/bridge_tables"

if [ "$mode" = smoke ]; then
  cases="tx_p_2 triaxial periodic 2e3 0
tx_p_10 triaxial periodic 10e3 0
tx_w_10 triaxial walls 10e3 0
ss_p_10 simple_shear periodic 10e3 0
wtx_w_10_100 triaxial walls 10e3 100e3
wss_p_10_100 simple_shear periodic 10e3 100e3"
  bias_of="wtx_w_10_100 wss_p_10_100"
else
  cases="tx_p_2 triaxial periodic 2e3 0
tx_p_5 triaxial periodic 5e3 0
tx_p_10 triaxial periodic 10e3 0
tx_p_20 triaxial periodic 20e3 0
tx_w_5 triaxial walls 5e3 0
tx_w_10 triaxial walls 10e3 0
tx_w_20 triaxial walls 20e3 0
ss_p_5 simple_shear periodic 5e3 0
ss_p_10 simple_shear periodic 10e3 0
ss_p_20 simple_shear periodic 20e3 0
wtx_w_10_10 triaxial walls 10e3 10e3
wtx_w_10_50 triaxial walls 10e3 50e3
wtx_w_10_100 triaxial walls 10e3 100e3
wtx_w_10_300 triaxial walls 10e3 300e3
wtx_w_5_100 triaxial walls 5e3 100e3
wtx_w_5_300 triaxial walls 5e3 300e3
wss_p_10_10 simple_shear periodic 10e3 10e3
wss_p_10_50 simple_shear periodic 10e3 50e3
wss_p_10_100 simple_shear periodic 10e3 100e3
wss_p_10_300 simple_shear periodic 10e3 300e3"
  bias_of=""
  [ "$mode" = default ] && bias_of=$(echo "$cases" | awk '$5 != 0 { print $1 }')
fi
# the bias cases of each wet case W (header): confinement "eff" (read from W
# when the case runs), the sixth field names W
for w in $bias_of; do
  line=$(echo "$cases" | awk -v n="$w" '$1 == n')
  set -- $line
  cases="$cases
eff_$w $2 $3 eff 0 eff:$w
fab_$w $2 $3 eff 0 fab:$w"
done
if [ -n "$only" ]; then
  sel=""
  for c in $only; do
    line=$(echo "$cases" | awk -v n="$c" '$1 == n')
    [ -n "$line" ] || { echo "run.sh: --cases: no case $c in the $mode list (see --help)" >&2; exit 2; }
    sel="${sel:+$sel
}$line"
  done
  cases=$sel
fi
# the helpers and the run of one seed below use $out, the directory of that seed
run_seed() {
  local seed=$1
  local out=$2
  mkdir -p "$out/cases"
  echo "$cases" > "$out/cases.txt"
  local common=(--set "Packing/Number of spheres=$n" --set "Packing/Seed=$seed"
                --set "Output/Progress=false"
                --set "Capillary bridges/Table cache directory=$tables" ${extra[@]+"${extra[@]}"})
  # CPU seconds used so far by the finished child processes of this shell:
  # `mark_cpu; x=$(read_cpu)`. bash's times (second line: children user, sys)
  # must run in this shell: in $(...) or a pipeline it would report a subshell.
  mark_cpu() { times > "$out/.times"; }
  read_cpu() {
    tail -1 "$out/.times" | awk '{ t = 0; for (i = 1; i <= 2; ++i) { split($i, a, "m"); t += a[1] * 60 + a[2] }
                                   printf "%.2f\n", t }'
  }
  # prints the CPU seconds since the mark_cpu/read_cpu value $1
  cpu_since() {
    mark_cpu
    awk -v a="$1" -v b="$(read_cpu)" 'BEGIN { printf "%.2f\n", b - a }'
  }
  # run conditions, for the report's run-time section: the load average (1 min)
  # before and after, the scheduling priority, the processor; written at the
  # end, and only if this call ran something (a resumed seed keeps its file)
  local info
  info="mode $mode spheres $n seed $seed
loadavg_start $(cut -d' ' -f1 /proc/loadavg 2> /dev/null || echo nan)
nice $(nice)
cores $(nproc 2> /dev/null || echo nan)
cpu $(grep -m1 "model name" /proc/cpuinfo 2> /dev/null | sed 's/.*: *//')"
  t_start=$(date +%s)
  local ran=0 cpu0
  mark_cpu; cpu0=$(read_cpu)

  # 1. the packing: periodic, 1 kPa, porosity 0.36 (friction lowered while
  #    compressing, then restored), saved for every case
  if [ ! -f "$out/packing/packing.h5" ] || [ "$(cat "$out/packing/n" 2> /dev/null)" != "$n" ]; then
    echo "run.sh: seed $seed: generating the packing ($n spheres)" >&2
    mark_cpu; c0=$(read_cpu)
    "$rve" "$prm" "${common[@]}" --set "Loading/Path=isotropic" \
      --set "Loading/Confining pressure=1e3" --set "Loading/Target strain=1e-6" \
      --set "Packing/Save as=packing.h5" --output "$out/packing" > "$out/packing.log" 2>&1 \
      || { echo "run.sh: packing generation failed (log: $out/packing.log)" >&2; tail -5 "$out/packing.log" >&2; exit 1; }
    echo "$n" > "$out/packing/n"
    cpu_since "$c0" > "$out/packing/cpu_s"
    ran=1
  fi

  # 2. the cases
  k=0
  total=$(echo "$cases" | wc -l)
  while read -r name path boundary conf suction ref; do
    k=$((k + 1))
    dir="$out/cases/$name"
    if [ -f "$dir/summary.json" ] && [ -f "$dir/n" ] && [ "$(cat "$dir/n")" = "$n" ] \
       && grep -q lode_limit_states "$dir/summary.json"; then
      echo "run.sh: seed $seed [$k/$total] $name done before, kept" >&2
      continue
    fi
    p=${path/_/ }
    wet=false
    [ "$suction" != 0 ] && wet=true
    target=$strain
    [ "$path" = simple_shear ] && target=$shear
    [ "$path" = simple_shear ] && [ $wet = true ] && target=$wet_shear
    # bias cases: the effective confinement of their wet case, and (fab_) its
    # wet-consolidated packing, saved by a consolidation-only run
    local bias=() src="$out/packing/packing.h5"
    if [ -n "${ref:-}" ]; then
      local wdir="$out/cases/${ref#*:}"
      [ -f "$wdir/summary.json" ] || { echo "run.sh: $name needs ${ref#*:} (not run)" >&2; exit 1; }
      conf=$("$py" "$here/case_tools.py" confinement "$wdir" "$out/$name.confinement.json") \
        || { echo "run.sh: $name: no effective confinement from $wdir" >&2; exit 1; }
      if [ "${ref%%:*}" = fab ]; then
        local prep="$out/prep/${ref#*:}" wline
        wline=$(echo "$cases" | awk -v n="${ref#*:}" '$1 == n')
        if [ ! -f "$prep/prepared.h5" ] || [ "$(cat "$prep/n" 2> /dev/null)" != "$n" ]; then
          echo "run.sh: seed $seed $name: wet consolidation of ${ref#*:}, saved" >&2
          mark_cpu; c0=$(read_cpu)
          set -- $wline
          "$rve" "$prm" "${common[@]}" --set "Packing/Packing source=file" \
            --set "Packing/File=$out/packing/packing.h5" --set "Loading/Path=isotropic" \
            --set "Cell/Boundary=$3" --set "Loading/Confining pressure=$4" \
            --set "Loading/Target strain=1e-6" --set "Capillary bridges/Enabled=true" \
            --set "Capillary bridges/Suction=$5" --set "Packing/Save as=prepared.h5" \
            --set "Packing/Save state=final" --output "$prep" > "$out/prep_${ref#*:}.log" 2>&1 \
            || { echo "run.sh: prep of $name failed (log: $out/prep_${ref#*:}.log)" >&2; exit 1; }
          cpu_since "$c0" > "$prep/cpu_s"
          echo "$n" > "$prep/n"
        fi
        src="$prep/prepared.h5"
        # the wall box of the loaded fabric: compacted straight to the
        # confinement with the material friction (not rebuilt frictionless at 1 kPa)
        bias=(--set "Packing/Packing pressure=$conf" --set "Cell/Wall compaction friction=-1")
      fi
    fi
    # wet cases: particles at every row, for the distant bridges at the limit state
    local parts=()
    [ "$suction" != 0 ] && [ "$mode" != full ] && parts=(--set "Output/Particle interval=1")
    elapsed=$(( $(date +%s) - t_start ))
    echo "run.sh: seed $seed [$k/$total] $name ($p, $boundary, $conf Pa, suction $suction Pa) elapsed ${elapsed} s" >&2
    mark_cpu; c0=$(read_cpu)
    "$rve" "$prm" "${common[@]}" --set "Packing/Packing source=file" \
      --set "Packing/File=$src" \
      --set "Loading/Path=$p" --set "Cell/Boundary=$boundary" \
      --set "Loading/Confining pressure=$conf" --set "Loading/Target strain=$target" \
      --set "Capillary bridges/Enabled=$wet" --set "Capillary bridges/Suction=$suction" \
      ${bias[@]+"${bias[@]}"} ${parts[@]+"${parts[@]}"} \
      --output "$dir" > "$out/$name.log" 2>&1 \
      || { echo "run.sh: case $name failed (log: $out/$name.log)" >&2; tail -5 "$out/$name.log" >&2; exit 1; }
    [ -n "${ref:-}" ] && mv "$out/$name.confinement.json" "$dir/confinement.json"
    if [ ${#parts[@]} -gt 0 ]; then
      "$py" "$here/case_tools.py" distant "$dir" \
        || { echo "run.sh: case $name: distant bridges not read" >&2; exit 1; }
    fi
    cpu_since "$c0" > "$dir/cpu_s"
    echo "$n" > "$dir/n"
    ran=1
  done <<< "$cases"
  local cpu1
  mark_cpu; cpu1=$(read_cpu)  # in this shell: times in $(...) would see a subshell
  if [ $ran = 1 ] || [ ! -f "$out/run_info.txt" ]; then
    {
      echo "$info"
      echo "wall_time_s $(( $(date +%s) - t_start ))"
      echo "loadavg_end $(cut -d' ' -f1 /proc/loadavg 2> /dev/null || echo nan)"
      echo "cpu_time_s $(awk -v a="$cpu0" -v b="$cpu1" 'BEGIN { printf "%.2f\n", b - a }')"
    } > "$out/run_info.txt"
  fi
  rm -f "$out/.times"
}

runs=()
for seed in $(seq 1 "$seeds"); do
  run_seed "$seed" "$out/seed$seed"
  runs+=(--run "$out/seed$seed")
done

# 3. figures and report
if [ $report = false ]; then
  echo "run.sh: --no-report: cases in $out" >&2
  exit 0
fi
compare_args=()
[ -n "$compare" ] && compare_args=(--compare "$compare")
"$py" "$here/report.py" "${runs[@]}" --docs "$docs" --mode "$mode" "${compare_args[@]}"
echo "run.sh: report in $docs/report.md" >&2
