#!/usr/bin/env bash
# Hard case: a 3D FE² run with DEM cells (issue 19; never run before).
# examples/footing/footing_fe2.prm (dry cells, 10 kPa surcharge) with
# Macro/Dimension = 3 on the smallest mesh: 1 cell under the half footing,
# 1 beside it, 1 in depth, 1 in length (z in [0, 1] m, rollers on both z
# faces): 2 Q2 cells with 2x2x2 points, 16 DEM cells of 60 spheres (the
# cells run the full 3D strain, not plane strain); 2 ranks; two 2 mm
# settlement steps. The same run in 2D (plane-strain cells, 8 points) is the
# reference: a slab held by rollers on both z faces is in plane strain.
# Quantities, references and tolerances:
#  1. The 3D run completes both steps ("end of stage reached"); the
#     pressure is finite, positive and rising; every step leaves at most the
#     Newton noise tolerance (2e-2) out of balance.
#  2. The 3D pressure equals the 2D plane-strain pressure within 3 % at each
#     step (measured -0.5 %).
#  3. histories.h5 is 3D (dimension 3, 16 points), every value of its stress
#     tensors finite, every cell in compression (mean total stress > 0) with
#     a contact network (contacts > 0).
#  4. The stress of the cells is the footing's load: the virtual work of
#     v = (y - y_base) e_y (in the FE space; zero on the fixed base, normal
#     to the rollers) gives sum_q sigma_yy w_q = D (F + q A_free), with the
#     points' stresses of histories.h5, w_q = cell volume / 8 (box cells),
#     F = pressure x footing area, A_free the loaded surface beside it (D =
#     2.5 m, A_free = 4.5 m^2, q = 10 kPa), for 2D and 3D; within 3 % (the
#     out-of-balance left, <= 2e-2). Before the fix this forced (the footing
#     reaction taken as -f_int at its dofs, which credited the footing with
#     the surcharge on the edge node's share of the next face, 0.75 m^2),
#     the identity was off by -11 % and the pressure 15 kPa too high.
# Usage: fe2_dem_3d_footing.sh BIN_DIR SOURCE_DIR WORK_DIR
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1
run() { # DIR DIMENSION
  mpiexec -n 2 --oversubscribe "$bin/fe2" "$src/examples/footing/footing_fe2.prm" \
    --output "$1" --set "Macro/Dimension=$2" --set "Macro/Cells under footing=1" \
    --set "Macro/Cells beside footing=1" --set "Macro/Cells in depth=1" \
    --set "Macro/Cells in length=1" --set "Micro/Number of spheres=60" \
    --set "Loading/Maximum settlement=0.004" --set "Loading/Initial step=0.5" \
    --set "Loading/Maximum step=0.5" --set "Coupling/Calibration pressures=10e3, 20e3" \
    --set "Output/Histories=true" --set "Output/Write fields=false" > "$1.log" 2>&1 \
    || { echo "FAIL fe2 $1 (exit $?)"; tail -20 "$1.log"; exit 1; }
}
run d3 3
run d2 2
/usr/bin/python3 - <<'PY'
import collections, csv, json, math, sys
import h5py, numpy as np
ok = True
def check(cond, msg):
    global ok
    print(("ok   " if cond else "FAIL ") + msg)
    ok = ok and cond
W, D, B, L, q = 5.0, 2.5, 1.0, 1.0, 10e3
c3 = list(csv.DictReader(l for l in open("d3/curve.csv") if l[:1] != "#"))
c2 = list(csv.DictReader(l for l in open("d2/curve.csv") if l[:1] != "#"))
p3 = [float(r["pressure_Pa"]) for r in c3]
p2 = [float(r["pressure_Pa"]) for r in c2]
check("end of stage reached" in open("d3.log").read() and len(c3) == 2, "3D: both steps, end of stage reached")
check(all(math.isfinite(x) and x > 0 for x in p3) and p3[1] > p3[0], "3D: pressure finite, positive, rising: %s Pa" % p3)
worst = max(float(r["residual_ratio"]) for r in c3)
check(worst <= 2e-2, "3D: out of balance <= 2e-2 (largest %.3g)" % worst)
for k in range(min(len(p3), len(p2))):
    check(abs(p3[k] / p2[k] - 1) <= 0.03, "step %d: 3D %.0f Pa vs 2D plane strain %.0f Pa (%+.2f %%, within 3 %%)" % (k + 1, p3[k], p2[k], 100 * (p3[k] / p2[k] - 1)))
for d in ("d3", "d2"):
    h = h5py.File(d + "/histories.h5", "r")
    dim = int(h.attrs["dimension"])
    s = h["stress/total"][:]
    x = h["points/x"][:]
    if d == "d3":
        check(dim == 3 and int(h.attrs["n_points"]) == 16 and s.shape[1] == 16, "histories.h5: dimension %d, %d points" % (dim, s.shape[1]))
        check(bool(np.isfinite(s).all()) and bool(np.isfinite(h["stress/effective"][:]).all()), "histories.h5: stresses finite")
        check(bool((s[:, :, :3].mean(axis=2) > 0).all()), "every cell in compression (smallest mean stress %.0f Pa)" % s[:, :, :3].mean(axis=2).min())
        check(bool((h["state/contacts"][:] > 0).all()), "every cell has contacts (fewest %d)" % h["state/contacts"][:].min())
    cells = collections.defaultdict(list)
    for i, c in enumerate(map(tuple, h["points/cell_id"][:])):
        cells[c].append(i)
    w = np.zeros(len(x))
    for idx in cells.values():  # 2-point Gauss: the points at +-h / (2 sqrt 3) of the centre
        w[idx] = np.prod(np.ptp(x[idx], axis=0)[:dim] * math.sqrt(3.0)) / len(idx)
    l = L if dim == 3 else 1.0
    check(abs(w.sum() / (W * D * l) - 1) < 1e-9, "%s: the weights add up to the volume" % d)
    for k in range(s.shape[0]):
        lhs = float((s[k, :, 1] * w).sum())
        rhs = D * (h["steps/pressure"][k] * B / 2 * l + q * (W - B / 2) * l)
        check(abs(lhs / rhs - 1) <= 0.03, "%s step %d: sum sigma_yy w = %.0f, D (F + q A_free) = %.0f (%+.2f %%, within 3 %%)" % (d, k + 1, lhs, rhs, 100 * (lhs / rhs - 1)))
sys.exit(0 if ok else 1)
PY
