"""Loading paths of a periodic cell written with unsat_fe2 (docs/python.md).

The protocol of `rve` (coupling/rve/rve_run.cc) in a few Python lines, for the
example scripts beside this file: consolidation by the isotropic servo, then a
strain-controlled path whose rows hold the measure and the stress decomposition.
Everything numeric happens in the module; this file only orders the calls.
"""
import csv
import math
import os
import resource
import shlex
import socket
import sys
import time

import numpy as np

import unsat_fe2 as uf


def consolidate(cell, p, servo_stress="total", gain=0.05, tolerance=0.01, block=100):
    """Servo the three normal stresses to p [Pa] in blocks of `block` steps until
    each is within `tolerance` p and the unbalanced force ratio below `tolerance`
    (rve's Consolidation tolerance); returns the steps."""
    control = uf.Control.isotropic(p, 1e-4 / cell.time_step)
    control.gain = gain
    control.servo_stress = servo_stress
    cell.set_control(control)
    cell.measure_step()
    steps = 0
    while True:
        cell.step(block)
        steps += block
        m = cell.measure()
        err = max(abs(m["stress"][k, k] - p) for k in range(3))
        if err < tolerance * p and m["unbalanced"] < tolerance and m["contacts"] > 0:
            return steps


def run_path(cell, control, progress, steps_to_target, rows, on_row=None):
    """Run `control` until progress(strain since the start) >= 1, one row about
    every steps_to_target / rows steps (never past the target by more than one
    step), as rve's loading path. Each row: cell.measure() and
    cell.decomposition(), with step, time and strain counted from the start.
    on_row(k, cell, row), when given, is called with each row k as it is made
    (e.g. to write particle files: unsat_fe2.ParticleWriter)."""
    cell.set_control(control)
    every = max(1, int(steps_to_target / rows))
    cell.measure_step()
    m0 = cell.measure()
    e0, t0, n0 = m0["strain"], m0["time"], m0["step"]
    history = []
    while True:
        m, d = cell.measure(), cell.decomposition()
        row = {**m, **d}
        row.update(step=m["step"] - n0, time=m["time"] - t0, strain=m["strain"] - e0)
        history.append(row)
        if on_row is not None:
            on_row(len(history) - 1, cell, row)
        f = progress(row["strain"])
        if f >= 1.0:
            return history
        n = every
        remaining = (1.0 - f) * steps_to_target
        if remaining < every:
            n = max(1, int(math.ceil(remaining)))
        cell.step(n)


def summarise(history):
    """Peak (the row of largest q) and residual state (the mean of the last tenth
    of the rows), as rve's summary.json."""
    peak = history[0]
    for r in history:
        if r["q"] > peak["q"]:
            peak = r
    tail = history[len(history) - max(1, len(history) // 10):]
    mean = {k: 0.0 for k in ("p", "q", "porosity", "coordination")}
    for r in tail:
        for k in mean:
            mean[k] += r[k] / len(tail)
    return {
        "peak_q": peak["q"],
        "p_at_peak": peak["p"],
        "q_over_p_at_peak": peak["q"] / peak["p"],
        "residual_q": mean["q"],
        "residual_p": mean["p"],
        "residual_q_over_p": mean["q"] / mean["p"],
        "residual_porosity": mean["porosity"],
        "residual_coordination": mean["coordination"],
        "initial_saturation": history[0]["Sr"],
        "final_saturation": history[-1]["Sr"],
        "max_identity_residual": max(r["identity_residual"] for r in history),
        "strain_at_peak_yy": peak["strain"][1, 1],
    }


TENSORS = ["sigc", "sigcap", "schi", "B", "M", "clamp", "sigtot", "sigeff"]
SCALARS = ["Sr", "liquid_fraction", "bridges", "contact_bridges", "distant_bridges",
           "overlapping_menisci", "suction", "identity_residual"]
COMPONENTS = [("xx", 0, 0), ("yy", 1, 1), ("zz", 2, 2), ("xy", 0, 1), ("xz", 0, 2),
              ("yz", 1, 2)]


def write_history(path, history):
    """The rows with rve's history.csv columns (docs/rve.md; a dry cell writes
    the capillary columns as zeros). Compression positive, SI."""
    header = ["step", "time"]
    header += [f"eps_{a}{b}" for a in "xyz" for b in "xyz"]
    header += [f"sig_{a}{b}" for a in "xyz" for b in "xyz"]
    header += ["p", "q", "lode_deg", "porosity", "coordination", "unbalanced",
               "kinetic_energy", "inertial_number"]
    header += [f"{t}_{c}" for t in TENSORS for c in [n for n, _, _ in COMPONENTS] + ["p", "dyx"]]
    header += SCALARS
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        # the units line of every CSV of the programs (coupling/io/csv_units.h)
        f.write(uf.csv_units_line(",".join(header)).rstrip("\n") + w.dialect.lineterminator)
        for r in history:
            row = [r["step"], r["time"]]
            row += list(r["strain"].reshape(9)) + list(r["stress"].reshape(9))
            row += [r[k] for k in ("p", "q", "lode_deg", "porosity", "coordination",
                                   "unbalanced", "kinetic_energy", "inertial_number")]
            for t in TENSORS:
                s = r[t]
                row += [s[i, j] for _, i, j in COMPONENTS] + [np.trace(s) / 3, s[1, 1] - s[0, 0]]
            row += [r[k] for k in SCALARS]
            w.writerow([f"{v:.10g}" if isinstance(v, float) else v for v in row])


def provenance(start_utc, wall_start):
    """summary.json "provenance" of this script, with the keys rve and fe2 write
    (docs/rve.md): version and git_describe of the module, the command line
    (shell-quoted), working directory, start (UTC, ISO 8601), host, ranks (1),
    wall and CPU time (user + system of this process) [s]. start_utc: the
    time.gmtime() of the start, wall_start: time.time() then."""
    ru = resource.getrusage(resource.RUSAGE_SELF)
    return {"version": uf.__version__, "git_describe": uf.git_describe,
            "command_line": shlex.join([sys.executable] + sys.argv),
            "working_directory": os.getcwd(),
            "start_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", start_utc),
            "host": socket.gethostname(), "mpi_ranks": 1,
            "wall_time_s": time.time() - wall_start,
            "cpu_time_s": ru.ru_utime + ru.ru_stime}
