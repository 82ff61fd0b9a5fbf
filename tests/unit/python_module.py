"""Checks of the Python module unsat_fe2 (docs/python.md), run by python_module.sh.

    PYTHONPATH=build/python python3 tests/unit/python_module.py BIN_DIR SOURCE_DIR WORK_DIR

Each check names its reference and tolerance:
- __version__ = the project version of CMakeLists.txt, git_describe = what
  `rve --version` prints (same build);
- bridge(): equals `rve bridge` to the 12 digits it prints (same solver, the
  binding converts the angles); equal spheres at contact, theta = 0, s R/gamma = 1e5:
  F/(2 pi gamma R) in [0.99, 1] (the limit 1 is approached slowly, about 0.998 here:
  docs/physics.md §2); beyond the rupture gap no bridge and zero force;
- packings: the generator reaches its pressure within its 1 % tolerance; save/load
  gives the same arrays bit for bit; a negative radius is a ValueError;
- a dry cell: sigc = sigtot = sigeff and zero capillary terms; a prescribed simple
  shear L_xy = r for n steps gives eps_xy = -r n dt / 2 (strain = -integral sym(L) dt)
  to 1e-12 relative;
- a wet cell (theta = 0): sigtot = sigc + sigcap to 1e-12 relative (Love-Weber sums per
  effect); the identity residual |sigcap + s chi + B + M + clamp| / |sigcap| below
  1e-3 (the table's accuracy; docs/physics.md §3); tr B = 0 to 1e-9 of tr(s chi)
  (theta = 0); S_r > 0; bridge counts add up;
- a DEM point: prepare_cell reaches 20 kPa within its 1 % tolerance; trial(0) returns the
  committed stress exactly (no increment, nothing done); a 1e-4 axial compression
  raises sigma_yy (compression positive) by less than the affine tangent's C_yyyy
  1e-4 (the affine tangent is an upper bound, docs/coupling.md); revert + the same
  trial gives the same stress bit for bit (the committed cell is restored);
  commit makes it the committed stress; the tangent has the minor symmetries.
"""
import math
import os
import re
import subprocess
import sys

import numpy as np

import unsat_fe2 as uf

BIN, SRC, WORK = sys.argv[1:4]
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def rel(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.linalg.norm(a - b) / max(np.linalg.norm(b), 1e-300))


# ---- version
project = re.search(r"project\(unsat_fe2 VERSION ([0-9.]+)",
                    open(os.path.join(SRC, "CMakeLists.txt")).read()).group(1)
check(uf.__version__ == project, f"__version__ {uf.__version__} = CMakeLists {project}")
rve_version = subprocess.run([os.path.join(BIN, "rve"), "--version"], capture_output=True,
                             text=True).stdout.strip()
check(rve_version == f"rve {uf.__version__} (git {uf.git_describe})",
      f"rve --version '{rve_version}' names the module's git describe {uf.git_describe}")

# ---- one bridge
args = dict(r1=1e-3, r2=1.5e-3, gap=1e-5, suction=2e3, gamma=0.0728, theta=20.0)
b = uf.bridge(**args, model="exact")
cli = subprocess.run([os.path.join(BIN, "rve"), "bridge", "--r1", "1e-3", "--r2", "1.5e-3",
                      "--gap", "1e-5", "--suction", "2e3", "--gamma", "0.0728",
                      "--theta", "20"], capture_output=True, text=True, check=True)
names, values = [line.split(",") for line in cli.stdout.split()]
cli = dict(zip(names, map(float, values)))
for k, ours in (("force", b["force"]), ("volume", b["volume"]), ("delta1", b["delta1_deg"]),
                ("delta2", b["delta2_deg"]), ("rupture_gap", b["rupture_gap"])):
    check(abs(ours - cli[k]) <= 1e-11 * abs(cli[k]), f"bridge {k} {ours:.12g} = rve bridge {cli[k]:.12g}")
R, gamma = 1e-4, 0.0728
limit = uf.bridge(R, R, 0.0, 1e5 * gamma / R, gamma=gamma)["force"] / (2 * math.pi * gamma * R)
check(0.99 <= limit <= 1.0, f"F/(2 pi gamma R) at s R/gamma = 1e5: {limit:.5f} in [0.99, 1]")
broken = uf.bridge(**{**args, "gap": 1.01 * b["rupture_gap"]})
check(not broken["exists"] and broken["force"] == 0.0, "no bridge beyond the rupture gap")

# ---- packings
contact = uf.Contact(youngs_modulus=1e8, stiffness_ratio=0.5, friction=0.5)
packing, report = uf.generate_packing(n_spheres=80, d50=1e-3, size_ratio=2, seed=3,
                                      pressure=20e3, contact=contact)
check(abs(report["pressure"] - 20e3) <= 0.01 * 20e3,
      f"generated at {report['pressure']:.1f} Pa (20 kPa within 1 %)")
check(len(packing) == 80 and packing.position.shape == (80, 3), "80 spheres, (80, 3) positions")
f = os.path.join(WORK, "packing.h5")
uf.save_packing(packing, f)
again = uf.load_packing(f)
check(np.array_equal(again.position, packing.position) and
      np.array_equal(again.radius, packing.radius) and np.array_equal(again.h, packing.h),
      "save_packing / load_packing: the same arrays bit for bit")
try:
    uf.Packing(packing.h, packing.position, -packing.radius)
    check(False, "a negative radius raises ValueError")
except ValueError as e:
    check("radius" in str(e), f"a negative radius raises ValueError ({e})")

# ---- a dry cell, simple shear by a prescribed L_xy
dry = uf.DryCell(packing, contact=contact)
dry.measure_step()
d = dry.decomposition()
check(np.array_equal(d["sigc"], d["sigtot"]) and not d["schi"].any() and d["bridges"] == 0,
      "dry decomposition: sigc = sigtot, no capillary terms")
L = np.zeros((3, 3))
L[0, 1] = 0.5  # [1/s]
dry.set_control(uf.Control.strain_rate(L))
e0, n = dry.measure()["strain"], 400
dry.step(n)
exy = dry.measure()["strain"][0, 1] - e0[0, 1]
expected = -0.5 * L[0, 1] * n * dry.time_step
check(abs(exy - expected) <= 1e-12 * abs(expected), f"simple shear eps_xy {exy:.6e} = {expected:.6e}")

# ---- a wet cell
wet = uf.WetCell(packing, uf.Bridges(suction=20e3, table_cache=os.path.join(WORK, "tables")),
                 contact=contact)
wet.set_control(uf.Control.isotropic(20e3, 1e-4 / wet.time_step))
wet.step(200)
d = wet.decomposition()
check(rel(d["sigc"] + d["sigcap"], d["sigtot"]) < 1e-12, "sigtot = sigc + sigcap")
residual = rel(-(d["schi"] + d["B"] + d["M"] + d["clamp"]), d["sigcap"])
check(residual < 1e-3 and abs(residual - d["identity_residual"]) < 1e-6,
      f"identity residual {residual:.2e} < 1e-3 (reported {d['identity_residual']:.2e})")
check(abs(np.trace(d["B"])) <= 1e-9 * np.trace(d["schi"]), "tr B = 0 at theta = 0")
check(d["Sr"] > 0 and d["bridges"] == d["contact_bridges"] + d["distant_bridges"] > 0,
      f"S_r {d['Sr']:.3g} > 0, {d['bridges']} bridges")

# ---- a DEM material point
control = uf.PointControl()
cell = uf.DryCell(packing, contact=contact)
prep = uf.prepare_cell(cell, 20e3 * np.eye(3), control)
check(prep["converged"] and prep["error"] < control.stress_tolerance,
      f"prepared to 20 kPa (error {prep['error']:.2e})")
point = uf.DryPoint(cell, control)
s0 = point.committed_stress
r0 = point.trial(np.zeros((3, 3)))
check(np.array_equal(r0["stress"], s0), "trial(0) returns the committed stress")
eps = np.zeros((3, 3))
eps[1, 1] = 1e-4
r1 = point.trial(eps)
ds = r1["stress"][1, 1] - s0[1, 1]
c = point.tangent("micromechanical")
check(0 < ds < c[1, 1, 1, 1] * 1e-4,
      f"compression raises sigma_yy by {ds:.1f} Pa < affine {c[1, 1, 1, 1] * 1e-4:.1f} Pa")
point.revert()
check(np.array_equal(point.committed_stress, s0), "revert keeps the committed stress")
r2 = point.trial(eps)
check(np.array_equal(r2["stress"], r1["stress"]), "the same trial after revert: bit for bit")
point.commit()
check(np.array_equal(point.committed_stress, r1["stress"]), "commit keeps the trial stress")
t = r1["tangent"]
check(np.array_equal(t, t.transpose(1, 0, 2, 3)) and np.array_equal(t, t.transpose(0, 1, 3, 2)),
      "tangent minor symmetries")

print(f"{len(failures)} failures")
sys.exit(1 if failures else 0)
