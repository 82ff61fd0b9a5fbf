#!/usr/bin/env bash
# histories.h5 of DEM runs has every column (issue 19): a wet run (Fidelity =
# full, s = 100 kPa) and a dry adaptive run (Fidelity = adaptive) of the
# footing smoke setting (footing_fe2.prm, 8 cells, 32 DEM cells of 150
# spheres, weightless: one footing step of 0.5 mm), each point recorded
# through coupling::DemPoint (no cast to a concrete point).
# Quantities and references, per point and step:
# - every tensor and state column is finite (before the fix the wet and the
#   adaptive points wrote NaN for B, M, S_r, porosity, contacts, bridges);
# - wet: s chi is the tensor of docs/physics.md §3, not p_s I: some off-diagonal
#   component differs from 0 and the diagonal is not isotropic (a DEM cell
#   has a fabric); its mean is at least s S_r n, since
#   chi = (V_l/V) I + (1/V) sum R int n(x)n dS (wetted caps, positive
#   semi-definite) and V_l/V = S_r n (exact inequality, 1e-9 rel. slack for
#   round-off); 0 < S_r < 1; bridges >= 1; 0.2 < n < 0.6; contacts >= 1;
# - dry adaptive: s chi = B = M = 0, S_r = 0, bridges = 0 exactly (a dry
#   cell), 0.2 < n < 0.6 and contacts >= 1 (the cell's own values).
# Usage: fe2_dem_histories.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
prm="$src/examples/footing/footing_fe2.prm"
run() { # OUT [args]
  local out=$1; shift
  mpiexec -n 2 --oversubscribe "$bin/fe2" "$prm" --output "$out" \
    --set "Loading/Maximum settlement=0.0005" --set "Loading/Initial step=1" \
    --set "Loading/Maximum step=1" --set "Macro/Cells beside footing=2" \
    --set "Macro/Cells in depth=2" --set "Output/Write fields=false" \
    --set "Output/Histories=true" "$@"
}
run wet --set "Capillary bridges/Enabled=true" --set "Loading/Suction=100e3" > wet.log 2>&1 \
  || { echo "FAIL wet run exit $?"; tail -20 wet.log; exit 1; }
run adaptive --set "Coupling/Fidelity=adaptive" > adaptive.log 2>&1 \
  || { echo "FAIL adaptive run exit $?"; tail -20 adaptive.log; exit 1; }
/usr/bin/python3 - <<'PY'
import h5py, numpy as np, sys
fail = 0
def check(name, ok, what):
    global fail
    if not ok:
        fail = 1
        print("FAIL %s: %s" % (name, what))
tensors = ["total", "effective", "suction_chi", "B", "M"]
scalars = ["suction", "suction_stress", "utilisation", "failed", "plastic_multiplier",
           "degree_of_saturation", "porosity", "contacts", "bridges"]
for name in ["wet", "adaptive"]:
    f = h5py.File(name + "/histories.h5", "r")
    T = {k: f["stress/" + k][:] for k in tensors}
    S = {k: f["state/" + k][:] for k in scalars}
    steps, points = S["porosity"].shape
    check(name, steps >= 1 and points == 32, "shape %s" % (S["porosity"].shape,))
    for k, v in list(T.items()) + list(S.items()):
        check(name, np.isfinite(v).all(), "%s has %d non-finite values" % (k, (~np.isfinite(v)).sum()))
    n, c = S["porosity"], S["contacts"]
    check(name, ((n > 0.2) & (n < 0.6)).all(), "porosity %g..%g" % (n.min(), n.max()))
    check(name, (c >= 1).all(), "contacts min %g" % c.min())
    schi, sr, br = T["suction_chi"], S["degree_of_saturation"], S["bridges"]
    if name == "wet":
        check(name, (np.abs(schi[:, :, 3:]).max(axis=2) > 0).all(), "s chi has no shear part")
        spread = schi[:, :, :3].max(axis=2) - schi[:, :, :3].min(axis=2)
        check(name, (spread > 0).all(), "s chi diagonal isotropic")
        mean = schi[:, :, :3].mean(axis=2)
        bound = S["suction"] * sr * n
        check(name, (mean >= bound * (1 - 1e-9)).all(),
              "mean s chi below s S_r n: worst %g" % (mean / bound).min())
        check(name, ((sr > 0) & (sr < 1)).all(), "S_r %g..%g" % (sr.min(), sr.max()))
        check(name, (br >= 1).all(), "bridges min %g" % br.min())
        print("wet: %d steps x %d points, mean s chi %.4g..%.4g Pa, s S_r n %.4g..%.4g Pa, "
              "S_r %.3f..%.3f, bridges %d..%d, p_s %.4g..%.4g Pa"
              % (steps, points, mean.min(), mean.max(), bound.min(), bound.max(), sr.min(),
                 sr.max(), br.min(), br.max(), S["suction_stress"].min(), S["suction_stress"].max()))
    else:
        for k in ["suction_chi", "B", "M"]:
            check(name, (T[k] == 0).all(), "%s not 0 in a dry cell" % k)
        check(name, (sr == 0).all() and (br == 0).all(), "S_r or bridges not 0")
        print("adaptive dry: %d steps x %d points, porosity %.3f..%.3f, contacts %d..%d"
              % (steps, points, n.min(), n.max(), c.min(), c.max()))
sys.exit(fail)
PY
rc=$?
[ $rc -eq 0 ] && echo "ok   histories.h5 of a wet and an adaptive DEM run: every column defined"
exit $rc
