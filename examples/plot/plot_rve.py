#!/usr/bin/env python3
"""PNG figures of rve histories (docs/rve.md "Output files").

    python3 examples/plot/plot_rve.py out/rve/triaxial_wet/history.csv
    python3 examples/plot/plot_rve.py out/rve/calibration_dry/history_*.csv --output figs
    python3 examples/plot/plot_rve.py DIR          # DIR/history.csv

Any history.csv of `rve` (periodic or wall box, dry or wet, any path) or of
examples/python/triaxial_wet.py. Several files are drawn on the same axes, labelled by
their directory and name (a calibration's history_1.csv, history_2.csv, ...).
Writes into --output (default: the directory of the first file):

  rve_stress_path.png    q against p [kPa]; wet: also against the contact p of sigma_c
  rve_q_over_p.png       q/p against the path's strain
  rve_volumetric.png     volumetric strain eps_v = tr(eps) against the path's strain
  rve_decomposition.png  wet only: S_r, and the means p [kPa] of sigma_c, s chi, B, M
                         and the total stress against the path's strain
  rve_overview.png       the four panels in one figure

The path's strain is eps_yy (triaxial, plane strain), gamma = -2 eps_xy (simple shear)
or eps_v (isotropic), chosen as the one that grew most; --strain overrides. All
stresses and strains compression positive, as in the files. Needs python3-matplotlib
and python3-numpy.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STRAINS = {
    "axial": (r"axial strain $\varepsilon_{yy}$ [%]", lambda c: c["eps_yy"]),
    "shear": (r"shear strain $\gamma = -2\varepsilon_{xy}$ [%]", lambda c: -2 * c["eps_xy"]),
    "volumetric": (r"volumetric strain $\varepsilon_v$ [%]",
                   lambda c: c["eps_xx"] + c["eps_yy"] + c["eps_zz"]),
}


def read_history(path):
    """Columns of a history.csv as float arrays; exits naming a missing column."""
    with open(path, newline="") as f:  # the "# units:" line is a comment
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    if len(rows) < 2:
        sys.exit(f"{path}: no rows")
    header = rows[0]
    for need in ("p", "q", "eps_xx", "eps_yy", "eps_zz", "eps_xy"):
        if need not in header:
            sys.exit(f"{path}: column {need} missing (not an rve history.csv?)")
    try:
        data = np.array(rows[1:], dtype=float)
    except ValueError as e:
        sys.exit(f"{path}: {e}")
    return {name: data[:, k] for k, name in enumerate(header)}


def path_strain(cols, choice):
    if choice != "auto":
        return choice
    growth = {k: abs(f(cols)[-1] - f(cols)[0]) for k, (_, f) in STRAINS.items()}
    if growth["shear"] > 0.5 * max(growth.values()):
        return "shear"
    return "axial" if growth["axial"] >= growth["volumetric"] / 2 else "volumetric"


def label_of(path, paths):
    if len(paths) == 1:
        return None
    d, name = os.path.split(os.path.abspath(path))
    return f"{os.path.basename(d)}/{name}"


def draw_stress_path(ax, runs):
    for label, c in runs:
        line, = ax.plot(c["p"] / 1e3, c["q"] / 1e3, label=label or "total stress")
        if "sigc_p" in c:
            ax.plot(c["sigc_p"] / 1e3, c["q"] / 1e3, "--", color=line.get_color(),
                    label=(label + ", " if label else "") + r"contact stress $\sigma_c$ (p)")
    ax.set_xlabel("p [kPa]")
    ax.set_ylabel("q [kPa]")
    ax.set_title("stress path")
    if any("sigc_p" in c for _, c in runs):
        ax.legend(fontsize="small")


def draw_against_strain(ax, runs, strain, y, ylabel, title):
    xlabel, f = STRAINS[strain]
    for label, c in runs:
        ax.plot(100 * f(c), y(c), label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)


def draw_decomposition(ax, runs, strain):
    xlabel, f = STRAINS[strain]
    wet = [(label, c) for label, c in runs if "sigc_p" in c]
    if not wet:
        ax.text(0.5, 0.5, "dry cell: no capillary terms", ha="center", va="center",
                transform=ax.transAxes)
        ax.set_axis_off()
        return False
    label, c = wet[0]
    x = 100 * f(c)
    for col, name in (("sigtot_p", "total"), ("sigc_p", r"$\sigma_c$ (contacts)"),
                      ("schi_p", r"$s\chi$"), ("B_p", "B"), ("M_p", "M")):
        ax.plot(x, c[col] / 1e3, label=name)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("mean stress p of each term [kPa]")
    ax.set_title("stress decomposition" + (f" ({label})" if label else ""))
    ax.set_yscale("symlog", linthresh=1e-5)  # M is ~0.01-0.1 Pa
    ax2 = ax.twinx()
    ax2.plot(x, c["Sr"], "k:", label=r"$S_r$")
    ax2.set_ylabel(r"degree of saturation $S_r$ [-]")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize="small", loc="best")
    return True


def finish(ax, runs):
    if any(label for label, _ in runs) and not ax.get_legend():
        ax.legend(fontsize="small")
    ax.grid(alpha=0.3)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("histories", nargs="+", help="history.csv files or run directories")
    ap.add_argument("--output", help="directory of the PNGs (default: the first file's)")
    ap.add_argument("--strain", default="auto", choices=["auto", *STRAINS],
                    help="strain on the horizontal axes")
    ap.add_argument("--dpi", type=int, default=100)
    args = ap.parse_args()
    paths = [os.path.join(p, "history.csv") if os.path.isdir(p) else p
             for p in args.histories]
    runs = [(label_of(p, paths), read_history(p)) for p in paths]
    strain = path_strain(runs[0][1], args.strain)
    out = args.output or os.path.dirname(os.path.abspath(paths[0]))
    os.makedirs(out, exist_ok=True)

    def q_over_p(ax):
        draw_against_strain(ax, runs, strain, lambda c: c["q"] / c["p"], "q/p [-]",
                            "stress ratio")

    def volumetric(ax):
        draw_against_strain(ax, runs, strain,
                            lambda c: 100 * (c["eps_xx"] + c["eps_yy"] + c["eps_zz"]),
                            r"$\varepsilon_v$ [%] (contraction > 0)", "volumetric strain")

    panels = [("rve_stress_path.png", lambda ax: draw_stress_path(ax, runs)),
              ("rve_q_over_p.png", q_over_p),
              ("rve_volumetric.png", volumetric),
              ("rve_decomposition.png", lambda ax: draw_decomposition(ax, runs, strain))]
    written = []
    for name, draw in panels:
        fig, ax = plt.subplots(figsize=(6, 4.5))
        drawn = draw(ax)
        if name != "rve_decomposition.png":
            finish(ax, runs)
        if drawn is False:
            plt.close(fig)
            continue
        fig.tight_layout()
        fig.savefig(os.path.join(out, name), dpi=args.dpi)
        plt.close(fig)
        written.append(name)
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    for (name, draw), ax in zip(panels, axes.flat):
        draw(ax)
        if name != "rve_decomposition.png":
            finish(ax, runs)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "rve_overview.png"), dpi=args.dpi)
    plt.close(fig)
    written.append("rve_overview.png")
    print(f"plot_rve: wrote {', '.join(written)} in {out}")


if __name__ == "__main__":
    main()
