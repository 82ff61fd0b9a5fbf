#!/usr/bin/env python3
"""PNG figures of fe2 runs (docs/fe2.md "Outputs").

    python3 examples/plot/plot_fe2.py out/footing_fe2/curve.csv
    python3 examples/plot/plot_fe2.py out/footing_fe2 out/footing_continuum --output figs
    python3 examples/plot/plot_fe2.py out/slope_fe2        # DIR/curve.csv

Any curve.csv of `fe2`; several runs are drawn on the same axes, labelled by their
directory. Writes into --output (default: the directory of the first run):

  fe2_load_settlement.png  footing runs: mean footing pressure [kPa] against the
                           settlement [mm] (the footing stage), with the analytic
                           reference of each run's summary.json when it has one
                           (`analytic`, `analytic_name`: Prandtl-Reissner q N_q ...)
  fe2_gravity.png          gravity-increase runs: the largest displacement
                           component [m, log axis] against the gravity factor, the
                           limit of summary.json marked (v) and its analytic
                           reference (`analytic`: the log-spiral bound) dashed
  fe2_strength_reduction.png  strength-reduction runs: each trial factor, stable or not
  fe2_wetting.png          suction-change runs: the largest displacement since the
                           suction stage began [mm] against the suction at y = 0
                           [kPa] (falling to the right), the failure suction and,
                           for a vertical cut, the bound s_c of summary.json

Needs python3-matplotlib and python3-numpy.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_curve(path):
    """curve.csv as {column: list}; numbers as float, other cells as text."""
    with open(path, newline="") as f:  # the "# units:" line is a comment
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    if not rows:
        sys.exit(f"{path}: no rows")

    def value(x):
        try:
            return float(x)
        except ValueError:
            return x
    return {k: [value(r[k]) for r in rows] for k in rows[0]}


def read_summary(directory):
    """summary.json beside the curve, or {} (fe2 may write NaN: Python reads it)."""
    try:
        with open(os.path.join(directory, "summary.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def footing(ax, runs):
    drawn = False
    for label, c, summary in runs:
        if "settlement_m" not in c:
            continue
        rows = [k for k, s in enumerate(c["stage"]) if s == "footing"]
        if not rows:
            continue
        s = [1e3 * c["settlement_m"][k] for k in rows]
        p = [c["pressure_Pa"][k] / 1e3 for k in rows]
        line, = ax.plot([0.0] + s, [p[0] if s[0] == 0 else 0.0] + p, marker=".", label=label)
        ref = summary.get("analytic")
        if isinstance(ref, (int, float)) and ref > 0 and math.isfinite(ref):
            name = (summary.get("analytic_name") or "analytic").split(" (")[0]
            ax.axhline(ref / 1e3, ls="--", color=line.get_color(),
                       label=f"{name} {ref / 1e3:.1f} kPa" + (f" ({label})" if label else ""))
        peak = summary.get("limit_pressure_Pa")
        if summary.get("limit_detected") and isinstance(peak, (int, float)):
            ax.plot([s[p.index(max(p))]], [peak / 1e3], "v", color=line.get_color(),
                    label=f"limit {peak / 1e3:.1f} kPa" + (f" ({label})" if label else ""))
        drawn = True
    ax.set_xlabel("settlement [mm]")
    ax.set_ylabel("mean footing pressure [kPa]")
    ax.set_title("load-settlement")
    return drawn


def gravity(ax, runs):
    """Largest displacement against the gravity factor (log axis: a collapse runs
    away by orders of magnitude), the limit of summary.json marked, and its
    analytic reference as a vertical line."""
    drawn = False
    for label, c, summary in runs:
        if "gravity_factor" not in c:
            continue
        rows = [k for k, s in enumerate(c["stage"]) if s == "gravity"]
        if not rows:
            continue
        g = [c["gravity_factor"][k] for k in rows]
        u = [c["max_displacement_m"][k] for k in rows]
        tag = f" ({label})" if label else ""
        line, = ax.semilogy(g, u, marker=".", label=(label or "largest |u_i|"))
        lim = summary.get("limit_gravity_factor")
        if summary.get("limit_detected") and isinstance(lim, (int, float)) and lim in g:
            ax.plot([lim], [u[g.index(lim)]], "v", ms=9, color=line.get_color(),
                    label=f"{summary.get('limit_kind', 'limit')} {lim:.3g}" + tag)
        ref = summary.get("analytic")
        if isinstance(ref, (int, float)) and ref > 0 and math.isfinite(ref):
            ax.axvline(ref, ls="--", color=line.get_color(),
                       label=f"log-spiral bound {ref:.3g}" + tag)
        drawn = True
    ax.set_xlabel("gravity factor [-]")
    ax.set_ylabel("largest displacement component [m]")
    ax.set_title("gravity increase")
    return drawn


def strength_reduction(ax, runs):
    drawn = False
    for label, c, _ in runs:
        if "strength_reduction_factor" not in c:
            continue
        f, ok = c["strength_reduction_factor"], c["stable"]
        ax.plot(c["trial"], f, "-", color="0.7")
        ax.plot([t for t, s in zip(c["trial"], ok) if s == 1],
                [x for x, s in zip(f, ok) if s == 1], "o", label=(label or "") + " stable")
        ax.plot([t for t, s in zip(c["trial"], ok) if s != 1],
                [x for x, s in zip(f, ok) if s != 1], "x", label=(label or "") + " unstable")
        drawn = True
    ax.set_xlabel("trial")
    ax.set_ylabel("strength reduction factor F [-]")
    ax.set_title("strength reduction")
    return drawn


def wetting(ax, runs):
    drawn = False
    for label, c, summary in runs:
        if "suction_Pa" not in c or "stage_displacement_m" not in c:
            continue
        rows = [k for k, s in enumerate(c["stage"]) if s == "suction"]
        if not rows:
            continue
        s = [c["suction_Pa"][k] / 1e3 for k in rows]
        u = [1e3 * c["stage_displacement_m"][k] for k in rows]
        line, = ax.plot(s, u, marker=".", ms=3, label=label or "suction stage")
        block = summary.get("suction_change", {})
        sf = block.get("failure_suction_Pa")
        if summary.get("limit_detected") and isinstance(sf, (int, float)):
            ax.axvline(sf / 1e3, ls=":", color=line.get_color(),
                       label=f"failure {sf / 1e3:.1f} kPa" + (f" ({label})" if label else ""))
        ref = summary.get("analytic")
        if isinstance(ref, (int, float)) and ref > 0 and math.isfinite(ref):
            ax.axvline(ref / 1e3, ls="--", color="0.4",
                       label=f"vertical-cut bound s_c {ref / 1e3:.1f} kPa")
        drawn = True
    ax.invert_xaxis()  # wetting: the suction falls
    ax.set_yscale("log")
    ax.set_xlabel("suction at y = 0 [kPa]")
    ax.set_ylabel("largest displacement since the suction stage began [mm]")
    ax.set_title("wetting")
    return drawn


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("curves", nargs="+", help="curve.csv files or run directories")
    ap.add_argument("--output", help="directory of the PNGs (default: the first run's)")
    ap.add_argument("--dpi", type=int, default=100)
    args = ap.parse_args()
    paths = [os.path.join(p, "curve.csv") if os.path.isdir(p) else p for p in args.curves]
    runs = []
    for p in paths:
        d = os.path.dirname(os.path.abspath(p))
        runs.append((os.path.basename(d) if len(paths) > 1 else None, read_curve(p),
                     read_summary(d)))
    out = args.output or os.path.dirname(os.path.abspath(paths[0]))
    os.makedirs(out, exist_ok=True)
    written = []
    for name, draw in (("fe2_load_settlement.png", footing), ("fe2_gravity.png", gravity),
                       ("fe2_strength_reduction.png", strength_reduction),
                       ("fe2_wetting.png", wetting)):
        many = len(runs) > 1  # several runs: the legend beside the axes
        fig, ax = plt.subplots(figsize=(10, 4.5) if many else (6, 4.5))
        if draw(ax, runs):
            if many:
                ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1))
            else:
                ax.legend(fontsize="small")
            ax.grid(alpha=0.3)
            fig.tight_layout()
            fig.savefig(os.path.join(out, name), dpi=args.dpi)
            written.append(name)
        plt.close(fig)
    if not written:
        sys.exit("plot_fe2: no footing, gravity, strength-reduction or suction rows in "
                 + ", ".join(paths))
    print(f"plot_fe2: wrote {', '.join(written)} in {out}")


if __name__ == "__main__":
    main()
