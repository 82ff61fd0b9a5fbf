#!/usr/bin/env bash
# examples/python/triaxial_wet.py against rve: the Python script (module
# unsat_fe2, Debian's python3) and `rve examples/rve/triaxial_wet.prm` must give
# the same peak and residual states, degrees of saturation and largest identity
# residual to the 10 digits of rve's summary.json (relative 1e-9): both do the same
# arithmetic in the same order (the script compares and exits 1 otherwise); so
# must every row of the two history.csv files (below). Then
# examples/plot/plot_rve.py draws the Python history (PNG files).
# examples/python/wet_shear.py, reduced (80 spheres, gamma 0.02): exits 0, its
# shear history ends at gamma = 0.02 (to 1e-5: the path stops within one step
# of strain, about 1e-6 for gamma and 3e-6 for eps_v here),
# the servo holds sigma_yy = sigma_zz = 20 kPa on average over the path within
# 5 % (gain 0.05: the rows scatter by a few %), the isotropic history reaches
# eps_v = 1 %, and both have their figures. Its particle files
# (unsat_fe2.ParticleWriter, every 10 shear rows): the three .pvd list the same
# outputs at the .pvd times gamma of rows 0, 10, 20, ...; each .vtu parses
# (tests/support/check_particles.py's reader, xml.etree + zlib), has the 80
# spheres with ids 0..79 and radii > 0, lines of kind contact and bridge only,
# contacts compressive and bridges tensile, bridges with a volume, and a line
# count within 5 % of the history row's contacts + bridges (the snapshot is the
# state after the row's measured step, the row that of the step: a few pairs
# may differ). examples/plot/plot_particles.py draws them (a PNG) and refuses a
# directory without particle files.
# About 30 s of CPU.
# Usage: python_examples.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$(cd "$1" && pwd); src=$(cd "$2" && pwd); work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
mod=$(cd "$bin/../python" 2> /dev/null && pwd)
if ! ls "$mod"/unsat_fe2*.so > /dev/null 2>&1; then
  echo "FAIL: no unsat_fe2 module in $bin/../python (build the target unsat_fe2)"; exit 1
fi
tables=(--set "Capillary bridges/Table cache directory=$work/tables")
if ! "$bin/rve" "$src/examples/rve/triaxial_wet.prm" --output rve \
     --set "Output/Progress=false" "${tables[@]}" > rve.log 2>&1; then
  echo "FAIL: rve failed"; cat rve.log; exit 1
fi
if ! PYTHONPATH=$mod /usr/bin/python3 "$src/examples/python/triaxial_wet.py" \
     --output py --reference rve/summary.json --table-cache "$work/tables"; then
  echo "FAIL: the Python run differs from rve's (above)"; exit 1
fi
# the Python summary.json holds rve's provenance keys (issue #22 "Units and
# provenance"), its git_describe the module's, its times positive
if ! PYTHONPATH=$mod /usr/bin/python3 - py/summary.json <<'PY'
import json, sys, unsat_fe2 as uf
p = json.load(open(sys.argv[1]))["provenance"]
keys = ["version", "git_describe", "command_line", "working_directory", "start_utc", "host",
        "mpi_ranks", "wall_time_s", "cpu_time_s"]
assert all(k in p for k in keys), [k for k in keys if k not in p]
assert p["git_describe"] == uf.git_describe and p["version"] == uf.__version__, p
assert p["wall_time_s"] > 0 and p["cpu_time_s"] > 0 and "triaxial_wet.py" in p["command_line"], p
print("ok   Python summary.json provenance: %s, %s" % (p["git_describe"], p["start_utc"]))
PY
then
  echo "FAIL: the Python summary.json provenance"; exit 1
fi
# every row and column of the Python history.csv (100 of rve's columns) against
# rve's history.csv, relative to the column's largest value (1e-9: both are
# printed with 10 digits); terms that vanish in exact arithmetic (tr B at
# theta = 0, ~1e-17 Pa of round-off) against 1e-9 of the largest mean stress
if ! /usr/bin/python3 - rve/history.csv py/history.csv <<'PY'
import csv, sys
a = list(csv.DictReader(l for l in open(sys.argv[1]) if l[:1] != "#"))
b = list(csv.DictReader(l for l in open(sys.argv[2]) if l[:1] != "#"))
assert len(a) == len(b), "rows: rve %d, python %d" % (len(a), len(b))
P = max(abs(float(r["p"])) for r in a)
missing = [k for k in b[0] if k not in a[0]]
assert not missing and len(b[0]) == 100, "columns %s" % missing
for k in b[0]:
    scale = max(max(abs(float(r[k])) for r in a), 1e-9 * P)
    for n, (ra, rb) in enumerate(zip(a, b)):
        assert abs(float(ra[k]) - float(rb[k])) <= 1e-9 * scale, \
            "row %d column %s: rve %s, python %s" % (n, k, ra[k], rb[k])
print("ok   history.csv: %d rows x %d columns agree" % (len(b), len(b[0])))
PY
then
  echo "FAIL: the Python history differs from rve's"; exit 1
fi
if ! /usr/bin/python3 "$src/examples/plot/plot_rve.py" py/history.csv --output figs; then
  echo "FAIL: plot_rve.py on the Python history"; exit 1
fi
for f in rve_stress_path rve_q_over_p rve_volumetric rve_decomposition rve_overview; do
  if ! head -c 8 "figs/$f.png" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a"; then
    echo "FAIL: figs/$f.png is not a PNG"; exit 1
  fi
done
if ! PYTHONPATH=$mod /usr/bin/python3 "$src/examples/python/wet_shear.py" --spheres 80 \
     --gamma 0.02 --output shear --table-cache "$work/tables" > shear.log 2>&1; then
  echo "FAIL: wet_shear.py"; cat shear.log; exit 1
fi
if ! /usr/bin/python3 - shear/history.csv shear/isotropic/history.csv <<'PY'
import csv, sys
s = list(csv.DictReader(l for l in open(sys.argv[1]) if l[:1] != "#"))
i = list(csv.DictReader(l for l in open(sys.argv[2]) if l[:1] != "#"))
g = -2 * float(s[-1]["eps_xy"])
assert abs(g - 0.02) < 1e-5, "final gamma %g" % g
for c in ("sig_yy", "sig_zz"):
    m = sum(float(r[c]) for r in s) / len(s)
    assert abs(m - 20e3) < 0.05 * 20e3, "mean %s %g Pa" % (c, m)
ev = sum(float(i[-1][c]) for c in ("eps_xx", "eps_yy", "eps_zz"))
assert abs(ev - 0.01) < 1e-5, "final eps_v %g" % ev
print("ok   wet_shear: gamma %.6f, eps_v %.6f" % (g, ev))
PY
then
  echo "FAIL: wet_shear.py histories"; exit 1
fi
if ! /usr/bin/python3 - "$src/tests/support" shear <<'PY'
import csv, os, sys
import xml.etree.ElementTree as ET
sys.path.insert(0, sys.argv[1])
from check_particles import read_vtu, per_cell
run = sys.argv[2]
rows = list(csv.DictReader(l for l in open(run + "/history.csv") if l[:1] != "#"))
pdir = os.path.join(run, "particles")
series = {w: [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(os.path.join(pdir, w + ".pvd")).getroot().iter("DataSet")]
          for w in ("spheres", "interactions", "box")}
n = len(series["spheres"])
assert n == len(range(0, len(rows), 10)), "%d outputs for %d rows" % (n, len(rows))
assert all(len(v) == n for v in series.values()), "the .pvd files differ"
for k, (t, f) in enumerate(series["spheres"]):
    row = rows[10 * k]
    g = -2 * float(row["eps_xy"])
    assert abs(t - g) < 1e-9 + 1e-6 * g, "%s: pvd time %g, gamma %g" % (f, t, g)
    sp = read_vtu(os.path.join(pdir, f))
    li = read_vtu(os.path.join(pdir, series["interactions"][k][1]))
    assert sp["points"] == 80 and sorted(int(i) for i in sp["arrays"]["id"][1]) == list(range(80)), f
    assert min(sp["arrays"]["radius"][1]) > 0, f
    kind, fn = per_cell(li, "kind"), per_cell(li, "normal_force")
    vol = per_cell(li, "bridge_volume")
    assert set(kind) <= {1, 2}, set(kind)
    assert all(x >= 0 for c, x in zip(kind, fn) if c == 1), "tensile contact in " + f
    assert all(x < 0 for c, x in zip(kind, fn) if c == 2), "compressive bridge in " + f
    assert any(c == 2 and v > 0 for c, v in zip(kind, vol)), "no bridge with a volume in " + f
    want = float(row["coordination"]) * 80 / 2 + float(row["bridges"])
    assert abs(li["cells"] - want) <= 0.05 * want, "%s: %d lines, row %g" % (f, li["cells"], want)
print("ok   wet_shear particles: %d outputs, %d lines in the last" % (n, li["cells"]))
PY
then
  echo "FAIL: wet_shear.py particle files"; exit 1
fi
# examples/plot/plot_particles.py draws the last output (a PNG) and refuses a
# directory without particle files, naming the missing .pvd
/usr/bin/python3 "$src/examples/plot/plot_particles.py" shear/particles --output grains.png \
  > grains.log 2>&1 && head -c 8 grains.png | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" ||
  { echo "FAIL: plot_particles.py"; cat grains.log; exit 1; }
if /usr/bin/python3 "$src/examples/plot/plot_particles.py" shear > bad.log 2>&1 ||
   ! grep -q "spheres.pvd" bad.log; then
  echo "FAIL: plot_particles.py on a directory without particles"; cat bad.log; exit 1
fi
echo "ok   plot_particles.py: grains.png; a wrong directory refused"
for f in shear/rve_overview.png shear/isotropic/rve_overview.png; do
  head -c 8 "$f" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" || { echo "FAIL: $f"; exit 1; }
done
echo "ok: Python and rve agree; wet_shear ran; plots written"
