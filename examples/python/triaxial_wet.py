#!/usr/bin/env python3
"""examples/rve/triaxial_wet.prm, step by step from Python.

    PYTHONPATH=build/python python3 examples/python/triaxial_wet.py
    PYTHONPATH=build/python python3 examples/python/triaxial_wet.py \
        --reference out/rve/triaxial_wet/summary.json      # after build/bin/rve on the .prm

What it does, with the module unsat_fe2 (docs/python.md) and nothing else:
1. generates the packing of the .prm (300 spheres, D50 1 mm, D_max/D_min 3, seed 1,
   dry, 10 kPa);
2. builds a wet cell at 100 kPa suction (water, theta = 0, table bridges);
3. consolidates it with the isotropic servo to 10 kPa of total stress, in blocks of
   100 steps until every normal stress is within 1 % and the unbalanced force ratio
   below 1 %, as rve does;
4. runs the drained triaxial path: sigma_xx = sigma_zz = 10 kPa held, eps_yy imposed
   at the rate of the inertial number 1e-3 to 10 %, one row every 1/200 of the path;
5. writes history.csv (rve's column names, a subset; examples/plot/plot_rve.py plots
   it) and prints the peak, the residual state and the stress decomposition.

With --reference SUMMARY.json (rve's summary.json of the same .prm) it compares the
peak and residual states, the degrees of saturation and the largest identity residual
with rve's: the two runs do the same arithmetic in the same order, so they must agree
to the 10 significant digits that summary.json prints (relative 1e-9); exit 1 if not.
Expect (measured Dec 19, 2026): peak q/p 0.8105 at eps_yy = 6.8 %, residual q/p 0.647,
S_r 5.8e-6 -> 8.0e-6, identity residual below 1.1e-6; about 5 s of CPU.
Before the run the script checks that the .prm still holds the values it uses.
"""
import argparse
import json
import math
import os
import sys
import time

import numpy as np

import unsat_fe2 as uf

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from cell_paths import consolidate, provenance, run_path, summarise, write_history  # noqa: E402
PRM = os.path.join(HERE, "..", "rve", "triaxial_wet.prm")

# The entries of triaxial_wet.prm this script reproduces (checked against the file).
SETTINGS = {
    "Packing/Packing source": "generate",
    "Packing/Number of spheres": "300",
    "Packing/Seed": "1",
    "Packing/D50": "1e-3",
    "Packing/Size ratio": "3",
    "Packing/Packing pressure": "10e3",
    "Material/Density": "2650",
    "Material/Young modulus": "1e8",
    "Material/Stiffness ratio": "0.5",
    "Material/Inter-particle friction angle": "26.565",
    "Material/Damping": "0.2",
    "Loading/Path": "triaxial",
    "Loading/Confining pressure": "10e3",
    "Loading/Inertial number": "1e-3",
    "Loading/Target strain": "0.1",
    "Control/Servo stress": "total",
    "Capillary bridges/Enabled": "true",
    "Capillary bridges/Suction": "100e3",
    "Capillary bridges/Surface tension": "0.0728",
    "Capillary bridges/Contact angle": "0",
    "Capillary bridges/Model": "table",
    "Output/History rows": "200",
}
# rve default of the servo gain, which the .prm leaves out (rve --help)
GAIN = 0.05


def read_prm(path):
    """{"Sub/Entry": "value"} of the `set` lines of a .prm file."""
    entries, sub = {}, []
    with open(path) as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if line.startswith("subsection "):
                sub.append(line[len("subsection "):].strip())
            elif line == "end":
                sub.pop()
            elif line.startswith("set "):
                key, value = line[4:].split("=", 1)
                entries["/".join(sub + [key.strip()])] = value.strip()
    return entries


def check_prm(path):
    prm = read_prm(path)
    bad = [f"{k}: script {v!r}, file {prm.get(k)!r}" for k, v in SETTINGS.items()
           if prm.get(k) != v]
    if bad:
        sys.exit(f"{path} changed; update SETTINGS in {__file__}:\n  " + "\n  ".join(bad))


def value(key):
    return float(SETTINGS[key])


def triaxial(cell, confining, inertial, target, rows):
    """rve's drained triaxial path: sigma_xx = sigma_zz held, eps_yy imposed."""
    density = value("Material/Density")
    rate = inertial * math.sqrt(confining / density) / cell.mean_diameter
    L = np.zeros((3, 3))
    L[1, 1] = -rate  # compression along y
    held = np.zeros((3, 3), dtype=bool)
    held[0, 0] = held[2, 2] = True
    control = uf.Control(velocity_gradient=L, stress_controlled=held,
                         target_stress=np.diag([confining, 0.0, confining]),
                         max_strain_rate=10 * rate, gain=GAIN,
                         servo_stress=SETTINGS["Control/Servo stress"])
    history = run_path(cell, control, lambda e: e[1, 1] / target,
                       target / (rate * cell.time_step), rows)
    return rate, history


def compare(ours, reference_file):
    with open(reference_file) as f:
        ref = json.load(f)
    ref_values = dict(ref)
    ref_values.update(ref["capillary"])
    ref_values["strain_at_peak_yy"] = ref["strain_at_peak"][1]
    failures = 0
    print(f"\ncompared with {reference_file} (relative tolerance 1e-9: summary.json "
          "prints 10 digits)")
    for k, v in ours.items():
        r = ref_values[k]
        ok = abs(v - r) <= 1e-9 * max(abs(r), 1e-300)
        failures += not ok
        print(f"  {k:24s} python {v:.10g}  rve {r:.10g}  {'ok' if ok else 'DIFFERENT'}")
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--output", default="out/python/triaxial_wet",
                    help="directory of history.csv and summary.json")
    ap.add_argument("--reference", help="rve's summary.json of triaxial_wet.prm")
    ap.add_argument("--table-cache", default="out/bridge_tables",
                    help="bridge table cache (the .prm's Table cache directory)")
    args = ap.parse_args()
    check_prm(PRM)
    t_start, cpu_start, start_utc = time.time(), time.process_time(), time.gmtime()

    # 1. the packing, generated dry as rve's Packing/Packing source = generate
    contact = uf.Contact(youngs_modulus=value("Material/Young modulus"),
                         stiffness_ratio=value("Material/Stiffness ratio"),
                         friction=math.tan(value("Material/Inter-particle friction angle") * math.pi / 180))
    packing, report = uf.generate_packing(
        n_spheres=int(SETTINGS["Packing/Number of spheres"]), d50=value("Packing/D50"),
        size_ratio=value("Packing/Size ratio"), seed=int(SETTINGS["Packing/Seed"]),
        pressure=value("Packing/Packing pressure"), contact=contact,
        damping=value("Material/Damping"), density=value("Material/Density"))
    print(f"packing: {len(packing)} spheres, porosity {report['porosity']:.4f}, "
          f"{report['steps']} steps")

    # 2. the wet cell
    bridges = uf.Bridges(suction=value("Capillary bridges/Suction"),
                         surface_tension=value("Capillary bridges/Surface tension"),
                         contact_angle=value("Capillary bridges/Contact angle"),
                         model=SETTINGS["Capillary bridges/Model"],
                         table_cache=args.table_cache)
    cell = uf.WetCell(packing, bridges, contact=contact, damping=value("Material/Damping"),
                      density=value("Material/Density"))

    # 3. consolidation, 4. the triaxial path
    confining = value("Loading/Confining pressure")
    steps = consolidate(cell, confining, servo_stress=SETTINGS["Control/Servo stress"],
                        gain=GAIN)
    print(f"consolidated to {confining:g} Pa in {steps} steps")
    rate, history = triaxial(cell, confining, value("Loading/Inertial number"),
                             value("Loading/Target strain"),
                             int(SETTINGS["Output/History rows"]))
    summary = summarise(history)

    # 5. results
    os.makedirs(args.output, exist_ok=True)
    write_history(os.path.join(args.output, "history.csv"), history)
    with open(os.path.join(args.output, "summary.json"), "w") as f:
        json.dump({**summary, "strain_rate": rate, "rows": len(history),
                   "wall_time": time.time() - t_start,
                   "cpu_time": time.process_time() - cpu_start,
                   "provenance": provenance(start_utc, t_start)}, f, indent=2)
    first, last = history[0], history[-1]
    print(f"triaxial: {len(history)} rows, strain rate {rate:.4g} 1/s")
    print(f"  peak q/p {summary['q_over_p_at_peak']:.4f} at eps_yy "
          f"{summary['strain_at_peak_yy']:.4f}, residual q/p "
          f"{summary['residual_q_over_p']:.4f}")
    for name, r in (("start", first), ("end", last)):
        print(f"  {name}: sigc_p {np.trace(r['sigc']) / 3:.1f} Pa, schi_p "
              f"{np.trace(r['schi']) / 3:.2f} Pa, B_p {np.trace(r['B']) / 3:.2g} Pa, "
              f"M_p {np.trace(r['M']) / 3:.3g} Pa, sigtot_p {np.trace(r['sigtot']) / 3:.1f}"
              f" Pa, S_r {r['Sr']:.3g}, {r['bridges']} bridges "
              f"({r['distant_bridges']} distant), identity residual "
              f"{r['identity_residual']:.2g}")
    print(f"  wrote {args.output}/history.csv, summary.json "
          f"({time.process_time() - cpu_start:.1f} s CPU)")
    if args.reference:
        failures = compare(summary, args.reference)
        if failures:
            sys.exit(f"{failures} values differ from rve's")


if __name__ == "__main__":
    main()
