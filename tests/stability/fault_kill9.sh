#!/usr/bin/env bash
# kill -9 of rve and of fe2 at random moments (issue 19). Guards against a
# killed run leaving a 0-byte or half-written result (a killed rve used to
# leave a 0-byte summary.json.tmp), against a kill that damages the previous
# complete results in the same directory, and against a restart that loses
# more than one checkpoint interval or continues differently.
# Setting: small deterministic runs (rve: a 100-sphere triaxial to 3 %; fe2: the
# continuum footing with self weight, Output/Checkpoint interval = 1), each
# first run to completion as the reference, then killed TRIALS times at a
# moment uniform in [0.4, 1.1] x the reference's wall time (the first part is
# start-up; seeded: the trials are reproducible up to the machine's timing).
# Asserted after every kill: no visible *.tmp file and no visible 0-byte file
# (log.txt included: a new log replaces the old one at its first write; a
# hidden temporary in flight may be empty); every result file is either
# absent or complete: rve's history.csv, used.prm and summary.json are
# the reference's (summary.json without its wall time and provenance members, which differ
# run to run), so a kill never damages the previous results in the
# directory, and a checkpoint.h5 the killed rve left (Output/Checkpoint
# interval = 3000 DEM steps) restarts with rve --restart DIR to the
# reference's history.csv byte for byte and removes itself; fe2's curve.csv is a prefix of the reference's rows (timing
# columns left out) and summary.json is absent or the reference's. fe2 then
# continues with --restart DIR from the checkpoint that is there: it starts
# at most one checkpoint interval (one step) behind the rows curve.csv had
# at the kill, and ends with the reference's curve.csv and summary.json
# (same rank count: bit for bit at the printed digits, regression/fe2_restart).
# fe2 writes histories.h5 (Output/Histories = true): after every kill each
# visible HDF5 file (checkpoint.h5, histories.h5.part, the snapshot of the
# last checkpoint) reads completely (h5dump), and the restarted run's
# histories.h5 equals the reference's (h5diff, every dataset). Before the
# rows went to a hidden file with a snapshot at each checkpoint, they were
# appended in place to histories.h5.part: a kill during the append could
# leave it unreadable and the restart failed ("cannot write dataset
# /stress/total", seen in 1 of 6 kills).
# Finally a complete run in a directory with the leftovers of kills leaves no
# temporaries at all (hidden ones included).
# Usage: fault_kill9.sh BIN_DIR SOURCE_DIR WORK_DIR [TRIALS]
set -u
bin=$1; src=$2; work=$3; trials=${4:-6}
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
RANDOM=19
# exec: a background job of these is the program itself (kill -9 reaches it)
rve_run() { # OUT [ARGS...]
  local out=$1; shift
  exec "$bin/rve" "$src/examples/rve/triaxial_dry.prm" --output "$out" "$@" \
    --set "Packing/Number of spheres=100" --set "Output/Progress=false" \
    --set "Loading/Target strain=0.03" --set "Output/Checkpoint interval=3000"
}
fe2_run() { # ARGS...
  exec "$bin/fe2" "$src/examples/footing/footing_continuum.prm" \
    --set "Loading/Maximum settlement=0.004" --set "Loading/Self weight=true" \
    --set "Macro/Finite element degree=1" --set "Macro/Quadrature=full" --set "Output/Write fields=true" \
    --set "Output/Checkpoint interval=1" --set "Loading/Maximum step=0.02" \
    --set "Output/Histories=true" "$@"
}
now() { date +%s.%N; }
# kill_at SECONDS COMMAND...: start, kill -9 after SECONDS (if still running)
kill_at() {
  local t=$1; shift
  "$@" > kill.log 2>&1 &
  local pid=$!
  sleep "$t"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
}
moment() { # T R: uniform in [0.4 T, 1.1 T] for R uniform in [0, 32767] ($RANDOM
  # is read by the caller: a command substitution would not advance its sequence)
  python3 -c "import sys; t = float(sys.argv[1]); print('%.3f' % (t * (0.4 + 0.7 * int(sys.argv[2]) / 32767)))" "$1" "$2"
}
no_visible_tmp() { # DIR
  local left
  left=$(find "$1" -maxdepth 1 -name '*.tmp*' ! -name '.*' | tr '\n' ' ')
  [ -z "$left" ] || { echo "FAIL $1: visible temporaries after a kill: $left"; fail=1; }
}
summary_py='
import json, sys
def summary(d, drop=("wall_time", "particle_steps_per_second", "wall_time_s", "wall_time_split_s", "provenance")):
    j = json.load(open(d + "/summary.json"))
    for k in drop: j.pop(k, None)
    return j
'

# ---- rve --------------------------------------------------------------------
t0=$(now); (rve_run ref) > ref.log 2>&1 || { echo "FAIL rve reference"; tail -5 ref.log; exit 1; }
T=$(python3 -c "print($(now) - $t0)")
(rve_run o) > o.log 2>&1 || { echo "FAIL rve first run"; exit 1; }
cp -r o first # the previous complete results (used.prm names o)
zero=0; complete=0; rve_restarts=0
for k in $(seq 1 "$trials"); do
  r=$RANDOM; kill_at "$(moment "$T" "$r")" rve_run o
  no_visible_tmp o
  for f in history.csv used.prm; do
    cmp -s "first/$f" "o/$f" || { echo "FAIL rve kill $k: o/$f is not the complete result"; fail=1; }
  done
  python3 -c "$summary_py
assert summary('o') == summary('ref')" || { echo "FAIL rve kill $k: o/summary.json"; fail=1; }
  [ -n "$(find o -maxdepth 1 -empty -type f ! -name '.*')" ] && { echo "FAIL rve kill $k: 0-byte file: $(find o -maxdepth 1 -empty -type f ! -name '.*')"; fail=1; zero=1; }
  grep -q "rve: done" kill.log && complete=$((complete + 1))
  # a checkpoint left by the kill: the restart ends as the uninterrupted run
  if [ -e o/checkpoint.h5 ]; then
    (rve_run o --restart o) > restart.log 2>&1 || { echo "FAIL rve kill $k: restart"; tail -3 restart.log; fail=1; }
    cmp -s "first/history.csv" "o/history.csv" || { echo "FAIL rve kill $k: restarted history.csv differs"; fail=1; }
    python3 -c "$summary_py
assert summary('o') == summary('ref')" || { echo "FAIL rve kill $k: restarted summary.json"; fail=1; }
    [ -e o/checkpoint.h5 ] && { echo "FAIL rve kill $k: checkpoint.h5 left by a finished restart"; fail=1; }
    rve_restarts=$((rve_restarts + 1))
  fi
done
[ $fail -eq 0 ] && echo "ok   rve: $trials kills in [$(printf %.1f "$(python3 -c "print(0.4*$T)")"), $(printf %.1f "$(python3 -c "print(1.1*$T)")") s] ($complete after the end): the previous results stayed complete, no visible temporary; $rve_restarts restarts from the checkpoint left ended with the uninterrupted history.csv"
(rve_run o) > o.log 2>&1 || { echo "FAIL rve run after the kills"; fail=1; }
left=$(ls -A o | grep -E 'tmp|probe' | tr '\n' ' ')
[ -z "$left" ] || { echo "FAIL rve: temporaries left by a complete run: $left"; fail=1; }

# ---- fe2 --------------------------------------------------------------------
# the kill moment counts from the first curve.csv (the start-up before it is
# most of a small run's wall time): uniform in [0, 1.1 x the reference's
# time from its first curve.csv to its end]
wait_for() { # FILE PID: poll until FILE exists or PID ended
  while [ ! -e "$1" ] && kill -0 "$2" 2>/dev/null; do sleep 0.02; done
}
fe2_run --output fref > fref.log 2>&1 &
pid=$!; wait_for fref/curve.csv $pid; t0=$(now)
wait $pid || { echo "FAIL fe2 reference"; tail -5 fref.log; exit 1; }
T=$(python3 -c "print($(now) - $t0)")
kill_after_curve() { # SECONDS ARGS...
  local t=$1; shift
  fe2_run "$@" > kill.log 2>&1 &
  local pid=$!
  wait_for f/curve.csv $pid
  sleep "$t"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
}
curve_py='
import csv, sys
skip = {"wall_time_s"}
def rows(d):
    return [{k: v for k, v in r.items() if k not in skip} for r in csv.DictReader(l for l in open(d + "/curve.csv") if l[:1] != "#")]
'
restarts=0; finished=0
for k in $(seq 1 "$trials"); do
  rm -rf f
  r=$RANDOM; kill_after_curve "$(python3 -c "print('%.3f' % (1.1 * $T * $r / 32767))")" --output f
  [ -d f ] || continue
  no_visible_tmp f
  [ -n "$(find f -maxdepth 1 -empty -type f ! -name '.*')" ] && { echo "FAIL fe2 kill $k: 0-byte file: $(find f -maxdepth 1 -empty -type f ! -name '.*')"; fail=1; }
  for h in f/*.h5*; do
    [ -e "$h" ] || continue
    h5dump "$h" > /dev/null 2>&1 || { echo "FAIL fe2 kill $k: $h is not readable"; fail=1; }
  done
  n=0
  if [ -e f/curve.csv ]; then
    n=$(python3 -c "$curve_py
a, r = rows('f'), rows('fref')
assert a == r[:len(a)], 'curve.csv is not a prefix of the reference'
print(len(a))") || { echo "FAIL fe2 kill $k: f/curve.csv"; fail=1; continue; }
  fi
  if [ -e f/summary.json ]; then
    python3 -c "$summary_py
assert summary('f') == summary('fref')" || { echo "FAIL fe2 kill $k: f/summary.json"; fail=1; }
  fi
  [ -e f/checkpoint.h5 ] || continue
  (fe2_run --restart f) > restart.log 2>&1 || {
    echo "FAIL fe2 kill $k: restart after a kill at $n rows"; tail -5 restart.log; fail=1; continue; }
  if grep -q "already finished" restart.log; then
    [ -e f/summary.json ] || { echo "FAIL fe2 kill $k: 'already finished' without summary.json"; fail=1; }
    finished=$((finished + 1)); continue
  fi
  from=$(sed -n 's/.*restart from .* at step \([0-9]*\).*/\1/p' restart.log)
  [ -n "$from" ] && [ "$from" -ge $((n - 1)) ] \
    || { echo "FAIL fe2 kill $k: restart from step '$from' with $n rows at the kill"; cat restart.log; fail=1; }
  python3 -c "$curve_py
$summary_py
assert rows('f') == rows('fref')
assert summary('f') == summary('fref')" || { echo "FAIL fe2 kill $k: restarted run differs"; fail=1; }
  h5diff fref/histories.h5 f/histories.h5 > h5diff.log 2>&1 \
    || { echo "FAIL fe2 kill $k: restarted histories.h5 differs"; head -5 h5diff.log; fail=1; }
  [ -e f/histories.h5.part ] && { echo "FAIL fe2 kill $k: histories.h5.part left by a finished restart"; fail=1; }
  restarts=$((restarts + 1))
done
[ $fail -eq 0 ] && echo "ok   fe2: $trials kills in [0, $(printf %.2f "$(python3 -c "print(1.1*$T)")") s] after the first curve.csv: $restarts restarts from the checkpoint left, each lost at most one step and ended as the reference; $finished after the end ('already finished')"
# a complete run over the leftovers of a kill leaves no temporaries
rm -rf f; kill_after_curve "$(python3 -c "print(0.5 * $T)")" --output f
(fe2_run --output f) > f.log 2>&1 || { echo "FAIL fe2 run after a kill"; tail -5 f.log; fail=1; }
left=$(ls -A f | grep -E 'tmp|part|probe' | tr '\n' ' ')
[ -z "$left" ] || { echo "FAIL fe2: temporaries left by a complete run: $left"; fail=1; }
exit $fail
