#!/usr/bin/env python3
"""Figures and report.md of the effective-stress study reproduction.

Reads the cases run by examples/paper/run.sh (RUN/cases.txt, RUN/cases/NAME/
{summary.json,history.csv}) and writes DOCS/report.md and DOCS/*.png.
Numbers need only the standard library; figures need matplotlib and numpy.

Conventions (docs/rve.md): stresses compression positive [Pa]; p = tr/3,
q = sqrt(3/2)|dev|, Lode angle theta in [0, 60] deg with 0 = triaxial
compression (micro/tensor.h). The Lode correction is the Mohr-Coulomb one of
macro/lode.h: q_TC = q M(0)/M(theta),
M(theta) = 3 sin(phi) / (sqrt(3) sin(theta + pi/3) - sin(phi) cos(theta + pi/3)).
A limit state is the row of the largest q_TC/p along a path (q_TC = q in
triaxial, as in the study, which corrects only the simple-shear states).
"""
import argparse
import csv
import json
import math
import os
import sys

# ---- the study's numbers (docs: /work/shared/study, issue 7) ----
STUDY_PHI = 29.0
STUDY_SR_TX = {(10e3, 10e3): 8.7, (10e3, 50e3): 1.0, (10e3, 100e3): 0.32,
               (10e3, 300e3): 0.046, (5e3, 100e3): 0.32, (5e3, 300e3): 0.045}
STUDY_SR_SS = {10e3: 10.1, 50e3: 1.2, 100e3: 0.37, 300e3: 0.054}


def invariants(t):
    """p, q, theta [rad] of a symmetric tensor given as (xx, yy, zz, xy, xz, yz)."""
    xx, yy, zz, xy, xz, yz = t
    p = (xx + yy + zz) / 3.0
    a, b, c = xx - p, yy - p, zz - p
    j2 = 0.5 * (a * a + b * b + c * c) + xy * xy + xz * xz + yz * yz
    j3 = a * b * c + 2 * xy * xz * yz - a * yz * yz - b * xz * xz - c * xy * xy
    q = math.sqrt(3.0 * j2)
    if j2 <= 0:
        return p, q, 0.0
    c3 = max(-1.0, min(1.0, 1.5 * math.sqrt(3.0) * j3 / j2 ** 1.5))
    return p, q, math.acos(c3) / 3.0


def mc_M(theta, phi):
    s = math.sin(phi)
    return 3 * s / (math.sqrt(3) * math.sin(theta + math.pi / 3) - s * math.cos(theta + math.pi / 3))


def q_tc(q, theta, phi):
    return q * mc_M(0.0, phi) / mc_M(theta, phi)


def phi_of_M(M):
    return math.asin(3 * M / (6 + M))


def read_case(run, name):
    d = os.path.join(run, "cases", name)
    with open(os.path.join(d, "summary.json")) as f:
        summ = json.load(f)
    with open(os.path.join(d, "history.csv")) as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    return summ, rows


def read_cpu(d):
    """CPU seconds run.sh measured for the step in directory d (file cpu_s), or NaN."""
    try:
        with open(os.path.join(d, "cpu_s")) as f:
            return float(f.read())
    except (OSError, ValueError):
        return float("nan")


def tensor(r, prefix):
    if prefix == "sig":
        return tuple(r["sig_" + k] for k in ("xx", "yy", "zz", "xy", "xz", "yz"))
    return tuple(r[prefix + "_" + k] for k in ("xx", "yy", "zz", "xy", "xz", "yz"))


def add(*ts):
    return tuple(sum(v) for v in zip(*ts))


def measures(r):
    """Stress measures of a wet row: total, the study's effective sigma + s chi
    + B (no M), and with the interface term sigma + s chi + B + M + clamp
    (= sigc up to the identity residual)."""
    tot = tensor(r, "sigtot")
    eff = tensor(r, "sigeff")
    effm = add(eff, tensor(r, "M"), tensor(r, "clamp"))
    return {"total": tot, "eff": eff, "effM": effm}


def limit_state(rows, get, phi, correct):
    """(p, q_TC, q, theta, row index) at the largest q_TC/p; q_TC = q unless
    `correct` (simple shear: the study corrects only those; a triaxial is at
    theta = 0 by construction, its measured theta of a few degrees is noise
    of sigma_xx vs sigma_zz)."""
    best = None
    for k, r in enumerate(rows):
        p, q, th = invariants(get(r))
        if p <= 0:
            continue
        qt = q_tc(q, th, phi) if correct else q
        if best is None or qt / p > best[1] / best[0]:
            best = (p, qt, q, th, k)
    return best


def shear_strain(r, path):
    if path == "triaxial":
        return r["eps_yy"]
    return abs(2.0 * r["eps_xy"])


def fit_origin(pts):
    return sum(p * q for p, q in pts) / sum(p * p for p, q in pts)


def fit_line(pts):
    n = len(pts)
    mp = sum(p for p, _ in pts) / n
    mq = sum(q for _, q in pts) / n
    spp = sum((p - mp) ** 2 for p, _ in pts)
    spq = sum((p - mp) * (q - mq) for p, q in pts)
    M = spq / spp if spp > 0 else float("nan")
    return M, mq - M * mp


def fmt(x, d=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:.{d}g}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", required=True)
    ap.add_argument("--docs", required=True)
    ap.add_argument("--mode", default="default")
    ap.add_argument("--compare", help="results.json of a larger run, set beside this one")
    a = ap.parse_args()
    os.makedirs(a.docs, exist_ok=True)

    cases = []
    with open(os.path.join(a.run, "cases.txt")) as f:
        for line in f:
            if line.strip():
                n, path, bnd, conf, suc = line.split()
                cases.append(dict(name=n, path=path, boundary=bnd,
                                  conf=float(conf), suction=float(suc)))
    for c in cases:
        c["summary"], c["rows"] = read_case(a.run, c["name"])
    with open(os.path.join(a.run, "packing", "summary.json")) as f:
        pack = json.load(f)

    dry = [c for c in cases if c["suction"] == 0]
    wet = [c for c in cases if c["suction"] > 0]
    dry_get = lambda r: tensor(r, "sig")

    # ---- dry envelope: fit through the origin, Lode-corrected, iterated ----
    tx = [c for c in dry if c["path"] == "triaxial"]
    phi = phi_of_M(fit_origin([limit_state(c["rows"], dry_get, 0.5, False)[:2] for c in tx]))
    phi_tx = phi
    for _ in range(50):
        for c in dry:
            c["ls"] = limit_state(c["rows"], dry_get, phi, c["path"] == "simple_shear")
        phi_new = phi_of_M(fit_origin([c["ls"][:2] for c in dry]))
        if abs(phi_new - phi) < 1e-12:
            break
        phi = phi_new
    M = mc_M(0.0, phi)
    M_line, q0_line = fit_line([c["ls"][:2] for c in dry]) if len(dry) > 2 else (float("nan"),) * 2
    dry_rms = math.sqrt(sum((c["ls"][1] / (M * c["ls"][0]) - 1) ** 2 for c in dry) / len(dry))
    for c in dry:  # uncorrected q at the limit state, for the figure
        c["ls_raw"] = (c["ls"][0], c["ls"][2])

    # ---- wet limit states for the three stress measures ----
    for c in wet:
        c["wls"] = {m: limit_state(c["rows"], lambda r, m=m: measures(r)[m], phi, c["path"] == "simple_shear")
                    for m in ("total", "eff", "effM")}
        c["dev"] = {m: c["wls"][m][1] / (M * c["wls"][m][0]) - 1 for m in c["wls"]}
        c["Sr0"] = 100.0 * c["rows"][0]["Sr"]

    def rms(m):
        if not wet:
            return float("nan")
        return math.sqrt(sum(c["dev"][m] ** 2 for c in wet) / len(wet))

    # the same against the dry limit states of the same path and boundary
    # (mean dry q_TC/p of that path): removes the path's own offset from the
    # single Mohr-Coulomb line (e.g. the Lode correction of simple shear)
    def dry_eta(path, bnd):
        v = [c["ls"][1] / c["ls"][0] for c in dry if (c["path"], c["boundary"]) == (path, bnd)]
        return sum(v) / len(v) if v else float("nan")

    for c in wet:
        e = dry_eta(c["path"], c["boundary"])
        c["dev_path"] = {m: (c["wls"][m][1] / c["wls"][m][0]) / e - 1 for m in c["wls"]}

    def rms_path(m):
        v = [c["dev_path"][m] for c in wet if math.isfinite(c["dev_path"][m])]
        return math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")

    # ---- trends ----
    checks = []

    def check(name, ok, detail):
        checks.append((name, bool(ok), detail))

    check("dry friction angle within 29 ± 3°", abs(math.degrees(phi) - STUDY_PHI) <= 3,
          f"{math.degrees(phi):.1f}°")

    def series(cs, key):
        cs = sorted(cs, key=lambda c: c["suction"])
        return [c["suction"] for c in cs], [key(c) for c in cs]

    def monotone(v, sign):
        return all(sign * (b - a) > 0 for a, b in zip(v, v[1:]))

    groups = [("wall triaxial 10 kPa", [c for c in wet if c["path"] == "triaxial" and c["conf"] == 10e3]),
              ("periodic simple shear 10 kPa", [c for c in wet if c["path"] == "simple_shear" and c["conf"] == 10e3])]
    end = lambda c, col: c["rows"][-1][col]
    for gname, g in groups:
        if len(g) < 2:
            continue
        s, v = series(g, lambda c: c["Sr0"])
        check(f"{gname}: initial S_r falls with suction", monotone(v, -1),
              ", ".join(f"{x:.3g} %" for x in v))
        s, v = series(g, lambda c: abs(end(c, "schi_dyx")))
        check(f"{gname}: |deviatoric s·χ| at the end grows with suction", monotone(v, +1),
              ", ".join(f"{x:.3g} Pa" for x in v))
        s, v = series(g, lambda c: abs(end(c, "B_dyx")))
        check(f"{gname}: |deviatoric B| at the end falls with suction", monotone(v, -1),
              ", ".join(f"{x:.3g} Pa" for x in v))
    sr_pairs = []
    for c in wet:
        ref = STUDY_SR_TX.get((c["conf"], c["suction"])) if c["path"] == "triaxial" else STUDY_SR_SS.get(c["suction"])
        c["Sr_study"] = ref
        if ref:
            sr_pairs.append(c["Sr0"] / ref)
    if sr_pairs:
        within = sum(1 for r in sr_pairs if 0.5 <= r <= 2.0)
        check("initial S_r within a factor 2 of the study", within == len(sr_pairs),
              f"{within}/{len(sr_pairs)} cases; ours/study {min(sr_pairs):.2f}–{max(sr_pairs):.2f}")
    if wet:
        check("wet total limit states above the dry envelope",
              all(c["dev"]["total"] > 0 for c in wet),
              f"q/(M p) − 1 from {min(c['dev']['total'] for c in wet):.3f} to {max(c['dev']['total'] for c in wet):.3f}")
        check("effective limit states (σ + sχ + B) closer to the dry envelope than total ones",
              rms("eff") < rms("total"), f"RMS {rms('eff'):.3f} vs {rms('total'):.3f}")
        capdev = []
        for c in wet:
            k = c["wls"]["total"][4]
            r = c["rows"][k]
            capdev.append(abs(r["schi_dyx"] + r["B_dyx"]) / max(abs(r["sigtot_dyx"]), 1e-30))
        check("deviatoric capillary stress small against the total deviator at the limit state (< 20 %)",
              max(capdev) < 0.2, f"largest ratio {max(capdev):.3f}")

    # ---- timing ----
    wall = pack.get("wall_time", 0.0) + sum(c["summary"]["wall_time"] for c in cases)
    nsph = cases[0]["summary"]["spheres"]
    psteps = sum(c["summary"]["wall_time"] * c["summary"]["particle_steps_per_second"] for c in cases)
    wall_dry = sum(c["summary"]["wall_time"] for c in dry)
    wall_wet = sum(c["summary"]["wall_time"] for c in wet)
    # CPU time of the cases (run.sh's per-case cpu_s; NaN if any is missing):
    # the load-independent measure of cost
    for c in cases:
        c["cpu"] = read_cpu(os.path.join(a.run, "cases", c["name"]))
    cpu_cases = sum(c["cpu"] for c in cases)

    # ---- figures ----
    figs = []
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        have_mpl = True
    except ImportError:
        have_mpl = False

    def save(fig, name, caption):
        fig.tight_layout()
        fig.savefig(os.path.join(a.docs, name + ".tmp.png"), dpi=110)
        os.replace(os.path.join(a.docs, name + ".tmp.png"), os.path.join(a.docs, name + ".png"))
        plt.close(fig)
        figs.append((name + ".png", caption))

    def pq_axes(ax, ylabel, fontsize):
        ax.set_xlabel("p [kPa]")
        ax.set_ylabel(ylabel)
        ax.set_xlim(0)
        ax.set_ylim(0)
        ax.legend(fontsize=fontsize)

    if have_mpl:
        kpa = 1e-3
        # Fig. 3 of the study: dry limit states
        fig, ax = plt.subplots(figsize=(5.5, 4.2))
        pmax = max(c["ls"][0] for c in dry) * 1.15
        ax.plot([0, pmax * kpa], [0, M * pmax * kpa], "k-", lw=1, label=f"Mohr-Coulomb φ = {math.degrees(phi):.1f}°")
        style = {("triaxial", "periodic"): ("o", "periodic triaxial"),
                 ("triaxial", "walls"): ("s", "wall triaxial"),
                 ("simple_shear", "periodic"): ("^", "periodic simple shear (Lode-corrected)")}
        for key, (mk, lab) in style.items():
            cs = [c for c in dry if (c["path"], c["boundary"]) == key]
            if cs:
                ax.plot([c["ls"][0] * kpa for c in cs], [c["ls"][1] * kpa for c in cs], mk, label=lab)
        ss = [c for c in dry if c["path"] == "simple_shear"]
        if ss:
            ax.plot([c["ls_raw"][0] * kpa for c in ss], [c["ls_raw"][1] * kpa for c in ss], "^",
                    mfc="none", color="gray", label="simple shear, q uncorrected")
        pq_axes(ax, "q [kPa]", 8)
        save(fig, "dry_limit_states", "Dry limit states in the p–q plane (study Fig. 3).")

        def curves(cs, cols, title, name, caption, ylabels):
            if not cs:
                return
            fig, axs = plt.subplots(1, len(cols), figsize=(5 * len(cols), 3.8))
            axs = [axs] if len(cols) == 1 else axs
            for c in sorted(cs, key=lambda c: c["suction"]):
                e = [100 * shear_strain(r, c["path"]) for r in c["rows"]]
                for ax, col in zip(axs, cols):
                    ax.plot(e, [col(r) * kpa for r in c["rows"]], label=f"s = {c['suction'] * kpa:g} kPa")
            for ax, yl in zip(axs, ylabels):
                ax.set_xlabel("axial strain ε_yy [%]" if cs[0]["path"] == "triaxial" else "shear strain γ [%]")
                ax.set_ylabel(yl)
                ax.legend(fontsize=8)
            fig.suptitle(title, fontsize=10)
            save(fig, name, caption)

        tx10 = [c for c in wet if c["path"] == "triaxial" and c["conf"] == 10e3]
        ss10 = [c for c in wet if c["path"] == "simple_shear"]
        curves(tx10, [lambda r: r["schi_p"], lambda r: r["schi_dyx"]], "s·χ, wall triaxial, 10 kPa",
               "tx_schi", "Mean and deviatoric (yy − xx) parts of s·χ, wall triaxial at 10 kPa (study Fig. 7).",
               ["mean of s·χ [kPa]", "yy − xx of s·χ [kPa]"])
        curves(tx10, [lambda r: r["B_dyx"]], "B, wall triaxial, 10 kPa", "tx_B",
               "Deviatoric (yy − xx) part of B, wall triaxial at 10 kPa (study Fig. 8; tr B = 0 for θ = 0).",
               ["yy − xx of B [kPa]"])
        curves(tx10, [lambda r: r["schi_dyx"] + r["B_dyx"]], "capillary stress s·χ + B, wall triaxial, 10 kPa",
               "tx_capillary_dev", "Deviatoric part of the capillary stress s·χ + B (study Fig. 6).",
               ["yy − xx of s·χ + B [kPa]"])
        curves(ss10, [lambda r: r["schi_p"], lambda r: r["schi_dyx"]], "s·χ, periodic simple shear, 10 kPa",
               "ss_schi", "Mean and deviatoric parts of s·χ in simple shear (study Fig. 9).",
               ["mean of s·χ [kPa]", "yy − xx of s·χ [kPa]"])
        curves(ss10, [lambda r: r["B_dyx"]], "B, periodic simple shear, 10 kPa", "ss_B",
               "Deviatoric part of B in simple shear (study Fig. 10).", ["yy − xx of B [kPa]"])

        # Fig. 5: mean and deviatoric parts of total, capillary and effective stress
        pick = sorted(tx10, key=lambda c: c["suction"])
        pick = [pick[0], pick[-1]] if len(pick) > 1 else pick
        if pick:
            fig, axs = plt.subplots(1, 2, figsize=(10, 3.8))
            for c, ls in zip(pick, ("-", "--")):
                e = [100 * r["eps_yy"] for r in c["rows"]]
                for ax, part in zip(axs, ("p", "dyx")):
                    ax.plot(e, [r["sigtot_" + part] * kpa for r in c["rows"]], "k" + ls, label=f"total, s = {c['suction'] * kpa:g} kPa")
                    ax.plot(e, [(r["schi_" + part] + r["B_" + part]) * kpa for r in c["rows"]], "b" + ls, label="capillary s·χ + B")
                    ax.plot(e, [r["sigeff_" + part] * kpa for r in c["rows"]], "r" + ls, label="effective σ + s·χ + B")
            axs[0].set_ylabel("mean [kPa]")
            axs[1].set_ylabel("yy − xx [kPa]")
            for ax in axs:
                ax.set_xlabel("axial strain ε_yy [%]")
                ax.legend(fontsize=7)
            save(fig, "tx_components", "Mean and deviatoric parts of total, capillary and effective stress, wall triaxial at 10 kPa, lowest and highest suction (study Fig. 5).")

        # Fig. 4 and 11: stress paths and effective limit states
        fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
        allp = [c["wls"][m][0] for c in wet for m in c["wls"]] + [c["ls"][0] for c in dry]
        pmax = max(allp) * 1.15
        for ax in axs:
            ax.plot([0, pmax * kpa], [0, M * pmax * kpa], "k-", lw=1, label="dry envelope")
        for c in [c for c in wet if c["path"] == "triaxial" and c["suction"] == 100e3]:
            pq = [invariants(tensor(r, "sigtot"))[:2] for r in c["rows"]]
            axs[0].plot([p * kpa for p, q in pq], [q * kpa for p, q in pq], label=f"total, σ3 = {c['conf'] * kpa:g} kPa")
            pq = [invariants(tensor(r, "sigeff"))[:2] for r in c["rows"]]
            axs[0].plot([p * kpa for p, q in pq], [q * kpa for p, q in pq], "--", label=f"effective, σ3 = {c['conf'] * kpa:g} kPa")
        axs[0].set_title("wall triaxial, s = 100 kPa (study Fig. 4)", fontsize=9)
        for m, mk, lab in (("total", "x", "total"), ("eff", "o", "σ + sχ + B (study)"), ("effM", "+", "σ + sχ + B + M")):
            axs[1].plot([c["wls"][m][0] * kpa for c in wet], [c["wls"][m][1] * kpa for c in wet], mk, label=lab)
        axs[1].plot([c["ls"][0] * kpa for c in dry], [c["ls"][1] * kpa for c in dry], ".", color="gray", label="dry")
        axs[1].set_title("limit states, wet cases (study Fig. 11)", fontsize=9)
        for ax in axs:
            pq_axes(ax, "q (Lode-corrected in simple shear) [kPa]", 7)
        save(fig, "wet_limit_states", "Left: total and effective stress paths of the wall triaxials at 100 kPa suction. Right: limit states of every wet case for the three stress measures against the dry envelope.")

    # ---- report ----
    L = []
    w = L.append
    info = {}  # run.sh's run_info.txt: "key value..." per line
    for line in open(os.path.join(a.run, "run_info.txt")):
        k, _, v = line.strip().partition(" ")
        info[k] = v
    cmp_res = None
    if a.compare:
        with open(a.compare) as f:
            cmp_res = json.load(f)
    w("# Effective stress in unsaturated granular materials: reproduction with this project's DEM\n")
    w(f"Generated by `examples/paper/run.sh{'' if a.mode == 'default' else ' --' + a.mode}"
      f"{'' if nsph == {'default': 500, 'full': 20000, 'smoke': 150}.get(a.mode) else f' --spheres {nsph}'}"
      f"{' --compare RESULTS' if a.compare else ''}` "
      f"({nsph} spheres; mode {a.mode}"
      + (f"; RESULTS: the results.json of a {cmp_res.get('spheres')}-sphere run of the same script, "
         f"`--spheres {cmp_res.get('spheres')} --docs DIR`, set beside it under Run time"
         if cmp_res else "") + "). Every number below is read from the run's "
      "`summary.json` / `history.csv` files by `examples/paper/report.py`; the study's numbers are "
      "those of the paper in the issue (Fig. 3, Tables 1–2, Figs. 4–11).\n")
    if a.mode == "smoke":
        w("**Smoke run: tiny packing and 1–2 % strain, the numbers are not meaningful.**\n")
    w("## Set-up\n")
    gen = pack.get("generation", {})
    w(f"- Packing: {nsph} spheres, D50 = 45.3 µm, diameters uniform with D_max/D_min = 3, density 2650 kg/m³; "
      f"generated periodic at 1 kPa with the friction lowered to {fmt(gen.get('friction_during_compression'))} "
      f"while compressing to reach the target porosity 0.36: porosity **{fmt(gen.get('porosity'), 4)}** at "
      f"{fmt(gen.get('pressure'), 4)} Pa (study: 0.36 ± 0.01 under 1 kPa), coordination {fmt(gen.get('coordination'))}. "
      "Every case loads this packing.")
    wb = [c["summary"].get("wall_box") for c in cases if c["summary"].get("wall_box")]
    if wb:
        w(f"- Wall box: walls tangent to the outer spheres of that packing, compacted dry to 1 kPa with the friction "
          f"coefficient {fmt(wb[0]['compaction_friction'])}, friction restored, re-equilibrated (wet cases are wetted after): "
          f"porosity **{fmt(wb[0]['porosity'], 4)}** over the box (study: 0.36 ± 0.01). The layer along flat walls, about "
          f"half a diameter thick at a porosity near 0.5, is a large share of a box ~{(nsph * 0.654 / 0.64) ** (1 / 3):.0f} "
          "mean diameters wide; in the study's 20,000-sphere box (~27 diameters) it weighs three times less."
          + (f" Away from the walls (more than one largest diameter, {fmt(wb[0]['core_inset'] * 1e6, 3)} µm, from "
             f"every wall; point sampling, micro::core_porosity) the porosity is **{fmt(wb[0]['core_porosity'], 4)}**."
             if "core_porosity" in wb[0] else ""))
    w("- Contacts: linear, kn = 2 E R1R2/(R1+R2) with E = 20 MPa (kn/(D p) ≈ 1000 at 10 kPa), ks/kn = 0.5, "
      "local damping 0.2; walls frictionless, kn = E r, dry (no bridges with walls).")
    tgt = {c["path"]: c["rows"][-1] for c in cases}
    w("- Loading at inertial number 1e-3 (strain rate I·sqrt(p/ρ)/d): triaxial to ε_yy = "
      f"{fmt(tgt['triaxial']['eps_yy'], 2) if 'triaxial' in tgt else '–'} with σ_xx = σ_zz held; simple shear "
      f"∂v_x/∂y imposed to γ = {fmt(shear_strain(tgt['simple_shear'], 'simple_shear'), 2) if 'simple_shear' in tgt else '–'}, "
      "σ_yy = σ_zz held, ε_xx = 0.")
    w("- Water: γ = 0.0728 N/m, contact angle 0, `table` bridge model (docs/capillary.md); bridges form at contact, "
      "live to their rupture gap; the servo holds the total stress (the wall stress in the wall box, the Love-Weber "
      "stress of all forces in the periodic cell).")
    w("- Stresses of the wall box are wall forces over the current wall areas; the history also gives the Love-Weber "
      "stress of all forces including the wall contacts over the box volume (`lw_*`, docs/rve.md), which equals it at "
      "equilibrium (largest relative difference over the wall runs: "
      f"{fmt(max((r.get('wall_identity_residual', 0) for c in cases if c['boundary'] == 'walls' for r in c['rows']), default=float('nan')))}).\n")

    w("## Contact parameters: how the friction angle was chosen\n")
    w("Inter-particle friction tan φ_μ = 0.5 (φ_μ = 26.6°), E = 20 MPa, ks/kn = 0.5, chosen before these runs "
      "by one calibration triaxial each (periodic, 500 spheres, this packing, σ3 = 10 kPa, I = 1e-3): "
      "φ_μ = 26.6° gave a peak q/p = 1.172, i.e. φ = 29.2° (q = M p, M = 6 sin φ/(3 − sin φ)); "
      "φ_μ = 35° gave q/p = 1.335 (φ = 33.1°). The study's 29° is met with the first; the packing density "
      "(porosity 0.36 at 1 kPa, reached by lowering the friction while compressing) sets the rest.\n")

    w("## Dry limit states (study Fig. 3, φ ≈ 29°)\n")
    w("| case | boundary | σ3 [kPa] | p [kPa] | q [kPa] | θ [°] | q_TC [kPa] | q_TC/p | Love-Weber p, q (walls) [kPa] |")
    w("|---|---|---|---|---|---|---|---|---|")
    for c in dry:
        p, qt, q, th, k = c["ls"]
        r = c["rows"][k]
        lw = f"{r['lw_p'] / 1e3:.3f}, {r['lw_q'] / 1e3:.3f}" if "lw_p" in r else "–"
        w(f"| {c['path'].replace('_', ' ')} | {c['boundary']} | {c['conf'] / 1e3:g} | {p / 1e3:.3f} | {q / 1e3:.3f} | "
          f"{math.degrees(th):.1f} | {qt / 1e3:.3f} | {qt / p:.3f} | {lw} |")
    w("")
    w("Wall runs report the wall stress (forces over the current wall areas, the study's measure); the last column "
      "is the Love-Weber stress of all forces, wall contacts included, over the box volume at the same record.\n")
    w(f"- **Friction angle (all dry limit states, Lode-corrected, line through the origin): "
      f"{math.degrees(phi):.1f}°** (study: 29°); triaxial states alone: {math.degrees(phi_tx):.1f}°; "
      f"line with intercept: M = {fmt(M_line)} (φ = {math.degrees(phi_of_M(M_line)) if M_line == M_line and M_line > 0 else float('nan'):.1f}°), "
      f"q at p = 0: {fmt(q0_line / 1e3 if q0_line == q0_line else q0_line)} kPa.")
    w(f"- Scatter of the dry limit states about the envelope: RMS of q_TC/(M p) − 1 = {dry_rms:.3f}; by path, mean "
      "q_TC/(M p) − 1: " + "; ".join(
          f"{pth.replace('_', ' ')} ({bnd}) {dry_eta(pth, bnd) / M - 1:+.3f}"
          for pth, bnd in (("triaxial", "periodic"), ("triaxial", "walls"), ("simple_shear", "periodic"))
          if math.isfinite(dry_eta(pth, bnd))) + ". The Mohr-Coulomb M(θ) correction (macro/lode.h) lifts the "
      "simple-shear states above the triaxial ones (uncorrected q/p "
      + ", ".join(f"{c['ls'][2] / c['ls'][0]:.3f}" for c in dry if c["path"] == "simple_shear")
      + "); the study's 'Lode criterion' (its ref. 11) is not given in the paper, and a criterion smoother than Mohr-Coulomb in θ would correct less. The wall box sits below the periodic cell (looser packing).")
    w("- Simple shear Lode angles at the limit state: "
      + ", ".join(f"{math.degrees(c['ls'][3]):.1f}°" for c in dry if c["path"] == "simple_shear")
      + " (study: 22–30°).\n")

    w("## Degrees of saturation at the start of loading (study Tables 1 and 2)\n")
    w("| path | σ3 [kPa] | suction [kPa] | S_r ours [%] | S_r study [%] | ours/study | bridges | distant |")
    w("|---|---|---|---|---|---|---|---|")
    for c in wet:
        r0 = c["rows"][0]
        ref = c.get("Sr_study")
        w(f"| {c['path'].replace('_', ' ')} ({c['boundary']}) | {c['conf'] / 1e3:g} | {c['suction'] / 1e3:g} | "
          f"{c['Sr0']:.3g} | {fmt(ref)} | {fmt(c['Sr0'] / ref if ref else None)} | {int(r0['bridges'])} | {int(r0['distant_bridges'])} |")
    w("")

    w("## Effective limit states against the dry envelope (study Fig. 11)\n")
    w("q_TC/(M p) − 1 at each wet limit state (M of the dry fit; 0 = on the envelope):\n")
    w("| case | σ3 [kPa] | s [kPa] | total | σ + sχ + B (study) | σ + sχ + B + M |")
    w("|---|---|---|---|---|---|")
    for c in wet:
        d = c["dev"]
        w(f"| {c['path'].replace('_', ' ')} ({c['boundary']}) | {c['conf'] / 1e3:g} | {c['suction'] / 1e3:g} | "
          f"{d['total']:+.3f} | {d['eff']:+.3f} | {d['effM']:+.3f} |")
    w("")
    w(f"- **RMS of q'/(M p') − 1: total {rms('total'):.3f}; effective without M (the study's σ + sχ + B) "
      f"{rms('eff'):.3f}; with the interface term M {rms('effM'):.3f}** (dry scatter for reference: {dry_rms:.3f}).")
    w(f"- Against the dry limit states of the same path and boundary (mean dry q_TC/p of that path, which removes "
      f"the path offsets above): RMS total {rms_path('total'):.3f}, without M {rms_path('eff'):.3f}, with M "
      f"{rms_path('effM'):.3f}.\n")

    w("## Trends of the study, as checks\n")
    w("| check | result | values |")
    w("|---|---|---|")
    for name, ok, detail in checks:
        w(f"| {name} | {'PASS' if ok else 'FAIL'} | {detail} |")
    w("")

    w("## Run time\n")
    cond = (f"{info.get('cpu', 'unknown processor')}, {info.get('cores', '?')} cores, nice {info.get('nice', '?')}, "
            f"load average (1 min) {info.get('loadavg_start', '?')} before and {info.get('loadavg_end', '?')} after "
            "the run (1 = one core busy: this run alone; more: other jobs shared the machine)")
    cpu = float(info.get("cpu_time_s", "nan"))
    w(f"- Wall time of this run: {wall:.0f} s in all (packing {pack.get('wall_time', 0):.0f} s, dry cases {wall_dry:.0f} s, "
      f"wet cases {wall_wet:.0f} s), {psteps / max(wall - pack.get('wall_time', 0), 1e-9):.3g} particle-steps/s over the cases"
      + (f"; the script took {info['wall_time_s']} s wall and {cpu:.0f} s CPU (ratio "
         f"{cpu / max(float(info['wall_time_s']), 1e-9):.2f}: below 1, other jobs took part of the core)"
         if math.isfinite(cpu) and "wall_time_s" in info else "")
      + f". Measured on: {cond}.")
    res_here = {"spheres": nsph, "wall_time_s": wall}
    if math.isfinite(cpu_cases):
        w(f"- CPU time of the {len(cases)} cases: {cpu_cases:.0f} s (dry {sum(c['cpu'] for c in dry):.0f} s, "
          f"wet {sum(c['cpu'] for c in wet):.0f} s); packing "
          f"{read_cpu(os.path.join(a.run, 'packing')):.0f} s.")
    cmp_cpu = cmp_res.get("cpu_time_cases_s") if cmp_res else None
    if cmp_res and cmp_res.get("spheres") and cmp_cpu and math.isfinite(cpu_cases):
        # measured scaling of the cases' CPU time between this run and the
        # larger one: t ~ N^k (the steps of a case do not depend on N)
        n2 = cmp_res["spheres"]
        k = math.log(cmp_cpu / cpu_cases) / math.log(n2 / nsph)
        est = cmp_cpu * (20000 / n2) ** k
        w(f"- 20,000 spheres (`--full`): the cases' CPU time grows from {cpu_cases:.0f} s here to {cmp_cpu:.0f} s "
          f"with {n2} spheres, as N^{k:.2f} (the steps of a case do not depend on N: fixed inertial number and "
          f"strain), so the study's size costs **≈ {est / 3600:.1f} h** of one core of this machine, plus its "
          "packing.\n")
    else:
        # the steps of a case do not depend on N (fixed inertial number and
        # strain); the rate per particle-step falls by 9.2e6/6.7e6 from 1,000 to
        # 10,000 spheres (dem_bench, docs/rve.md "Speed")
        est = wall * 20000 / nsph * (9.2 / 6.7)
        w(f"- 20,000 spheres (`--full`): the steps of a case do not depend on N (fixed inertial number and strain) and "
          "the rate per particle-step falls by 9.2e6/6.7e6 between 1,000 and 10,000 spheres (dem_bench, docs/rve.md), so "
          f"the cost is about {20000 / nsph * 9.2 / 6.7:.0f}× this run: **≈ {est / 3600:.1f} h** on the same machine.\n")
    if cmp_res and cmp_res.get("spheres"):
        n2 = cmp_res["spheres"]
        w(f"- Accuracy cost of {nsph} spheres against the {n2}-sphere run (same script, `--spheres {n2}`; its report: "
          "`--compare` of this one):\n")
        w(f"| quantity | {nsph} spheres | {n2} spheres | study |")
        w("|---|---|---|---|")
        here_wb = wb[0] if wb else {}
        rows = [("dry friction angle [°]", math.degrees(phi), cmp_res.get("friction_angle_deg"), "≈ 29"),
                ("dry scatter RMS q/(M p) − 1", dry_rms, cmp_res.get("dry_rms"), "–"),
                ("wall box porosity", here_wb.get("porosity"), cmp_res.get("wall_box_porosity"), "0.36 ± 0.01"),
                ("wall box core porosity", here_wb.get("core_porosity"), cmp_res.get("wall_box_core_porosity"), "–"),
                ("RMS total", rms("total"), cmp_res.get("rms_total"), "–"),
                ("RMS effective (σ + sχ + B)", rms("eff"), cmp_res.get("rms_eff"), "–"),
                ("RMS effective with M", rms("effM"), cmp_res.get("rms_effM"), "–"),
                ("wall time [s]", wall, cmp_res.get("wall_time_s"), "–"),
                ("CPU time of the cases [s]", cpu_cases, cmp_res.get("cpu_time_cases_s"), "–")]
        for name, x, y, st in rows:
            w(f"| {name} | {fmt(x, 4)} | {fmt(y, 4)} | {st} |")
        sr2 = cmp_res.get("initial_Sr_percent", {})
        if sr2:
            w("| initial S_r [%] per wet case | "
              + ", ".join(fmt(c["Sr0"], 3) for c in wet) + " | "
              + ", ".join(fmt(sr2.get(c["name"]), 3) for c in wet) + " | " + ", ".join(
                  fmt(c["Sr_study"], 3) for c in wet) + " |")
        w("")
    else:
        w(f"- Accuracy cost of {nsph} spheres against a larger run: the wall box is ~{(nsph * 0.654 / 0.64) ** (1 / 3):.0f} "
          "diameters wide, so its wall layer raises the porosity (above) and lowers its friction angle; limit states of "
          "single small samples scatter by a few per cent in q/p (the spread of the dry periodic triaxials about their "
          "line is one measure); S_r depends on the contact density and follows the porosity. `run.sh --compare` sets "
          "a larger run beside this one.\n")

    w("## Figures\n")
    if not have_mpl:
        w("matplotlib is not installed: no figures (apt-get install python3-matplotlib python3-numpy).\n")
    for f, cap in figs:
        w(f"![{cap}]({f})\n\n{cap}\n")

    tmp = os.path.join(a.docs, "report.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(L) + "\n")
    os.replace(tmp, os.path.join(a.docs, "report.md"))
    # machine-readable summary for the smoke test
    res = {"friction_angle_deg": math.degrees(phi), "dry_rms": dry_rms,
           "rms_total": rms("total"), "rms_eff": rms("eff"), "rms_effM": rms("effM"),
           "rms_path_total": rms_path("total"), "rms_path_eff": rms_path("eff"),
           "rms_path_effM": rms_path("effM"),
           "initial_Sr_percent": {c["name"]: c["Sr0"] for c in wet},
           "checks": {n: ok for n, ok, _ in checks}, "figures": [f for f, _ in figs],
           "wall_time_s": wall, "spheres": nsph,
           "cpu_time_cases_s": cpu_cases if math.isfinite(cpu_cases) else None,
           "wall_box_porosity": wb[0]["porosity"] if wb else None,
           "wall_box_core_porosity": wb[0].get("core_porosity") if wb else None}
    tmp = os.path.join(a.docs, "results.json.tmp")
    with open(tmp, "w") as f:
        json.dump(res, f, indent=1)
    os.replace(tmp, os.path.join(a.docs, "results.json"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
