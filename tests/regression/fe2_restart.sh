#!/usr/bin/env bash
# Restart equals an uninterrupted run (issue 6). Quantity: every column of
# curve.csv except wall_time_s, and summary.json except wall_time_s, wall_time_split_s and provenance, of the
# continuum footing (self weight: a geostatic stage, then a short settlement
# ramp). Reference: the same run uninterrupted on 2 ranks. Tolerances: the
# same text (bit for bit at the printed 10 digits) for a restart on the same
# rank count, split inside the footing stage and at the stage boundary;
# relative 1e-8 when a 2-rank checkpoint continues on 1 rank (another
# partition: MUMPS and the sums round differently). Also: a truncated file,
# a non-HDF5 file and a checkpoint of other parameters are errors naming the
# file. histories.h5 is read back with h5py (layout, identities, restarts).
# Usage: fe2_restart.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
prm="$src/examples/footing/footing_continuum.prm"
run() { # NP OUT [args]
  local np=$1 out=$2; shift 2
  mpiexec -n "$np" --oversubscribe "$bin/fe2" "$prm" --output "$out" \
    --set "Loading/Maximum settlement=0.004" --set "Loading/Self weight=true" \
    --set "Macro/Finite element degree=1" --set "Macro/Quadrature=full" \
    --set "Output/Write fields=false" --set "Output/Checkpoint interval=2" "$@"
}
fail=0
run 2 full > full.log 2>&1 || { echo "FAIL uninterrupted run exit $?"; tail -20 full.log; exit 1; }
for split in 1 3; do
  run 2 "s$split" --set "Output/Stop after steps=$split" > "s$split.a.log" 2>&1 \
    || { echo "FAIL run stopped after $split steps"; tail -5 "s$split.a.log"; fail=1; }
  grep -q "continue with fe2 --restart" "s$split.a.log" || { echo "FAIL no stop message"; fail=1; }
  [ ! -e "s$split/summary.json" ] || { echo "FAIL stopped run wrote summary.json"; fail=1; }
  run 2 "s$split" --restart "s$split" > "s$split.b.log" 2>&1 \
    || { echo "FAIL restart after $split steps exit $?"; tail -5 "s$split.b.log"; fail=1; }
done
run 2 r1 --set "Output/Stop after steps=3" > r1.a.log 2>&1
run 1 r1b --restart r1 > r1.b.log 2>&1 || { echo "FAIL 1-rank restart"; tail -5 r1.b.log; fail=1; }
python3 - <<'PY' || fail=1
import csv, json
def curve(d):
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in csv.DictReader(l for l in open(d + "/curve.csv") if l[:1] != "#")]
def summary(d):
    j = json.load(open(d + "/summary.json")); j.pop("wall_time_s"); j.pop("wall_time_split_s", None); j.pop("provenance"); return j
ref, refs = curve("full"), summary("full")
assert len(ref) >= 5 and ref[0]["stage"] == "geostatic", ref
for d in ["s1", "s3"]:
    assert curve(d) == ref, (d, curve(d), ref)
    assert summary(d) == refs, (d, summary(d), refs)
    print("ok   restart after %s steps, 2 ranks: curve.csv (%d rows) and summary.json identical" % (d[1:], len(ref)))
c = curve("r1b"); s = summary("r1b")
assert len(c) == len(ref)
worst = 0.0
for a, b in zip(c, ref):
    for k in a:
        if k == "stage": assert a[k] == b[k]; continue
        # the residual left at a converged step (~1e-9 of the scale) is round-off:
        # compared exactly on the same rank count above, not across rank counts
        if k == "residual_ratio": continue
        x, y = float(a[k]), float(b[k])
        worst = max(worst, abs(x - y) / max(abs(y), 1e-300) if y else abs(x))
for k in ["peak_pressure_Pa", "limit_reaction", "settlement_at_end_m", "steps", "newton_iterations"]:
    worst = max(worst, abs(s[k] - refs[k]) / max(abs(refs[k]), 1e-300))
assert worst < 1e-8, worst
print("ok   2-rank checkpoint continued on 1 rank: max relative difference %.2g" % worst)
PY
# histories.h5 (h5py of Debian's python3-h5py): the layout of docs/fe2.md, one row
# per curve row, total = effective - p_s I (compression positive, exact), the
# pressure column equals curve.csv, compression under the footing, and the
# restarted runs' histories equal the uninterrupted one's (bit for bit).
/usr/bin/python3 - <<'PY' || fail=1
import csv, h5py, numpy as np
rows = list(csv.DictReader(l for l in open("full/curve.csv") if l[:1] != "#"))
f = h5py.File("full/histories.h5", "r")
assert f.attrs["sign_convention"] == b"compression positive"
S, P = len(rows), int(f.attrs["n_points"])
for k in ["stress/total", "stress/effective", "stress/suction_chi", "stress/B", "stress/M"]:
    assert f[k].shape == (S, P, 6), (k, f[k].shape)
for k in ["suction", "suction_stress", "utilisation", "failed", "plastic_multiplier",
          "degree_of_saturation", "porosity", "contacts", "bridges"]:
    assert f["state/" + k].shape == (S, P), k
assert f["points/x"].shape == (P, 2) and f["points/cell_id"].shape == (P, 4)
tot, eff, ps = f["stress/total"][:], f["stress/effective"][:], f["state/suction_stress"][:]
iso = np.zeros(6); iso[:3] = 1
assert np.array_equal(tot, eff - ps[:, :, None] * iso), "total != effective - p_s I"
q = np.array([float(r["pressure_Pa"]) for r in rows])
assert np.allclose(f["steps/pressure"][:], q, rtol=1e-9, atol=0), (f["steps/pressure"][:], q)
x = f["points/x"][:]
under = (x[:, 0] < 1.0) & (x[:, 1] > -0.5)
assert under.any() and (tot[-1, under, 1] > 0).all(), "no compression under the footing"
for d in ["s1", "s3", "r1b"]:
    g = h5py.File(d + "/histories.h5", "r")
    for k in ["stress/total", "state/utilisation", "steps/load_factor"]:
        a, b = g[k][:], f[k][:]
        if d == "r1b":
            assert a.shape == b.shape and np.allclose(a, b, rtol=1e-8, atol=1e-6), (d, k)
        else:
            assert np.array_equal(a, b), (d, k)
print("ok   histories.h5: %d steps x %d points, layout, total = effective - p_s I, restarts equal" % (S, P))
PY
# Explicit dynamics restarts bit for bit: the checkpoint holds the nodal
# velocities, the stage's lumped masses and the energies (/dynamics). The
# continuum footing with Macro/Solution strategy = explicit, 2.5 mm load steps
# of 50 time steps and a 0.5 % hold (the steps end while the nodes still move,
# so a restart from rest would differ), split after 2 of its 4 steps.
# Reference: the same run uninterrupted. Tolerance: identical curve.csv outside
# wall time. Before the fix the restarted step 3 differed in the 4th digit.
ex=(--set "Loading/Self weight=false" --set "Macro/Solution strategy=explicit"
    --set "Macro/Explicit substeps=50" --set "Macro/Explicit tolerance=0.005"
    --set "Macro/Explicit hold substeps=400" --set "Loading/Maximum settlement=0.01"
    --set "Loading/Stop at peak=false" --set "Loading/Initial step=0.25"
    --set "Loading/Maximum step=0.25" --set "Loading/Minimum step=0.25")
run 2 ex_full "${ex[@]}" > ex_full.log 2>&1 || { echo "FAIL explicit run exit $?"; tail -5 ex_full.log; fail=1; }
run 2 ex_split "${ex[@]}" --set "Output/Stop after steps=2" > ex_a.log 2>&1 \
  || { echo "FAIL explicit run stopped after 2 steps"; tail -5 ex_a.log; fail=1; }
# the restart runs 2 threads per rank: Macro/Threads per rank sets resources
# only (bit for bit the result of 1 thread), so it is not in the fingerprint
run 2 ex_split "${ex[@]}" --restart ex_split --set "Macro/Threads per rank=2" > ex_b.log 2>&1 \
  || { echo "FAIL explicit restart exit $?"; tail -5 ex_b.log; fail=1; }
python3 - <<'PY' || fail=1
import csv
def curve(d):
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in csv.DictReader(l for l in open(d + "/curve.csv") if l[:1] != "#")]
a, b = curve("ex_full"), curve("ex_split")
assert len(a) == 4, len(a)
moving = [float(r["kinetic_energy_ratio"]) for r in a]
assert moving[1] > 0, "the checkpointed step ended at rest: the test could not fail"
for i, (x, y) in enumerate(zip(a, b)):
    assert x == y, ("row", i, {k: (x[k], y[k]) for k in x if x[k] != y[k]})
print("ok   explicit restart after 2 of 4 steps, 2 ranks (the restart on 2 threads each): curve.csv identical (kinetic/work at the split %.2g)" % moving[1])
PY
# Bad checkpoints: clear errors naming the file, exit status non-zero.
mkdir -p trunc junk other
head -c 20000 s3/checkpoint.h5 > trunc/checkpoint.h5
echo "not hdf5" > junk/checkpoint.h5
cp s3/checkpoint.h5 other/
for d in trunc junk missing; do
  run 2 "o_$d" --restart "$d" > "$d.log" 2>&1 && { echo "FAIL $d checkpoint accepted"; fail=1; }
  grep -q "checkpoint file $d/checkpoint.h5" "$d.log" || { echo "FAIL $d: file not named"; cat "$d.log"; fail=1; }
done
run 2 o_other --restart other --set "Material/Cohesion=1000" > other.log 2>&1 && { echo "FAIL other .prm accepted"; fail=1; }
grep -q "checkpoint file other/checkpoint.h5: written with other parameters.*Cohesion" other.log \
  || { echo "FAIL other .prm: no clear error"; cat other.log; fail=1; }
[ $fail -eq 0 ] && echo "ok   truncated, non-HDF5, missing and other-parameter checkpoints are errors naming the file"
exit $fail
