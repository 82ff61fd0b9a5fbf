#!/usr/bin/env python3
"""A wet cell from nothing: generate, wet, shear, compress, plot.

    PYTHONPATH=build/python python3 examples/python/wet_shear.py [--spheres 200]

1. generates a dry packing (200 spheres, D50 1 mm, D_max/D_min 2, 20 kPa) and saves it
   (out/python/wet_shear/packing.h5, readable by rve's Packing/Packing source = file);
2. makes it wet at 50 kPa suction (water, theta = 0, table bridges) and consolidates it
   to 20 kPa of total stress;
3. shears it: a mixed path, dv_x/dy imposed at the inertial number 1e-3 while the
   servo holds sigma_yy = sigma_zz = 20 kPa, to gamma = 0.1 (history.csv);
4. compresses a copy of the consolidated cell isotropically by 1 % volumetric strain,
   all three normal rates imposed (isotropic/history.csv);
5. writes the sheared cell every --particle-every rows for ParaView
   (out/python/wet_shear/particles/spheres.pvd, interactions.pvd, box.pvd; the .pvd
   time is the shear strain gamma; unsat_fe2.ParticleWriter, the files of rve's
   Output/Particle interval);
6. draws both with examples/plot/plot_rve.py (PNG files beside each history.csv) and
   prints the mobilised q/p, the decomposition and S_r.

About 20 s of CPU. Every number is computed by the C++ cell (docs/python.md).
"""
import argparse
import math
import os
import subprocess
import sys

import numpy as np

import unsat_fe2 as uf

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from cell_paths import consolidate, run_path, write_history  # noqa: E402


def report(name, history):
    last = history[-1]
    print(f"{name}: {len(history)} rows; end: q/p {last['q'] / last['p']:.3f}, "
          f"p {last['p'] / 1e3:.2f} kPa, contact p {np.trace(last['sigc']) / 3e3:.2f} kPa, "
          f"s chi p {np.trace(last['schi']) / 3:.1f} Pa, S_r {last['Sr']:.3g}, "
          f"{last['bridges']} bridges, identity residual {last['identity_residual']:.1e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--spheres", type=int, default=200)
    ap.add_argument("--suction", type=float, default=50e3, help="[Pa]")
    ap.add_argument("--pressure", type=float, default=20e3, help="[Pa]")
    ap.add_argument("--gamma", type=float, default=0.1, help="final shear strain [-]")
    ap.add_argument("--output", default="out/python/wet_shear")
    ap.add_argument("--table-cache", default="out/bridge_tables")
    ap.add_argument("--particle-every", type=int, default=10,
                    help="particle files every N rows of the shear (0: none)")
    args = ap.parse_args()
    os.makedirs(os.path.join(args.output, "isotropic"), exist_ok=True)

    contact = uf.Contact(youngs_modulus=1e8, stiffness_ratio=0.5, friction=0.5)
    packing, rep = uf.generate_packing(n_spheres=args.spheres, d50=1e-3, size_ratio=2,
                                       seed=7, pressure=args.pressure, contact=contact)
    uf.save_packing(packing, os.path.join(args.output, "packing.h5"))
    print(f"packing: {len(packing)} spheres, porosity {rep['porosity']:.3f}")

    cell = uf.WetCell(packing, uf.Bridges(suction=args.suction, table_cache=args.table_cache),
                      contact=contact)
    consolidate(cell, args.pressure)
    d = cell.decomposition()
    print(f"consolidated: {d['bridges']} bridges, S_r {d['Sr']:.3g}, s chi p "
          f"{np.trace(d['schi']) / 3:.1f} Pa")
    start = cell.copy()

    # simple shear: L_xy prescribed, sigma_yy and sigma_zz servoed, the rest 0
    rate = 1e-3 * math.sqrt(args.pressure / 2650.0) / cell.mean_diameter
    L = np.zeros((3, 3))
    L[0, 1] = rate
    held = np.zeros((3, 3), dtype=bool)
    held[1, 1] = held[2, 2] = True
    shear = uf.Control(velocity_gradient=L, stress_controlled=held,
                       target_stress=args.pressure * np.diag([0.0, 1.0, 1.0]),
                       max_strain_rate=10 * rate)
    written = []
    if args.particle_every > 0:
        particles = uf.ParticleWriter(os.path.join(args.output, "particles"))

        def on_row(k, c, row):
            if k % args.particle_every == 0:
                written.append(particles.write(c, time=0.0 - 2 * row["strain"][0, 1]))  # no -0
    history = run_path(cell, shear, lambda e: -2 * e[0, 1] / args.gamma,
                       args.gamma / (rate * cell.time_step), 100,
                       on_row=on_row if args.particle_every > 0 else None)
    if written:
        w = written[-1]
        print(f"particles: {len(written)} outputs in {args.output}/particles (spheres.pvd, "
              f"interactions.pvd, box.pvd); last: {w['spheres']} spheres, {w['contacts']} "
              f"contact lines, {w['bridges']} bridge lines")
    write_history(os.path.join(args.output, "history.csv"), history)
    report("simple shear", history)

    # isotropic compression of the consolidated copy: eps_v = 1 %
    iso = uf.Control.strain_rate(-rate * np.eye(3))
    history = run_path(start, iso, lambda e: np.trace(e) / 0.01, 0.01 / (3 * rate * start.time_step),
                       50)
    write_history(os.path.join(args.output, "isotropic", "history.csv"), history)
    report("isotropic", history)

    plot = os.path.join(HERE, "..", "plot", "plot_rve.py")
    for d in (args.output, os.path.join(args.output, "isotropic")):
        subprocess.run([sys.executable, plot, d], check=True)


if __name__ == "__main__":
    main()
