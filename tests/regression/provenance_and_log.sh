#!/usr/bin/env bash
# Provenance, log.txt and progress lines of rve and fe2 (issue 22; docs/rve.md,
# docs/fe2.md). Checks:
#  - summary.json of rve (1 process) and of fe2 (2 ranks) is strict JSON
#    (Python's json with NaN and Infinity refused) and holds "provenance":
#    version and git_describe as --version prints them, the command line
#    (shell-quoted: it splits back into the words the run was given), the
#    working directory, a UTC ISO 8601 start within this test's run, the host
#    name, the rank count (1 and 2), wall and CPU times > 0 with the wall time
#    at most the run's measured duration;
#  - log.txt is in the output directory and holds the run's headline ("rve:
#    done in", fe2's "... steps, ... Newton iterations"): rve's is its stderr
#    byte for byte, fe2's holds the lines rank 0 wrote to stdout and stderr;
#    a restart (fe2 --restart) appends to the log of the stopped run;
#    kill -9 leaves a log that holds the lines written before the kill;
#  - with stderr a file the progress is plain lines: no \r in rve's stderr;
#    on a terminal (script(1) gives one) the same run refreshes its line in
#    place (\r, so the run is long enough to show one) and its log.txt has
#    the plain 100 % line and no \r.
# Usage: provenance_and_log.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$(cd "$1" && pwd); src=$(cd "$2" && pwd); work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
fail=0
t0=$(date +%s)
rve_args=("$src/examples/rve/triaxial_dry.prm" --set "Packing/Number of spheres=400"
          --set "Loading/Target strain=0.04" --set "Output/Progress=true")

# --- rve, stderr a file
s=$(date +%s.%N)
"$bin/rve" "${rve_args[@]}" --output rve > rve.out 2> rve.err || { echo "FAIL rve exit $?"; cat rve.err; fail=1; }
e=$(date +%s.%N)
check_summary() { # DIR RANKS SECONDS ARGV... (ARGV: the run's words)
  python3 - "$@" <<'PY'
import datetime, json, shlex, socket, subprocess, sys, os
d, ranks, seconds, argv = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), sys.argv[4:]
def refuse(c): raise ValueError("not JSON: " + c)
j = json.loads(open(d + "/summary.json").read(), parse_constant=refuse)
p = j["provenance"]
keys = ["version", "git_describe", "command_line", "working_directory", "start_utc",
        "host", "mpi_ranks", "wall_time_s", "cpu_time_s"]
assert list(p.keys()) == keys, list(p.keys())
exe = os.path.basename(argv[0])
line = subprocess.run([argv[0], "--version"], capture_output=True, text=True).stdout.strip()
assert line == "%s %s (git %s)" % (exe, p["version"], p["git_describe"]), (line, p)
assert shlex.split(p["command_line"]) == argv, (p["command_line"], argv)
assert p["working_directory"] == os.getcwd(), p["working_directory"]
start = datetime.datetime.strptime(p["start_utc"], "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=datetime.timezone.utc)
now = datetime.datetime.now(datetime.timezone.utc)
t0 = datetime.datetime.fromtimestamp(int(os.environ["T0"]), datetime.timezone.utc)
assert t0 <= start <= now, (p["start_utc"], t0, now)
assert p["host"] == socket.gethostname(), p["host"]
assert p["mpi_ranks"] == ranks, p["mpi_ranks"]
assert 0 < p["wall_time_s"] <= seconds, (p["wall_time_s"], seconds)
assert p["cpu_time_s"] > 0, p["cpu_time_s"]
print("ok   %s/summary.json: strict JSON, provenance %s on %s, %d rank(s), %.2f s wall, %.2f s CPU"
      % (d, p["git_describe"], p["host"], ranks, p["wall_time_s"], p["cpu_time_s"]))
PY
}
export T0=$t0
check_summary rve 1 "$(python3 -c "print($e - $s)")" "$bin/rve" "${rve_args[@]}" --output rve || fail=1
if [ ! -f rve/log.txt ]; then echo "FAIL rve: no log.txt"; fail=1
else
  grep -q "^rve: done in" rve/log.txt || { echo "FAIL rve: log.txt lacks the headline"; fail=1; }
  cmp -s rve/log.txt rve.err || { echo "FAIL rve: log.txt is not the run's stderr"; diff rve/log.txt rve.err | head; fail=1; }
  [ ! -s rve.out ] || { echo "FAIL rve: unexpected stdout"; fail=1; }
fi
if grep -q $'\r' rve.err; then echo "FAIL rve: \\r in stderr that is not a terminal"; fail=1
else echo "ok   rve: log.txt is its stderr, no \\r in it"; fi

# --- the same run on a terminal
if ! command -v script > /dev/null; then echo "FAIL: script(1) missing (package bsdutils)"; fail=1
else
  cmd="'$bin/rve'"; for a in "${rve_args[@]}" --output tty; do cmd+=" '$a'"; done
  script -qec "$cmd" /dev/null > tty.out 2>&1 < /dev/null
  bad=0
  grep -q $'\rrve: ' tty.out || { echo "FAIL rve on a terminal: no \\r refresh of the progress line"; bad=1; }
  grep -q "rve: 100.0% triaxial" tty/log.txt || { echo "FAIL rve on a terminal: log.txt lacks the plain 100 % line"; bad=1; }
  if grep -q $'\r' tty/log.txt; then echo "FAIL rve on a terminal: \\r in log.txt"; bad=1; fi
  [ $bad -eq 0 ] && echo "ok   rve on a terminal: \\r refreshes there, plain lines in log.txt"
  [ $bad -eq 0 ] || fail=1
fi

# --- kill -9 leaves the log written so far (a run far longer than the wait:
# 400 spheres to 8 of strain; its first lines come within a few seconds)
( exec "$bin/rve" "$src/examples/rve/triaxial_dry.prm" --output killed --set "Packing/Number of spheres=400" \
    --set "Loading/Target strain=8" --set "Output/Progress=false" > killed.err 2>&1 ) &
pid=$!
for _ in $(seq 1 300); do grep -q "spheres, time step" killed/log.txt 2>/dev/null && break; sleep 0.1; done
if kill -9 $pid 2>/dev/null; then wait $pid 2>/dev/null
  if grep -q "^micro::Cell: time step" killed/log.txt 2>/dev/null && grep -q "^rve: 400 spheres" killed/log.txt &&
     cmp -s killed/log.txt killed.err; then echo "ok   rve killed: log.txt holds the lines before the kill"
  else echo "FAIL rve killed: log.txt"; cat killed/log.txt 2> /dev/null; fail=1; fi
else echo "FAIL rve killed: the run ended before the kill"; cat killed.err; fail=1; fi

# --- fe2 on 2 ranks, stopped and restarted
fe2_args=("$src/examples/footing/footing_continuum.prm" --set "Loading/Maximum settlement=0.004"
          --set "Output/Write fields=false")
s=$(date +%s.%N)
mpiexec -n 2 --oversubscribe "$bin/fe2" "${fe2_args[@]}" --output fe2 > fe2.out 2> fe2.err ||
  { echo "FAIL fe2 exit $?"; tail fe2.err; fail=1; }
e=$(date +%s.%N)
check_summary fe2 2 "$(python3 -c "print($e - $s)")" "$bin/fe2" "${fe2_args[@]}" --output fe2 || fail=1
python3 - <<'PY' || fail=1
log = open("fe2/log.txt").read().splitlines()
ran = open("fe2.out").read().splitlines() + open("fe2.err").read().splitlines()
assert sorted(log) == sorted(ran), "log.txt is not what rank 0 wrote"
assert any(l.startswith("fe2: ") and " Newton iterations, " in l for l in log), "no headline"
assert not any("\r" in l for l in ran), "\\r in fe2's stderr"
print("ok   fe2: log.txt holds the %d lines of stdout and stderr, with the headline" % len(log))
PY
mpiexec -n 2 --oversubscribe "$bin/fe2" "${fe2_args[@]}" --output fr --set "Output/Stop after steps=2" > fr1.txt 2>&1 ||
  { echo "FAIL fe2 stop exit $?"; fail=1; }
mpiexec -n 2 --oversubscribe "$bin/fe2" "${fe2_args[@]}" --restart fr > fr2.txt 2>&1 ||
  { echo "FAIL fe2 restart exit $?"; fail=1; }
python3 - <<'PY' || fail=1
log = open("fr/log.txt").read()
a, b = log.find("stopped after 2 steps"), log.find(" Newton iterations, ")
assert 0 <= a < b, "log.txt of the restarted run does not hold both invocations in order"
print("ok   fe2 --restart appends to log.txt")
PY
[ $fail -eq 0 ] && echo "ok"
exit $fail
