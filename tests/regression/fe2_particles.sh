#!/usr/bin/env bash
# Particle output of fe2 (Output/Particle interval, Particle points; docs/fe2.md):
# the footing smoke setting (footing_fe2.prm, 8 cells, 32 DEM cells of 150
# spheres, two footing steps of 0.5 mm) on 2 ranks.
# - dry, Particle points = 0,17,31: every point's series has one output per
#   converged step; each file parses (xml.etree, zlib arrays decoded), has
#   the cell's 150 spheres (summary.json dem.spheres_per_cell) with ids
#   0..149, CYCLE = the global step, and as many lines as contacts + bridges,
#   equal to micro's own count of that state (points.csv measured_contacts +
#   measured_bridges: a measured step of a copy of the cell) and to the kinds
#   of the lines; points.csv's utilisation is histories.h5's
#   /state/utilisation of the same point and step (the numbering), 1e-8 rel.;
#   the contacts differ from histories.h5's (measured at the start of the
#   cell's last step) by at most 2 %.
# - wet (s = 100 kPa), Particle points = largest utilisation: the point of
#   each output is the argmax of histories.h5's utilisation of that step,
#   bridge lines exist and their normal force is tensile.
# - bad input, exit 2 before any work, naming the entry and the range: point
#   32 of 32 points, a non-number, a continuum fidelity.
# Usage: fe2_particles.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
prm="$src/examples/footing/footing_fe2.prm"
fail=0
run() { # OUT [args]
  local out=$1; shift
  mpiexec -n 2 --oversubscribe "$bin/fe2" "$prm" --output "$out" \
    --set "Loading/Maximum settlement=0.001" --set "Loading/Initial step=0.5" \
    --set "Loading/Maximum step=0.5" --set "Macro/Cells beside footing=2" \
    --set "Macro/Cells in depth=2" --set "Output/Write fields=false" \
    --set "Output/Histories=true" --set "Output/Particle interval=1" "$@"
}
run dry --set "Output/Particle points=0,17,31" > dry.log 2>&1 \
  || { echo "FAIL dry run exit $?"; tail -20 dry.log; fail=1; }
run wet --set "Output/Particle points=largest utilisation" \
  --set "Capillary bridges/Enabled=true" --set "Loading/Suction=100e3" > wet.log 2>&1 \
  || { echo "FAIL wet run exit $?"; tail -20 wet.log; fail=1; }
if [ $fail -eq 0 ]; then
  /usr/bin/python3 - "$src/tests/support" <<'PY' || fail=1
import csv, json, os, sys
import xml.etree.ElementTree as ET
import h5py, numpy as np
sys.path.insert(0, sys.argv[1])
import check_particles as cp

def check(ok, what):
    if not ok:
        print("FAIL " + what)
        sys.exit(1)

for run, wet in (("dry", False), ("wet", True)):
    h = h5py.File(run + "/histories.h5", "r")
    steps = [int(s) for s in h["steps/global_step"][:]]
    util = h["state/utilisation"][:]
    hc = h["state/contacts"][:]
    n = json.load(open(run + "/summary.json"))["dem"]["spheres_per_cell"]
    rows = list(csv.DictReader(l for l in open(run + "/particles/points.csv") if l[:1] != "#"))
    series = sorted({r["series"] for r in rows})
    want = ["point_0", "point_17", "point_31"] if not wet else ["largest_utilisation"]
    check(series == want, "%s: series %s, expected %s" % (run, series, want))
    for r in rows:
        d = os.path.join(run, "particles", r["series"])
        step, pt = int(r["step"]), int(r["point"])
        row = steps.index(step)
        entries = {int(float(x.get("timestep"))): x.get("file")
                   for x in ET.parse(d + "/interactions.pvd").getroot().iter("DataSet")}
        spheres = {int(float(x.get("timestep"))): x.get("file")
                   for x in ET.parse(d + "/spheres.pvd").getroot().iter("DataSet")}
        check(sorted(entries) == sorted(int(x["step"]) for x in rows if x["series"] == r["series"])
              and sorted(spheres) == sorted(entries), "%s: .pvd steps %s" % (d, sorted(entries)))
        sp = cp.read_vtu(os.path.join(d, spheres[step]))
        li = cp.read_vtu(os.path.join(d, entries[step]))
        check(sp["points"] == n and sp["cells"] == n and int(r["spheres"]) == n,
              "%s step %d: %d spheres, the cell has %d" % (d, step, sp["points"], n))
        check(sorted(int(i) for i in sp["arrays"]["id"][1]) == list(range(n)), "ids")
        for v in (sp, li):
            check(int(round(v["field"].get("CYCLE", 0))) == step, "%s: CYCLE %s" % (d, v["field"]))
        kind = cp.per_cell(li, "kind")
        fn = cp.per_cell(li, "normal_force")
        mc, mb = int(r["measured_contacts"]), int(r["measured_bridges"])
        nc, nb = kind.count(1), kind.count(2)
        check(li["cells"] == mc + mb and nc == mc and nb == mb and li["cells"] == int(r["lines"]),
              "%s step %d: %d lines (%d contacts, %d bridges), the cell counts %d + %d"
              % (d, step, li["cells"], nc, nb, mc, mb))
        check(abs(nc - hc[row, pt]) <= 0.02 * hc[row, pt],
              "%s step %d: %d contacts, histories.h5 %g" % (d, step, nc, hc[row, pt]))
        u = float(r["utilisation"])
        check(abs(u - util[row, pt]) <= 1e-8 * max(1.0, abs(u)),
              "%s step %d point %d: utilisation %g, histories.h5 %g" % (d, step, pt, u, util[row, pt]))
        zsum = sum(sp["arrays"]["coordination"][1])
        check(round(zsum) == 2 * nc, "coordination sums to %g, 2 x %d contacts" % (zsum, nc))
        check(all(f >= 0 for k, f in zip(kind, fn) if k == 1), "tensile contact")
        if wet:
            best = int(np.flatnonzero(util[row] == util[row].max())[0])
            check(pt == best, "step %d: largest utilisation at %d, histories.h5: %d" % (step, pt, best))
            check(nb > 0 and all(f < 0 for k, f in zip(kind, fn) if k == 2),
                  "wet step %d: %d bridges, or one not tensile" % (step, nb))
        else:
            check(nb == 0, "bridges in a dry cell")
        print("ok   %s %s step %d point %d: %d spheres, %d lines = %d contacts + %d bridges"
              % (run, r["series"], step, pt, n, li["cells"], nc, nb))
    check(len(rows) == len(steps) * len(want), "%s: %d rows for %d steps" % (run, len(rows), len(steps)))
PY
fi
bad() { # NAME EXPECT args
  local name=$1 expect=$2; shift 2
  run "bad_$name" "$@" > "bad_$name.log" 2>&1
  local rc=$?
  if [ $rc -eq 2 ] && grep -q -- "$expect" "bad_$name.log"; then echo "ok   bad input: $name"
  else echo "FAIL bad input $name: exit $rc"; cat "bad_$name.log"; fail=1; fi
}
bad range "Particle points: point index 32 is out of range; allowed: 0 to 31" \
  --set "Output/Particle points=3,32"
bad word "Particle points: 'x1' is not a point index" --set "Output/Particle points=1,x1"
bad fidelity "Particle interval = 1 needs DEM cells" --set "Coupling/Fidelity=material"
exit $fail
