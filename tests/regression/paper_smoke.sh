#!/usr/bin/env bash
# Smoke test of the study reproduction pipeline (examples/paper/run.sh
# --smoke: 150 spheres, 1-2 % strain, six cases: periodic triaxial at 2 and
# 10 kPa, wall triaxial, periodic simple shear, wet wall triaxial and wet
# simple shear at 100 kPa suction). Checks: the run exits 0; report.md has
# every section; results.json has a finite dry friction angle in (10, 50)
# deg, finite RMS values, initial S_r > 0 and < 20 % for each wet case; the
# wall case's history has the wall columns with wall_identity_residual < 0.1
# and finite; the simple-shear case has a finite limit-state angle for each
# Lode correction; with matplotlib every figure named in results.json exists.
# The numbers are not checked against the study here (too small a run):
# docs/paper/report.md does that for the default run.
# Usage: paper_smoke.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
# the wall-box examples are valid; simple shear with walls is refused naming the entry
for ex in triaxial_walls_dry triaxial_walls_wet; do
  "$bin/rve" "$src/examples/rve/$ex.prm" --check > "$work/$ex.check" 2>&1 \
    || { echo "FAIL: $ex.prm --check"; cat "$work/$ex.check"; exit 1; }
done
"$bin/rve" "$src/examples/rve/simple_shear_dry.prm" --set "Cell/Boundary=walls" --check \
  > "$work/ss_walls.check" 2>&1
rc=$?
if [ $rc -ne 2 ] || ! grep -q "Cell/Boundary" "$work/ss_walls.check"; then
  echo "FAIL: simple shear with walls: exit $rc"; cat "$work/ss_walls.check"; exit 1
fi
if ! "$src/examples/paper/run.sh" --smoke --bin "$bin" --out "$work/run" --docs "$work/docs" \
     > "$work/run.log" 2>&1; then
  echo "FAIL: run.sh --smoke failed"; tail -20 "$work/run.log"; exit 1
fi
py=python3
/usr/bin/python3 -c 'import matplotlib' 2> /dev/null && py=/usr/bin/python3
"$py" - "$work" <<'PY'
import csv, json, math, os, sys
work = sys.argv[1]
docs = os.path.join(work, "docs")
rep = open(os.path.join(docs, "report.md")).read()
for sec in ("## Set-up", "## Dry limit states", "## Degrees of saturation",
            "## Effective limit states", "## The interface term M", "## Checks", "## Run time"):
    assert sec in rep, "report.md lacks " + sec
res = json.load(open(os.path.join(docs, "results.json")))
phi = res["friction_angle_deg"]
assert math.isfinite(phi) and 10 < phi < 50, "friction angle %r" % phi
for k in ("dry_rms", "rms_total", "rms_eff", "rms_effM", "wall_time_s"):
    assert math.isfinite(res[k]) and res[k] >= 0, "%s = %r" % (k, res[k])
assert len(res["initial_Sr_percent"]) == 2, res["initial_Sr_percent"]
for n, sr in res["initial_Sr_percent"].items():
    assert 0 < sr < 20, "%s: S_r %r %%" % (n, sr)
# the rve's Lode-corrected limit states reach the report: one per criterion
for k in ("none", "mohr_coulomb", "matsuoka_nakai", "lade_duncan"):
    v = res["stats"]["case/ss_p_10/dry/%s/phi_deg" % k]["mean"]
    assert math.isfinite(v) and 0 < v < 60, "%s: %r" % (k, v)
rows = list(csv.DictReader(l for l in open(os.path.join(work, "run", "seed1", "cases", "tx_w_10", "history.csv")) if l[:1] != "#"))
for c in ("lw_xx", "lw_p", "wall_identity_residual", "wall_contacts", "box_y"):
    assert c in rows[0], "wall column %s missing" % c
for r in rows:
    v = float(r["wall_identity_residual"])
    assert math.isfinite(v) and v < 0.1, "wall_identity_residual %r" % v
try:
    import matplotlib  # noqa: F401
    assert res["figures"], "no figures with matplotlib installed"
    for f in res["figures"]:
        assert os.path.getsize(os.path.join(docs, f["file"])) > 1000, f
except ImportError:
    pass
print("paper smoke: phi %.1f deg, RMS total %.3f eff %.3f, figures %d"
      % (phi, res["rms_total"], res["rms_eff"], len(res["figures"])))
PY
