#!/usr/bin/env bash
# Smoke test of the accuracy-against-time studies (examples/accuracy/run.sh
# --smoke, fe2 on one rank; 65-80 s of CPU, so 1-1.5 min on 2 idle cores;
# measured Dec 24: 204 s wall at nice 10 and load 5-7, 8.3 min at nice 15
# beside load 8-13): the command exits 0, writes
# a CSV and a PNG per study and the report with its six sections, and the
# error falls as a setting refines wherever the smoke sweep has two settings.
# The properties, and why each must hold (none is a fixed number):
#  1. cell size: the scatter (std over 4 packings) of the peak friction angle
#     of 1,000-sphere cells is below that of 100-sphere cells. The peak
#     stress of a periodic cell is an average over its contacts, so its
#     packing-to-packing scatter falls about as 1/sqrt(N): ~3x here, far more
#     than the sampling uncertainty of a 4-packing standard deviation.
#  2. quasi-static control: on the same packing, the stress path at
#     I = 1e-3 is nearer the one at I = 2.5e-4 than the path at I = 1e-2 is.
#     The inertial part of the stress grows with I; at 1e-2 the cell is no
#     longer quasi-static (q/p rises by several per cent), at 1e-3 it is.
#     And the FE² point's trials (trial_cost) imposed at Max inertial number
#     3e-4 are nearer the reference (imposed at 2.5e-4, relaxed to 1e-6) than
#     those imposed at 1e-2: the same rate argument. (Not the relaxation
#     tolerance: at Max inertial number 1e-3 the trial error is set by the
#     imposition rate, and the quick run shows it flat from 1e-3 to 1e-5, so
#     no trend in the tolerance can be asserted.)
#  3. capillary model: at every sampled bridge the table's force is nearer
#     the exact one than Willett's (approx) is (table ~1e-4, approx several
#     per cent: docs/capillary.md), and the cell's suction stress p_s with
#     approx differs more from the default table's than the coarse table's
#     does (the coarse table is within 1e-3 in force; the approx bridge
#     force and life are off by per cents to several times).
#  4/5. tangent and fidelity: the runs are made and their rows written (the
#     smoke ramp is too short for a trend).
#  6. mesh: the continuum footing capacity on one refinement is nearer the
#     twice-refined mesh than the coarse mesh's (displacement-FE limit loads
#     converge from above, docs/fe2.md mesh studies).
# Usage: accuracy_smoke.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
t0=$(date +%s)
if ! "$src/examples/accuracy/run.sh" --smoke --np 1 --build "$bin/.." --out "$work/run" --docs "$work/docs" \
     > "$work/run.log" 2>&1; then
  echo "FAIL: run.sh --smoke failed"; tail -20 "$work/run.log"; exit 1
fi
echo "run.sh --smoke: $(( $(date +%s) - t0 )) s"
py=python3
/usr/bin/python3 -c 'import matplotlib' 2> /dev/null && py=/usr/bin/python3
"$py" - "$work" <<'PY'
import csv, math, os, sys
work = sys.argv[1]
d = os.path.join(work, "docs", "accuracy-vs-time")
rep = open(os.path.join(work, "docs", "accuracy-vs-time.md")).read()
for sec in ("## 1. Cell size", "## 2. Quasi-static control", "## 3. Capillary model",
            "## 4. Tangent", "## 5. Fidelity", "## 6. Mesh", "## Headline"):
    assert sec in rep, "report lacks " + sec
files = ["study1_cell_size", "study2_quasi_static", "study2_fe2_point_relaxation", "study3_capillary",
         "study3_bridge_force", "study4_tangent", "study5_fidelity", "study6_mesh"]
try:
    import matplotlib  # noqa: F401
    plots = True
except Exception:
    plots = False
for f in files:
    p = os.path.join(d, f + ".csv")
    assert os.path.isfile(p) and os.path.getsize(p) > 0, "missing " + p
    rows = list(csv.reader(open(p)))
    assert len(rows) >= 2, f + ".csv has no data row"
    if plots and f != "study3_bridge_force":
        assert os.path.isfile(os.path.join(d, f + ".png")), "missing " + f + ".png"
def rows(f):
    return list(csv.DictReader(open(os.path.join(d, f + ".csv"))))
def col(r, start):
    return next(v for k, v in r.items() if k.startswith(start))
def fl(x):
    return float(x) if x not in ("", None) else float("nan")
import statistics
# 1. scatter of the peak angle at 1000 below that at 100
pk = {}
for r in rows("study1_cell_size"):
    if r["metric"] == "phi_peak_deg":
        pk.setdefault(int(r["spheres_per_cell"]), []).append(fl(col(r, "value")))
s100, s1000 = statistics.stdev(pk[100]), statistics.stdev(pk[1000])
print(f"1. peak-angle scatter: 100 spheres {s100:.3f} deg, 1000 spheres {s1000:.3f} deg ({len(pk[100])} packings)")
assert s1000 < s100, "the scatter does not fall with the cell size"
# 2. stress-path error falls from I = 1e-2 to 1e-3; trial error from tol 1e-2 to 1e-4
pe = {r[next(iter(r))]: fl(col(r, "value")) for r in rows("study2_quasi_static") if r["metric"] == "stress_path_error"}
print(f"2. stress-path error vs I = 2.5e-4: I = 1e-2 {pe['1e-2']:.4g}, I = 1e-3 {pe['1e-3']:.4g}")
assert pe["1e-3"] < pe["1e-2"], "the stress-path error does not fall with the inertial number"
tc = {r[next(iter(r))]: fl(col(r, "error_mean")) for r in rows("study2_fe2_point_relaxation")}
a, b = tc["damping:inertial=1e-2"], tc["damping:inertial=3e-4"]
print(f"2. FE² point trial error: Max inertial number 1e-2 {a:.4g}, 3e-4 {b:.4g}")
assert b < a, "the trial error does not fall with the point's inertial number"
# 3. table nearer exact than approx at every bridge; cell p_s: approx farther than coarse
fe = {}
for r in rows("study3_bridge_force"):
    fe.setdefault((r["radius_ratio"], r["suction_Pa"], r["gap_over_rupture_gap"]), {})[r["model"]] = fl(col(r, "relative_error"))
for k, v in fe.items():
    assert v["table"] < v["approx"], f"bridge {k}: table error {v['table']} not below approx {v['approx']}"
print(f"3. bridge force: table below approx at all {len(fe)} sampled bridges "
      f"(max table {max(v['table'] for v in fe.values()):.2g}, min approx {min(v['approx'] for v in fe.values()):.2g})")
ps = {}
for r in rows("study3_capillary"):
    if r["metric"].startswith("ps_"):
        ps.setdefault(r[next(iter(r))], []).append(fl(col(r, "relative error")))
ea, ec = max(ps["approx"]), max(ps["coarse"])
print(f"3. cell p_s error vs the default table: approx {ea:.3g}, coarse table {ec:.3g}")
assert ec < ea, "the coarse table's p_s is not nearer the default table than approx's"
# 4, 5: rows written
assert len(rows("study4_tangent")) >= 1 and len(rows("study5_fidelity")) >= 2
# 6. mesh: r1 nearer r2 than r0
m = {r["global_refinements"]: fl(col(r, "error (")) for r in rows("study6_mesh")}
print(f"6. continuum capacity error vs r2: r0 {m['0']:.4g}, r1 {m['1']:.4g}")
assert m["1"] < m["0"], "the capacity error does not fall with the mesh"
print("accuracy smoke: all properties hold")
PY
