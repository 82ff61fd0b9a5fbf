#!/usr/bin/env python3
"""Post-processor of examples/accuracy/run.sh: a CSV and a Pareto plot (error
against wall time, log axes, each point labelled by its setting, the
recommended one marked) per study, and the report docs/accuracy-vs-time.md.

    report.py --mode MODE --out RUN_DIR --docs DOCS_DIR [--studies "1 2 ..."] [--sweeps "k=v;..."]

Every number comes from the runs in RUN_DIR/cases (summary.json, history.csv,
curve.csv, stdout of trial_cost, the bridge sample, the measured wall_s of each
case); nothing is hard-coded. Needs numpy and matplotlib for the plots
(Debian: python3-numpy python3-matplotlib); without matplotlib the CSVs and the
report are written and the report says the plots are missing.
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    HAVE_MPL = True
except Exception:  # pragma: no cover
    HAVE_MPL = False

ap = argparse.ArgumentParser()
ap.add_argument("--mode", required=True)
ap.add_argument("--out", required=True)
ap.add_argument("--docs", required=True)
ap.add_argument("--studies", default="1 2 3 4 5 6")
ap.add_argument("--sweeps", default="")
args = ap.parse_args()
OUT = args.out
CASES = os.path.join(OUT, "cases")
FIGDIR = os.path.join(args.docs, "accuracy-vs-time")
REPORT = os.path.join(args.docs, "accuracy-vs-time.md")
os.makedirs(FIGDIR, exist_ok=True)
STUDIES = [int(s) for s in args.studies.split()]
SW = {}
for kv in args.sweeps.split(";"):
    if "=" in kv:
        k, v = kv.split("=", 1)
        SW[k] = v.split()
NAN = float("nan")


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return NAN


def fin(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def rtime(S):
    """the CPU seconds of an rve run (summary provenance: user + system), else its wall time"""
    try:
        return num(S["provenance"]["cpu_time_s"])
    except (KeyError, TypeError):
        return num(S.get("wall_time"))


# ------------------------------------------------------------------ readers
def case_dir(name):
    return os.path.join(CASES, name)


def exists(name):
    return os.path.isfile(os.path.join(case_dir(name), ".done"))


def ok(name):
    try:
        return open(os.path.join(case_dir(name), "status")).read().strip() == "ok"
    except OSError:
        return False


def wall(name):
    try:
        return float(open(os.path.join(case_dir(name), "wall_s")).read())
    except (OSError, ValueError):
        return NAN


def cpu(name):
    try:
        return float(open(os.path.join(case_dir(name), "cpu_s")).read())
    except (OSError, ValueError):
        return NAN


def summary(name):
    p = os.path.join(case_dir(name), "run", "summary.json")
    try:
        return json.load(open(p))
    except (OSError, ValueError):
        return None


def table(path):
    try:
        with open(path) as f:  # the "# units:" line after the header is not a row
            rows = list(csv.DictReader(l for l in f if l[:1] != "#"))
    except OSError:
        return None
    if not rows:
        return None
    return {k: [num(r[k]) for r in rows] for k in rows[0].keys()}


def history(name):
    return table(os.path.join(case_dir(name), "run", "history.csv"))


def curve(name):
    c = table(os.path.join(case_dir(name), "run", "curve.csv"))
    if c is None:
        return None
    # the footing stage only
    keep = [i for i, s in enumerate(c["settlement_m"]) if fin(s)]
    return {k: [v[i] for i in keep] for k, v in c.items()}


def mean(v):
    v = [x for x in v if fin(x)]
    return statistics.fmean(v) if v else NAN


def std(v):
    v = [x for x in v if fin(x)]
    return statistics.stdev(v) if len(v) > 1 else NAN


def interp(x, xs, ys):
    """linear interpolation of ys(xs) at x (xs increasing); nan outside"""
    if not xs or x < xs[0] - 1e-15 or x > xs[-1] + 1e-15:
        return NAN
    for i in range(1, len(xs)):
        if x <= xs[i] + 1e-15:
            a, b = xs[i - 1], xs[i]
            t = 0 if b == a else (x - a) / (b - a)
            return ys[i - 1] + t * (ys[i] - ys[i - 1])
    return ys[-1]


def e50(h):
    """secant modulus at half the peak deviator: (sig_yy - sig_yy0) / eps_yy at
    the first row where q - q0 reaches half its maximum (triaxial, y axial) [Pa]"""
    if h is None:
        return NAN
    q0 = h["q"][0]
    dq = [q - q0 for q in h["q"]]
    half = 0.5 * max(dq)
    for i, d in enumerate(dq):
        if i > 0 and d >= half:
            # linear between rows i-1 and i
            t = (half - dq[i - 1]) / (d - dq[i - 1]) if d != dq[i - 1] else 1
            e = h["eps_yy"][i - 1] + t * (h["eps_yy"][i] - h["eps_yy"][i - 1])
            s = h["sig_yy"][i - 1] + t * (h["sig_yy"][i] - h["sig_yy"][i - 1])
            return (s - h["sig_yy"][0]) / e if e > 0 else NAN
    return NAN


def path_error(h, ref):
    """RMS over the reference rows of |q/p - q/p_ref| at equal axial strain,
    relative to the reference's peak q/p [-]"""
    if h is None or ref is None:
        return NAN
    xs = h["eps_yy"]
    eta = [q / p for q, p in zip(h["q"], h["p"])]
    er = [q / p for q, p in zip(ref["q"], ref["p"])]
    d = []
    for x, e in zip(ref["eps_yy"], er):
        v = interp(x, xs, eta)
        if fin(v):
            d.append((v - e) ** 2)
    return math.sqrt(statistics.fmean(d)) / max(er) if d else NAN


def fmt(x, nd=3):
    if x is None or not isinstance(x, (int, float)) or not math.isfinite(x):
        return "–"
    if x == 0:
        return "0"
    a = abs(x)
    if a >= 1e5 or a < 1e-3:
        return f"{x:.{nd - 1}e}"
    return f"{x:.{nd}g}"


def pct(x):
    return "–" if not fin(x) else f"{100 * x:.2g} %"


def write_csv(fname, header, rows):
    p = os.path.join(FIGDIR, fname)
    with open(p, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow(["" if (isinstance(x, float) and not math.isfinite(x)) else
                        (f"{x:.6g}" if isinstance(x, float) else x) for x in r])
    return fname


def pareto(fname, title, xlabel, ylabel, series, marked=None):
    """series: list of (label, [(time, error, point label)]); marked: (time,
    error, text) of the recommended setting. Points with a non-positive or
    non-finite value are left out (log axes)."""
    if not HAVE_MPL:
        return None
    fig, ax = plt.subplots(figsize=(7.2, 5.0))
    any_pt = False
    for k, (lab, pts) in enumerate(series):
        pts = [p for p in pts if fin(p[0]) and fin(p[1]) and p[0] > 0 and p[1] > 0]
        if not pts:
            continue
        any_pt = True
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", ms=5, lw=1, label=lab,
                color=f"C{k % 10}")
        for t, e, s in pts:
            ax.annotate(s, (t, e), textcoords="offset points", xytext=(4, 4), fontsize=7,
                        color=f"C{k % 10}")
    if marked and fin(marked[0]) and fin(marked[1]) and marked[0] > 0 and marked[1] > 0:
        ax.plot([marked[0]], [marked[1]], marker="*", ms=18, mfc="none", mec="k", mew=1.5,
                ls="none", label="recommended: " + marked[2])
    if any_pt:
        ax.set_xscale("log")
        ax.set_yscale("log")
    else:
        ax.text(0.5, 0.5, "no measured point with a positive error", ha="center",
                transform=ax.transAxes)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(os.path.join(FIGDIR, fname), dpi=110)
    plt.close(fig)
    return fname


def cheapest(points, budget):
    """points: [(time, error, setting)]; the cheapest with error <= budget"""
    good = [p for p in points if fin(p[0]) and fin(p[1]) and p[1] <= budget]
    return min(good, key=lambda p: p[0]) if good else None


def md_table(header, rows):
    L = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        L.append("| " + " | ".join(str(x) for x in r) + " |")
    return "\n".join(L)


sections = {}
headline = {}
estimates = {}  # study -> (quick wall s of its cases, full-mode estimate s, how)


def study_wall(names):
    return sum(wall(n) for n in set(names) if exists(n) and fin(wall(n)))


# ---------------------------------------------------------- study 1: cell size
def study1():
    ns = [int(n) for n in SW.get("s1_n", [])]
    ref = [int(n) for n in SW.get("s1_ref", [])]
    seeds = SW.get("s1_seeds", [])
    strain = float(SW.get("strain", ["0.1"])[0])
    allns = ns + ref
    rows, per = [], {}
    names = []
    for n in allns:
        for s in seeds:
            tx, ps = f"tx_n{n}_s{s}_I1e-3", f"ps_n{n}_s{s}_default"
            names += [tx, ps, f"pk_n{n}_s{s}"]
            m = {}
            S = summary(tx)
            if S:
                m["phi_peak_deg"] = num(S.get("peak_friction_angle_deg"))
                m["phi_res_deg"] = num(S.get("residual_friction_angle_deg"))
                m["E50_Pa"] = e50(history(tx))
                m["_s_per_pct"] = rtime(S) / (100 * strain)
            P = summary(ps)
            if P and "suction_path" in P:
                for su, ps_ in zip(P["suction_path"].get("suction", []), P["suction_path"].get("suction_stress", [])):
                    if abs(num(su) - 100e3) < 1:
                        m["ps_100kPa_Pa"] = num(ps_)
                    if abs(num(su) - 20e3) < 1:
                        m["ps_20kPa_Pa"] = num(ps_)
                m["_ps_wall"] = rtime(P)
            per[(n, s)] = m
    metrics = ["phi_peak_deg", "phi_res_deg", "E50_Pa", "ps_20kPa_Pa", "ps_100kPa_Pa"]
    units = {"phi_peak_deg": "deg", "phi_res_deg": "deg", "E50_Pa": "Pa", "ps_20kPa_Pa": "Pa",
             "ps_100kPa_Pa": "Pa"}
    refmean = {}
    refn = ref[0] if ref else max(allns)
    wetn = [int(n) for n in SW.get("s1_wet_n", [])]
    wref = max(wetn) if wetn else refn
    rfor = lambda k: wref if k.startswith("ps") else refn
    for k in metrics:
        refmean[k] = mean([per.get((rfor(k), s), {}).get(k, NAN) for s in seeds])
    for n in allns:
        for s in seeds:
            m = per.get((n, s), {})
            for k in metrics:
                v = m.get(k, NAN)
                if k.startswith("ps") and n not in wetn:
                    continue
                rows.append([n, s, k, v, refmean[k], v - refmean[k], m.get("_s_per_pct", NAN)
                             if not k.startswith("ps") else m.get("_ps_wall", NAN)])
    write_csv("study1_cell_size.csv",
              ["spheres_per_cell", "seed", "metric", "value (deg | Pa)", f"reference (mean at {refn} spheres; p_s: at {wref})",
               "error (value - reference)", "cpu_s (triaxial metrics: CPU s per 1 % strain; p_s: CPU s of the suction path)"],
              rows)
    # aggregate: bias, scatter, RMS relative error
    agg = []
    series = []
    for k in metrics:
        pts = []
        for n in (wetn if k.startswith("ps") else allns):
            v = [per.get((n, s), {}).get(k, NAN) for s in seeds]
            mu, sd = mean(v), std(v)
            r = refmean[k]
            bias = mu - r
            rms = math.sqrt(mean([(x - r) ** 2 for x in v])) / abs(r) if fin(r) and r != 0 else NAN
            t = mean([per.get((n, s), {}).get("_ps_wall" if k.startswith("ps") else "_s_per_pct", NAN)
                      for s in seeds])
            agg.append((k, n, mu, sd, bias, rms, t))
            if n != rfor(k) and fin(mu):
                pts.append((t, rms, str(n)))
        series.append((k, pts))
    # recommendation: the cheapest N with the RMS error of the peak angle <= 5 %
    pk = [(a[6], a[5], a[1]) for a in agg if a[0] == "phi_peak_deg" and a[1] != refn]
    budget = 0.05
    rec = cheapest(pk, budget)
    fig = pareto("study1_cell_size.png",
                 f"Study 1: spheres per cell (dry triaxial at 20 kPa, I = 1e-3; reference {refn} spheres)",
                 "CPU time [s] (triaxial: per 1 % axial strain; p_s: the suction path)",
                 "RMS relative error over the packings [-]", series,
                 (rec[0], rec[1], f"{rec[2]} spheres") if rec else None)
    T = md_table(["metric", "spheres", "mean", "scatter (std over packings)", "bias vs reference",
                  "RMS relative error", "CPU [s]"],
                 [[k, n, fmt(mu), fmt(sd), fmt(b), pct(e), fmt(t)] for k, n, mu, sd, b, e, t in agg])
    # FE² part
    fn = [int(n) for n in SW.get("s1_fe2_n", [])]
    fr = [int(n) for n in SW.get("s1_fe2_ref", [])]
    frows, fpts = [], []
    fname = lambda n: "fe2_base" if n == 150 else f"fe2_n{n}"
    R1 = fe2_stats(fname(fr[0])) if fr else {}
    pref = R1["pressure"][-1] if "pressure" in R1 else NAN
    for n in fn + fr:
        d = fe2_stats(fname(n))
        names.append(fname(n))
        p = d["pressure"][-1] if "pressure" in d else NAN
        st = d["settlement"][-1] if "settlement" in d else NAN
        emax, erms = curve_error(d, R1) if fr else (NAN, NAN)
        frows.append([n, 1, "footing_curve", p, pref, erms, wall(fname(n)), st, emax])
        if fr and n != fr[0]:
            fpts.append((wall(fname(n)), erms, str(n)))
    fcsv = ""
    if frows:
        fcsv = write_csv("study1_fe2_cell_size.csv",
                         ["spheres_per_cell", "seed", "metric", "value (pressure at the end, Pa)",
                          f"reference ({fr[0] if fr else '-'} spheres: its pressure at the end, Pa)",
                          "error (RMS over the reference's steps of |p/p_ref - 1|, -)", "wall_s (whole fe2 run)",
                          "settlement_m (end of the run)", "error_max (-)"], frows)
        pareto("study1_fe2_cell_size.png", "Study 1, FE²: footing curve against the cell size (reference: the largest cell)",
               "wall time of the fe2 run [s]", "RMS relative error of the curve [-]", [("footing curve", fpts)])
    txt = [f"Reference: the mean of {len(seeds)} packings of **{refn} spheres** (the largest cell of this mode). "
           f"Dry drained triaxial at 20 kPa confinement, I = 1e-3, to {100 * strain:g} % axial strain, packings "
           f"of {len(seeds)} seeds per size (seeds {', '.join(seeds)}); wet ({', '.join(map(str, wetn))} spheres, reference {wref}): the suction path 100 → 20 kPa at 20 kPa "
           "total isotropic stress (`p_s = sigc_p − sigtot_p`), table bridges of the default resolution. "
           "Error = RMS over the packings of (value − reference mean) / reference mean, so it holds the scatter "
           "and the bias; time of the triaxial: the CPU time of the rve run (its summary's `provenance.cpu_time_s`: "
           "consolidation and loading of the saved packing) per 1 % strain; of p_s: the CPU time of the suction path.", "", T, "", f"![study 1](accuracy-vs-time/{fig})" if fig else "(plot missing: no matplotlib)", ""]
    if frows:
        txt += [f"FE²: the footing of `examples/footing/footing_fe2.prm` (72 points) to {float(SW['settle'][0]) * 100:g} cm "
                f"in steps of {float(SW['fe2_step'][0]) * 1000:g} mm with cells of each size (packing seed 1 each, so the comparison "
                "carries the packing-to-packing scatter of the cells above); the pressure at "
                "each step against the largest cell's (RMS and max of |p/p_ref − 1| over the steps; the capacity itself needs "
                "the full mode's ramp).", "",
                md_table(["spheres per cell", "pressure at the end [Pa]", "curve error RMS", "curve error max", "settlement [m]",
                          "fe2 wall [s]", "fe2 CPU [s]"],
                         [[r[0], fmt(r[3]), pct(r[5]), pct(r[8]), fmt(r[7]), fmt(r[6]), fmt(cpu(fname(r[0])))] for r in frows]), "",
                "![study 1, FE²](accuracy-vs-time/study1_fe2_cell_size.png)" if HAVE_MPL else "", ""]
    if rec:
        txt.append(f"**For {budget * 100:g} % (RMS) error in the peak friction angle: {rec[2]} spheres per cell "
                   f"at I = 1e-3 cost {fmt(rec[0])} CPU s per cell per 1 % strain** (this machine).")
        headline[1] = (f"peak friction angle within {budget * 100:g} % (RMS over packings)", f"{rec[2]} spheres per cell",
                       f"{fmt(rec[0])} CPU s per cell per 1 % strain")
    else:
        txt.append(f"No size below the reference reaches {budget * 100:g} % RMS error in the peak friction angle in this sweep.")
        headline[1] = (f"peak friction angle within {budget * 100:g} %", "none of the sweep", "–")
    sc = {n: std([per.get((n, s), {}).get("phi_peak_deg", NAN) for s in seeds]) for n in allns}
    txt.append("")
    txt.append("Scatter of the peak angle over the packings [deg]: " +
               ", ".join(f"{n}: {fmt(sc[n])}" for n in allns) + ".")
    sections[1] = ("1. Cell size: spheres per periodic cell", "\n".join(txt))
    estimates[1] = (study_wall(names), names)
    return per


# ---------------------------------------------- study 2: quasi-static control
def parse_trial_cost(name):
    p = os.path.join(case_dir(name), "log.txt")
    out = []
    try:
        for line in open(p):
            if line.startswith("scene="):
                d = {}
                for kv in line.split():
                    if "=" in kv:
                        k, v = kv.split("=", 1)
                        d[k] = v
                out.append(d)
    except OSError:
        pass
    return out


def study2():
    n = SW.get("s2_n", ["500"])[0]
    seeds = SW.get("s2_seeds", [])
    Is = SW.get("s2_i", [])
    ref = SW.get("s2_ref", [""])[0]
    strain = float(SW.get("strain", ["0.1"])[0])
    rows, names = [], []
    agg = {}
    for s in seeds:
        R = summary(f"tx_n{n}_s{s}_I{ref}")
        hr = history(f"tx_n{n}_s{s}_I{ref}")
        names.append(f"tx_n{n}_s{s}_I{ref}")
        for i in Is + [ref]:
            nm = f"tx_n{n}_s{s}_I{i}"
            names.append(nm)
            S = summary(nm)
            if not S or not R:
                continue
            ph, phr = num(S["peak_friction_angle_deg"]), num(R["peak_friction_angle_deg"])
            pe = path_error(history(nm), hr)
            t = rtime(S) / (100 * strain)
            rows.append([i, s, "phi_peak_deg", ph, phr, ph - phr, t])
            rows.append([i, s, "stress_path_error", pe, 0.0, pe, t])
            agg.setdefault(i, []).append((abs(ph - phr) / phr, pe, t))
    tc = parse_trial_cost("trial_cost")
    names.append("trial_cost")
    tcrows = []
    for d in tc:
        tcrows.append([d.get("method"), d.get("spheres"), num(d.get("errp_mean")), num(d.get("errp_max")),
                       num(d.get("err_mean")), num(d.get("trial_us")), num(d.get("steps_per_trial")),
                       num(d.get("unconverged")), num(d.get("trials")), num(d.get("trial_cpu_us"))])
    write_csv("study2_quasi_static.csv",
              ["inertial_number (rve Loading/Inertial number)", "seed", "metric", "value (deg | -)",
               f"reference (I = {ref}, same packing)", "error (value - reference; path: RMS of q/p difference / peak q/p)",
               "cpu_s (per 1 % strain)"], rows)
    if tcrows:
        write_csv("study2_fe2_point_relaxation.csv",
                  ["method (trial_cost: tol = Unbalanced force tolerance, inertial = Max inertial number)", "spheres",
                   "error_mean (|sigma - sigma_ref| / p, mean over trials)", "error_max (-)",
                   "error_rel_mean (|sigma - sigma_ref| / |sigma_ref - sigma_n|)", "wall_us_per_trial (us)",
                   "dem_steps_per_trial", "unconverged_trials", "trials", "cpu_us_per_trial (us)"], tcrows)
    s_peak = [(mean([a[2] for a in agg[i]]), mean([a[0] for a in agg[i]]), f"I={i}") for i in Is if i in agg]
    s_path = [(mean([a[2] for a in agg[i]]), mean([a[1] for a in agg[i]]), f"I={i}") for i in Is if i in agg]
    budget = 0.02
    rec = cheapest(s_peak, budget)
    fig = pareto("study2_quasi_static.png",
                 f"Study 2: inertial number of the cell ({n} spheres, reference I = {ref})",
                 "CPU time per 1 % strain [s]", "error [-]",
                 [("peak friction angle (relative)", s_peak), ("stress path q/p (RMS / peak)", s_path)],
                 (rec[0], rec[1], rec[2]) if rec else None)
    tcpts = {}
    for r in tcrows:
        if r[0] == "damping":
            for key in ("tolerance", "inertial"):
                tcpts.setdefault(key, []).append((r[9], r[2], "default (tol 1e-3, I 1e-3)"))
            continue
        key = "tolerance" if "tol=" in (r[0] or "") else "inertial"
        tcpts.setdefault(key, []).append((r[9], r[2], (r[0] or "").replace("damping:", "")))
    fig2 = None
    if tcrows:
        tol_pts = sorted(tcpts.get("tolerance", []), key=lambda p: p[0])
        in_pts = sorted(tcpts.get("inertial", []), key=lambda p: p[0])
        rec2 = cheapest(tol_pts + in_pts, 0.01)
        fig2 = pareto("study2_fe2_point_relaxation.png",
                      "Study 2: the FE² point's relaxation (trial_cost, dry, reference damping:tol=1e-6:inertial=2.5e-4)",
                      "CPU time per trial [µs]", "stress error |σ − σ_ref| / p, mean over trials [-]",
                      [("unbalanced-force tolerance", tol_pts), ("max inertial number", in_pts)],
                      (rec2[0], rec2[1], rec2[2]) if rec2 else None)
    T = md_table(["inertial number", "packings", "peak-angle error (mean)", "stress-path error (mean)", "CPU per 1 % strain [s]"],
                 [[i, len(agg.get(i, [])), pct(mean([a[0] for a in agg.get(i, [])])),
                   pct(mean([a[1] for a in agg.get(i, [])])), fmt(mean([a[2] for a in agg.get(i, [])]))]
                  for i in Is + [ref]])
    T2 = md_table(["method", "spheres", "error mean (/p)", "error max (/p)", "CPU µs per trial", "wall µs per trial",
                   "DEM steps per trial", "unconverged"],
                  [[r[0], r[1], pct(r[2]), pct(r[3]), fmt(r[9]), fmt(r[5]), fmt(r[6]), fmt(r[7])] for r in tcrows]) if tcrows else \
        "(trial_cost not built: no FE² point sweep)"
    txt = [f"Cell: {n} spheres, dry triaxial at 20 kPa to {100 * strain:g} %, packings of seeds {', '.join(seeds)}; "
           f"reference: the same packing at **I = {ref}**. Peak-angle error = |φ − φ_ref| / φ_ref; stress-path error = RMS over "
           "the reference's rows of the difference of q/p at equal axial strain, divided by the reference's peak q/p.", "", T, "",
           f"![study 2](accuracy-vs-time/{fig})" if fig else "", "",
           "The FE² point's relaxation (`build/bin/trial_cost` on the footing cells, dry, plane-strain path of a point beside "
           f"the footing, {SW.get('tc_steps', ['?'])[0]} load steps; `damping` = the file's settings, Unbalanced force tolerance 1e-3, "
           "Max inertial number 1e-3, as in the file; reference damping:tol=1e-6:inertial=2.5e-4; error = |σ − σ_ref| / p):", "", T2, "",
           f"![study 2, point](accuracy-vs-time/{fig2})" if fig2 else "", ""]
    if rec:
        txt.append(f"**For {budget * 100:g} % error in the peak friction angle: I = {rec[2][2:]} costs {fmt(rec[0])} CPU s per 1 % "
                   f"strain ({n}-sphere cell).**")
        headline[2] = (f"peak friction angle within {budget * 100:g} % of I = {ref}", f"I = {rec[2][2:]}",
                       f"{fmt(rec[0])} CPU s per 1 % strain ({n} spheres)")
    else:
        txt.append(f"No inertial number of the sweep reaches {budget * 100:g} % error in the peak angle.")
        headline[2] = (f"peak friction angle within {budget * 100:g} %", "none of the sweep", "–")
    if tcrows and rec2:
        txt.append(f"For a stress error of 1 % of p per trial of the FE² point: `{rec2[2]}` at {fmt(rec2[0])} CPU µs per trial.")
    if tcrows:
        tol = [r for r in tcrows if r[0] == "damping" or "tol=" in (r[0] or "")]
        ine = [r for r in tcrows if "inertial=" in (r[0] or "")]
        span = lambda rs: (min(r[2] for r in rs), max(r[2] for r in rs)) if rs else (NAN, NAN)
        a1, b1 = span(tol)
        a2, b2 = span(ine)
        txt.append(f"Over the tolerances swept the mean trial error of the point spans {pct(a1)} to {pct(b1)}; over the "
                   f"inertial numbers, {pct(a2)} to {pct(b2)}: the larger span is the choice that sets the point's accuracy.")
    sections[2] = ("2. Quasi-static control: inertial number and relaxation tolerance", "\n".join(txt))
    estimates[2] = (study_wall(names), names)


# -------------------------------------------------- study 3: capillary model
def study3():
    n = SW.get("s3_n", ["300"])[0]
    seeds = SW.get("s3_seeds", [])
    REF = SW.get("s3_ref", ["fine"])[0]
    models = ["approx"] + SW.get("s3_tables", []) + [REF]
    names = ["bridge_forces"]
    # single bridges
    fr = table(os.path.join(case_dir("bridge_forces"), "forces.csv"))
    frows = []
    ferr = {}
    if fr is not None:
        with open(os.path.join(case_dir("bridge_forces"), "forces.csv")) as f:
            for r in csv.DictReader(l for l in f if l[:1] != "#"):
                if r["model"] == "exact":
                    continue
                F, E = num(r["force_N"]), num(r["exact_force_N"])
                e = abs(F / E - 1) if fin(F) and fin(E) and E != 0 else NAN
                ferr.setdefault(r["model"], []).append(e)
                frows.append([r["model"], r["ratio"], r["suction_Pa"], r["gap_share"], F, E, e])
    # cells
    per = {}
    rows = []
    for s in seeds:
        dry = f"tx_n{n}_s{s}_I1e-3"
        D = summary(dry)
        names.append(dry)
        for m in models:
            w, p = f"wtx_n{n}_s{s}_{m}", f"ps_n{n}_s{s}_{m}"
            names += [w, p]
            W, P = summary(w), summary(p)
            d = {}
            if W:
                d["phi_peak_wet_deg"] = num(W.get("peak_friction_angle_deg"))
                d["q_peak_wet_Pa"] = num(W.get("peak_q"))
                h = history(w)
                steps = num(W.get("steps"))
                d["_us_per_step"] = 1e6 * rtime(W) / steps if steps else NAN
                if D and h is not None:
                    bridges = mean(h.get("bridges", []))
                    dry_us = 1e6 * rtime(D) / num(D.get("steps"))
                    d["_ns_per_bridge_step"] = 1e3 * (d["_us_per_step"] - dry_us) / bridges if bridges else NAN
            if P and "suction_path" in P:
                hp = history(p)
                for su, ps_ in zip(P["suction_path"].get("suction", []), P["suction_path"].get("suction_stress", [])):
                    sfx = "100kPa" if abs(num(su) - 100e3) < 1 else "20kPa"
                    d[f"ps_{sfx}_Pa"] = num(ps_)
                if hp is not None:
                    for i, su in enumerate(hp["suction"]):
                        sfx = "100kPa" if abs(su - 100e3) < 1 else "20kPa"
                        d[f"schi_{sfx}_Pa"] = hp["schi_p"][i]
                        d[f"B_{sfx}_Pa"] = hp["B_p"][i]
            per[(m, s)] = d
    metrics = ["ps_100kPa_Pa", "ps_20kPa_Pa", "schi_100kPa_Pa", "schi_20kPa_Pa", "B_100kPa_Pa", "B_20kPa_Pa",
               "phi_peak_wet_deg", "q_peak_wet_Pa"]
    agg = {}
    for m in models:
        for s in seeds:
            d, r = per.get((m, s), {}), per.get((REF, s), {})
            for k in metrics:
                v, rv = d.get(k, NAN), r.get(k, NAN)
                e = abs(v - rv) / abs(rv) if fin(v) and fin(rv) and rv != 0 else NAN
                rows.append([m, s, k, v, rv, e, d.get("_us_per_step", NAN), d.get("_ns_per_bridge_step", NAN)])
                agg.setdefault((m, k), []).append(e)
    write_csv("study3_capillary.csv",
              ["model (table: ratio nodes/s* per decade/gap nodes: coarse 5/3/12, default 7/6/24, fine 13/12/48)", "seed",
               "metric", "value (Pa | deg)", "reference (fine table, same packing)", "relative error (-)",
               "cpu_us_per_step (wet triaxial: CPU time / DEM steps)", "ns_per_bridge_step ((wet - dry us per step) / mean bridges)"], rows)
    if frows:
        write_csv("study3_bridge_force.csv",
                  ["model", "radius_ratio", "suction_Pa", "gap_over_rupture_gap", "force_N", "exact_force_N",
                   "relative_error (-)"], frows)
    series = []
    for k in ["ps_20kPa_Pa", "ps_100kPa_Pa", "q_peak_wet_Pa"]:
        pts = []
        for m in models:
            if m == REF:
                continue
            t = mean([per.get((m, s), {}).get("_us_per_step", NAN) for s in seeds])
            pts.append((t, mean(agg.get((m, k), [])), m))
        series.append((k + " (cell)", sorted(pts)))
    budget = 0.01
    cand = [(mean([per.get((m, s), {}).get("_us_per_step", NAN) for s in seeds]),
             max(mean(agg.get((m, "ps_20kPa_Pa"), [])), mean(agg.get((m, "ps_100kPa_Pa"), []))), m)
            for m in models if m != REF]
    rec = cheapest(cand, budget)
    fig = pareto("study3_capillary.png",
                 f"Study 3: capillary model ({n}-sphere wet cell; reference: the {REF} table)",
                 "CPU time per DEM step of the wet triaxial [µs]", "relative error, mean over packings [-]", series,
                 (rec[0], rec[1], rec[2]) if rec else None)
    T = md_table(["model", "p_s 100 kPa", "p_s 20 kPa", "sχ 100 kPa", "sχ 20 kPa", "B 100 kPa", "wet peak q",
                  "CPU µs per step", "ns per bridge-step"],
                 [[m] + [pct(mean(agg.get((m, k), []))) for k in ["ps_100kPa_Pa", "ps_20kPa_Pa", "schi_100kPa_Pa",
                                                                   "schi_20kPa_Pa", "B_100kPa_Pa", "q_peak_wet_Pa"]]
                  + [fmt(mean([per.get((m, s), {}).get("_us_per_step", NAN) for s in seeds])),
                     fmt(mean([per.get((m, s), {}).get("_ns_per_bridge_step", NAN) for s in seeds]))] for m in models])
    TF = md_table(["model", "bridges sampled", "force error mean", "force error max"],
                  [[m, len(v), pct(mean(v)), pct(max([x for x in v if fin(x)] or [NAN]))] for m, v in ferr.items()]) \
        if ferr else "(no bridge sample)"
    fref = [per.get((REF, s), {}) for s in seeds]
    txt = ["Single bridges (`rve bridge`, r1 = 10 µm, r2/r1 = 1 and 1.9, s = 20 and 100 kPa, gaps 0–0.99 of the exact "
           "rupture gap; `table` = the default resolution; each against the exact Young-Laplace solution; `rve bridge` has no "
           "resolution option, so the single-bridge error of the coarse and fine tables is not measured here, only their "
           "effect on the cell below):", "", TF, "",
           f"Cells: {n} spheres, seeds {', '.join(seeds)}; p_s, sχ, B at 100 and 20 kPa from the suction path 100 → 20 kPa "
           "(20 kPa total isotropic stress); wet peak q from a triaxial at 100 kPa suction, 20 kPa total confinement, I = 1e-3. "
           f"Reference: the **{REF} table** (fine: 13 ratio nodes, 12 per decade, 48 gap nodes) on the same packing: the exact model "
           "in a cell costs ~17 µs per bridge per step plus ~3 ms per new bridge (docs/capillary.md), beyond this study. "
           f"The reference values: p_s(100 kPa) = {fmt(mean([d.get('ps_100kPa_Pa', NAN) for d in fref]))} Pa, "
           f"p_s(20 kPa) = {fmt(mean([d.get('ps_20kPa_Pa', NAN) for d in fref]))} Pa, B(100 kPa) = "
           f"{fmt(mean([d.get('B_100kPa_Pa', NAN) for d in fref]))} Pa (θ = 0: tr B ≈ 0, so its relative error is round-off "
           "over round-off and says nothing).", "", T, "", f"![study 3](accuracy-vs-time/{fig})" if fig else "", ""]
    if rec:
        txt.append(f"**For {budget * 100:g} % error in the cell's p_s (20 and 100 kPa): `{rec[2]}` at {fmt(rec[0])} CPU µs per DEM "
                   f"step ({n} spheres).**")
        headline[3] = (f"cell p_s within {budget * 100:g} % of the {REF} table", f"Model = {rec[2]}" if rec[2] == "approx"
                       else f"table, {rec[2]} resolution", f"{fmt(rec[0])} CPU µs per DEM step ({n} spheres)")
    else:
        txt.append(f"No model of the sweep reaches {budget * 100:g} % in p_s.")
        headline[3] = (f"cell p_s within {budget * 100:g} %", "none of the sweep", "–")
    sections[3] = ("3. Capillary model", "\n".join(txt))
    estimates[3] = (study_wall(names), names)


# ---------------------------------------------------------- FE² run readers
def fe2_stats(name):
    c = curve(name)
    S = summary(name)
    st = ok(name)
    d = {"ok": st, "wall": wall(name), "cpu": cpu(name)}
    if c is None:
        return d
    foot = [i for i, g in enumerate(c.get("stage", [])) if True]
    d["settlement"] = c["settlement_m"]
    d["pressure"] = c["pressure_Pa"]
    d["steps"] = len(c["settlement_m"])
    d["newton"] = sum(x for x in c.get("newton_iterations", []) if fin(x))
    d["cuts"] = sum(x for x in c.get("cuts", []) if fin(x))
    d["dem_trials"] = sum(x for x in c.get("dem_trials", [0]) if fin(x))
    d["floor"] = sum(x for x in c.get("newton_at_floor", [0]) if fin(x))
    d["max_residual"] = max([x for x in c.get("residual_ratio", [NAN]) if fin(x)] or [NAN])
    if S:
        d["steps_wall"] = num(S.get("wall_time_s"))
        d["points"] = num(S.get("quadrature_points"))
        d["cells"] = num(S.get("cells"))
        d["message"] = S.get("message", "")
        d["dem_s"] = num(S.get("wall_time_split_s", {}).get("dem"))
        d["peak"] = num(S.get("peak_pressure_Pa"))
        d["limit"] = num(S.get("limit_pressure_Pa")) if "limit_pressure_Pa" in S else NAN
        d["analytic"] = num(S.get("analytic"))
        d["calibration_s"] = num(S.get("calibration", {}).get("seconds")) if "calibration" in S else NAN
    return d


def curve_error(d, r):
    """max and RMS over the reference's settlements (footing stage, > 0) of
    |p - p_ref| / p_ref, p interpolated in settlement; nan when d ends earlier"""
    if "settlement" not in d or "settlement" not in r:
        return NAN, NAN
    xs = [x for x in r["settlement"]]
    e = []
    for x, p in zip(r["settlement"], r["pressure"]):
        if x <= 0 or not fin(p) or p == 0:
            continue
        v = interp(x, d["settlement"], d["pressure"])
        if not fin(v):
            return NAN, NAN
        e.append(abs(v / p - 1))
    if not e:
        return NAN, NAN
    return max(e), math.sqrt(statistics.fmean([x * x for x in e]))


def reached(d):
    settle = float(SW.get("settle", ["nan"])[0])
    return "settlement" in d and d["settlement"] and d["settlement"][-1] >= settle * (1 - 1e-6)


# --------------------------------------------------------- study 4: tangent
def study4():
    ts = SW.get("s4_tangents", [])
    if not ts:
        return
    name = lambda t: "fe2_base" if t == "mm_s0.5" else f"fe2_t_{t}"
    R = fe2_stats("fe2_t_tight")
    rows, pts, names = [], [], ["fe2_t_tight"]
    for t in ts + ["tight"]:
        d = fe2_stats(name(t))
        names.append(name(t))
        emax, erms = curve_error(d, R)
        steps = d.get("steps", 0) or NAN
        fail = 0 if (d["ok"] and reached(d)) else 1
        wps = d.get("steps_wall", NAN) / steps if fin(steps) else NAN
        cps = d["cpu"] / steps if fin(steps) else NAN
        rows.append([t, d.get("steps", 0), d.get("newton", NAN), d.get("newton", NAN) / steps if fin(steps) else NAN,
                     d.get("cuts", NAN), fail, wps, d["wall"], emax, erms,
                     d["settlement"][-1] if "settlement" in d and d["settlement"] else NAN])
        rows[-1].append(cps)
        if t != "tight":
            pts.append((cps, emax, t))
    write_csv("study4_tangent.csv",
              ["tangent (mm = micromechanical, s = Tangent scale)", "load_steps", "newton_iterations",
               "newton_per_step", "steps_cut", "failed (1: did not reach the settlement)", "wall_s_per_load_step (fe2 summary wall_time_s / steps)",
               "wall_s (the fe2 command, envelope calibration included)", "curve_error_max (vs tight, -)", "curve_error_rms (-)", "settlement_reached_m",
               "cpu_s_per_load_step (CPU of the fe2 command, all ranks, start-up included, / load steps)"], rows)
    good = [p for p, r in zip(pts, rows) if r[5] == 0]
    budget = 0.02
    rec = cheapest(good, budget)
    fig = pareto("study4_tangent.png", "Study 4: tangent of the FE² points (footing, 72 cells of 150 spheres)",
                 "CPU time per load step [s] (the whole fe2 command / load steps)", "max relative error of the curve against the tightest run [-]",
                 [("tangent", pts)], (rec[0], rec[1], rec[2]) if rec else None)
    T = md_table(["tangent", "load steps", "Newton iterations", "per step", "cuts", "failed", "wall per step [s] (steps only)",
                  "CPU per step [s] (whole run)", "curve error max", "curve error RMS"],
                 [[r[0], r[1], fmt(r[2]), fmt(r[3]), fmt(r[4]), r[5], fmt(r[6]), fmt(r[11]), pct(r[8]), pct(r[9])] for r in rows])
    txt = [f"The footing of `examples/footing/footing_fe2.prm` (72 points, 150-sphere cells, Newton with the noise acceptance of "
           f"the file) to {float(SW['settle'][0]) * 100:g} cm in fixed steps of {float(SW['fe2_step'][0]) * 1000:g} mm, "
           "one run per tangent (`mm_sX` = micromechanical with `Tangent scale` X; `secant_sX`; `numerical_step` = forward "
           "numerical tangent of the committed cell, `Tangent update = step`; `algorithmic`). Reference ('tight'): the file's "
           "tangent (micromechanical, scale 0.5) with `Newton tolerance` 5e-4 and `Newton noise tolerance` 5e-3 (the file: "
           "2e-3, 2e-2). Curve error = |p − p_ref| / p_ref at the reference's settlements; failed = the run did not reach "
           "the end of the ramp.", "", T, "", f"![study 4](accuracy-vs-time/{fig})" if fig else "", ""]
    if rec:
        txt.append(f"**For {budget * 100:g} % error of the curve: `{rec[2]}` at {fmt(rec[0])} CPU s per load step.**")
        headline[4] = (f"footing curve within {budget * 100:g} % of the tightest run", rec[2], f"{fmt(rec[0])} CPU s per load step")
    else:
        txt.append(f"No tangent of the sweep keeps the curve within {budget * 100:g} % of the tightest run.")
        headline[4] = (f"footing curve within {budget * 100:g} %", "none of the sweep", "–")
    sections[4] = ("4. Tangent of the FE² points", "\n".join(txt))
    estimates[4] = (study_wall(names), names)


# ------------------------------------------------------- study 5: fidelity
def study5():
    fids = SW.get("s5_fid", [])
    strats = SW.get("s5_strat", [])
    R = fe2_stats("fe2_base")
    rows, pts, names = [], [], ["fe2_base"]
    for f in fids + strats:
        nm = "fe2_base" if f == "full" else (f"fe2_f_{f}" if f in fids else f"fe2_st_{f}")
        names.append(nm)
        d = fe2_stats(nm)
        emax, erms = curve_error(d, R) if f != "full" else (0.0, 0.0)
        pend = d["pressure"][-1] if "pressure" in d and d["pressure"] else NAN
        e_end = abs(pend / R["pressure"][-1] - 1) if fin(pend) and "pressure" in R else NAN
        rows.append([f if f in fids else f"full + {f}", d.get("steps", 0), d["wall"], d.get("dem_trials", NAN),
                     d.get("dem_s", NAN), pend, e_end, emax, erms, d.get("calibration_s", NAN),
                     0 if (d["ok"] and reached(d)) else 1, d["cpu"]])
        if f != "full":
            pts.append((d["cpu"], emax, rows[-1][0]))
    write_csv("study5_fidelity.csv",
              ["setting", "load_steps", "wall_s", "dem_cell_calls (trials)", "dem_s (slowest rank)",
               "pressure_at_end_Pa", "error_at_end (vs full newton, -)", "curve_error_max (-)", "curve_error_rms (-)",
               "calibration_s (continuum)", "failed (1: did not reach the settlement)",
               "cpu_s (the fe2 command, all ranks, calibration included)"], rows)
    budget = 0.05
    # the cheapest setting within the budget that costs less than full Newton itself
    ok_pts = [p for p, r in zip(pts, [r for r in rows if r[0] != "full"]) if r[10] == 0 and p[0] < R["cpu"]]
    rec = cheapest(ok_pts, budget)
    fig = pareto("study5_fidelity.png", "Study 5: fidelity and solution strategy (footing; reference: full, newton)",
                 "CPU time of the fe2 run [s] (all ranks, calibration included)", "max relative error of the curve against full Newton [-]",
                 [("fidelity / strategy", sorted(pts))], (rec[0], rec[1], rec[2]) if rec else None)
    T = md_table(["setting", "steps", "wall [s]", "CPU [s]", "DEM cell calls", "DEM wall [s]", "pressure at end [Pa]",
                  "error at end", "curve error max", "failed"],
                 [[r[0], r[1], fmt(r[2]), fmt(r[11]), fmt(r[3]), fmt(r[4]), fmt(r[5]), pct(r[6]), pct(r[7]), r[10]] for r in rows])
    txt = [f"The same footing and ramp as study 4 ({float(SW['settle'][0]) * 100:g} cm, {float(SW['fe2_step'][0]) * 1000:g} mm "
           "steps, 150-sphere cells). Reference: `full` with Newton (the file's settings). `adaptive_uU_bB` = "
           "`Adaptive utilisation` U, `Adaptive strain bound` B; `continuum` = Mohr-Coulomb calibrated from the cells' strength "
           "(E and ν of the file), `continuum_stiffness` = also E and ν from the cells' secant at half the peak "
           "(`Calibration stiffness`), `continuum_softening` = and softening to the residual angle over 3 % plastic strain "
           "(their time includes the calibration); `full + impl-ex` (one solve per step, `Tangent without contacts = last`) and "
           "`full + explicit` (50 time steps per load step, hold to 0.5 %, 25 relaxation steps per cell call). DEM cell calls "
           "= the trials of curve.csv summed over the steps.", "", T, "", f"![study 5](accuracy-vs-time/{fig})" if fig else "", ""]
    if rec:
        txt.append(f"**For {budget * 100:g} % error of the curve against full Newton: `{rec[2]}` at {fmt(rec[0])} CPU s for the "
                   f"ramp (full: {fmt(R['cpu'])} CPU s).**")
        headline[5] = (f"footing curve within {budget * 100:g} % of full Newton", rec[2],
                       f"{fmt(rec[0])} CPU s for the ramp (full: {fmt(R['cpu'])})")
    else:
        txt.append(f"No setting of the sweep that costs less than full Newton keeps the curve within {budget * 100:g} % of it: "
                   "use `full`.")
        headline[5] = (f"footing curve within {budget * 100:g} % of full Newton", "full (nothing cheaper was within it)",
                       f"{fmt(R['cpu'])} CPU s for the ramp")
    sections[5] = ("5. Fidelity and solution strategy", "\n".join(txt))
    estimates[5] = (study_wall(names), names)


# ----------------------------------------------------------- study 6: mesh
def study6():
    rs = SW.get("s6_r", [])
    ref = SW.get("s6_ref", [""])[0]
    fr = SW.get("s6_fe2_r", [])
    R = fe2_stats(f"mesh_c_r{ref}")
    qref = R.get("limit") if fin(R.get("limit", NAN)) else R.get("peak", NAN)
    rows, pts, names = [], [], [f"mesh_c_r{ref}"]
    for r in rs + [ref]:
        nm = f"mesh_c_r{r}"
        names.append(nm)
        d = fe2_stats(nm)
        q = d.get("limit") if fin(d.get("limit", NAN)) else d.get("peak", NAN)
        e = abs(q / qref - 1) if fin(q) and fin(qref) else NAN
        ea = q / d.get("analytic", NAN) - 1 if fin(q) else NAN
        kind = "limit of the curve" if fin(d.get("limit", NAN)) else (
            "last equilibrium: the next step had none at the minimum step (collapse)"
            if "no equilibrium" in d.get("message", "") else
            "largest pressure: the stage stopped as the load rate fell below the plateau ratio"
            if "peak load" in d.get("message", "") else "largest pressure (no limit found)")
        rows.append([r, d.get("cells", NAN), d.get("points", NAN), q, qref, e, ea, d["cpu"], kind])
        if r != ref:
            pts.append((d["cpu"], e, f"r{r}: {fmt(d.get('cells', NAN))} cells"))
    write_csv("study6_mesh.csv",
              ["global_refinements", "cells", "quadrature_points", "capacity_Pa", f"reference (r{ref}, Pa)",
               "error (|q/q_ref - 1|, -)", "error_vs_prandtl_reissner (q/(q N_q) - 1, -)", "cpu_s (continuum run)",
               "capacity_kind"], rows)
    frows = []
    for r in fr:
        nm = "fe2_base" if r == "0" else f"fe2_r{r}"
        names.append(nm)
        d = fe2_stats(nm)
        steps = d.get("steps", 0) or NAN
        frows.append([r, d.get("cells", NAN), d.get("points", NAN), steps, d.get("steps_wall", NAN) / steps if fin(steps) else NAN,
                      d.get("dem_s", NAN) / steps if fin(steps) else NAN,
                      d.get("dem_s", NAN) / steps / d.get("points", NAN) if fin(steps) else NAN])
    if frows:
        write_csv("study6_fe2_cost_per_mesh.csv",
                  ["global_refinements", "cells", "dem_points", "load_steps", "wall_s_per_load_step", "dem_s_per_load_step",
                   "dem_s_per_point_per_load_step"], frows)
    budget = 0.05
    rec = cheapest(pts, budget)
    fpts = [(fr_[4], NAN, f"r{fr_[0]}") for fr_ in frows]
    fig = pareto("study6_mesh.png", f"Study 6: mesh (continuum footing, Mohr-Coulomb 28°; reference r{ref})",
                 "CPU time of the continuum run [s]", "relative error of the capacity against the finest mesh [-]",
                 [("continuum capacity", pts)], (rec[0], rec[1], rec[2]) if rec else None)
    T = md_table(["refinements", "cells", "points", "capacity [Pa]", "error vs finest", "vs q N_q", "CPU [s]", "kind"],
                 [[r[0], fmt(r[1]), fmt(r[2]), fmt(r[3]), pct(r[5]), pct(r[6]), fmt(r[7]), r[8]] for r in rows])
    T2 = md_table(["refinements", "cells", "DEM points", "load steps", "wall per load step [s]", "DEM s per load step",
                   "DEM s per point-step"], [[r[0], fmt(r[1]), fmt(r[2]), fmt(r[3]), fmt(r[4]), fmt(r[5]), fmt(r[6])]
                                             for r in frows]) if frows else ""
    txt = ["The mesh of `examples/footing/footing_fe2.prm` (18 Q2 cells, reduced quadrature) with `Macro/Global refinements` "
           "0, 1, …, its own Mohr-Coulomb continuum (φ = ψ = 28°, `Coupling/Fidelity = material`, Newton to 1e-4 without "
           "noise acceptance) pushed towards 10 cm, the capacity the limit of the curve or, where a step finds no equilibrium at the "
           f"minimum step, the last pressure in equilibrium; reference: the finest mesh, **r{ref}** (the Prandtl-Reissner q N_q of "
           f"the weightless soil under 10 kPa, {fmt(R.get('analytic', NAN))} Pa, beside it).", "", T, "",
           f"![study 6](accuracy-vs-time/{fig})" if fig else "", "",
           "FE² cost per mesh (150-sphere cells, `full`, Newton; the refined meshes run "
           f"{'one step' if len(fr) > 1 else ''} of {float(SW['fe2_step'][0]) * 1000:g} mm): the cost of a load step grows with "
           "the points (4 per cell) times the DEM time per point.", "", T2, ""]
    if rec:
        txt.append(f"**For {budget * 100:g} % error in the continuum capacity against the finest mesh: {rec[2]} at "
                   f"{fmt(rec[0])} CPU s (continuum run).**")
        headline[6] = (f"footing capacity within {budget * 100:g} % of the finest mesh (continuum)", rec[2],
                       f"{fmt(rec[0])} CPU s (continuum)")
    else:
        txt.append(f"No coarser mesh of the sweep reaches {budget * 100:g} %.")
        headline[6] = (f"capacity within {budget * 100:g} %", "none of the sweep", "–")
    sections[6] = ("6. Mesh", "\n".join(txt))
    estimates[6] = (study_wall(names), names)


for s in STUDIES:
    {1: study1, 2: study2, 3: study3, 4: study4, 5: study5, 6: study6}[s]()


# ----------------------------------------------------------------- report
def info():
    d = {}
    for f in ("run_info.txt", "run_info.start"):
        p = os.path.join(OUT, f)
        if os.path.isfile(p):
            for line in open(p):
                k, _, v = line.strip().partition(" ")
                d.setdefault(k, v)
    return d


I = info()
total_case_s = sum(wall(n) for n in os.listdir(CASES) if exists(n)) if os.path.isdir(CASES) else NAN
L = ["# What accuracy costs in time", "",
     f"Six measured trade-offs of an FE² run: for each choice a reference, a sweep, the error and the time of "
     f"every point (CPU seconds, user + system, of the runs: on this shared machine the wall time of a serial run was "
     f"1.5–3× its CPU time and varied with the others' load; on an idle machine a serial run's wall time is its CPU time, "
     f"an fe2 run on 2 ranks about half its CPU time), a CSV and a Pareto plot (error against time, log axes, each point labelled by its setting, the "
     f"recommended one marked ★). Made by one command, `examples/accuracy/run.sh --{args.mode}`, from the runs "
     f"themselves (`examples/accuracy/report.py` reads summary.json, history.csv, curve.csv and the measured CPU and wall "
     f"times of each case).", ""]
if args.mode == "quick":
    L += ["**This is the quick mode**: small sweeps (listed per study), few packings, short FE² ramps. The full mode "
          "(`--full`, the full sweeps of every study) has not been run; its cost is estimated below from these timings.", ""]
elif args.mode == "smoke":
    L += ["**Smoke mode** (the ctest variant): sweeps too small for the numbers to mean anything.", ""]
L += [f"Run: {I.get('start_utc', '?')} to {I.get('end_utc', '?')}, machine `{I.get('host', '?')}` "
      f"({I.get('cores', '?')} cores, {I.get('cpu', '?')}), load average (1, 5, 15 min) {I.get('loadavg_start', '?')} "
      f"at the start and {I.get('loadavg_end', '?')} at the end (a shared machine: other builds and runs were going on, "
      f"so every wall time here is that of a loaded machine), nice {I.get('nice', '?')}, fe2 on {I.get('np', '?')} MPI "
      f"rank(s), source `{I.get('git', '?')}`. Wall time of the whole command: **{I.get('wall_time_s', '?')} s** "
      f"(the cases alone: {fmt(total_case_s)} s); CPU time (user + system of every process it started): "
      f"{I.get('cpu_time_s', '?')} s. On a machine this busy the wall times are 1.5–3× the CPU times of the serial "
      "runs (each case's `cpu_s` is kept beside its `wall_s` in the run directory).", "",
      "## Headline", "",
      md_table(["study", "error budget", "setting to use", "its cost"],
               [[sections[s][0], *headline[s]] for s in STUDIES if s in headline]), ""]
for s in STUDIES:
    if s in sections:
        L += [f"## {sections[s][0]}", "", sections[s][1], "",
              f"Data: [study{s} CSVs](accuracy-vs-time/) (`study{s}_*.csv`).", ""]
# full-mode estimate: per study, the quick wall time scaled by the ratio of
# the full sweep's work to the quick sweep's (work = spheres x strain steps for
# the cells, points x spheres x load steps for FE²): an estimate, not a measurement
if args.mode == "quick":
    q = {s: estimates[s][0] for s in estimates}
    # study 1: its cell runs and its FE² runs scale differently
    fe2_1 = sum(wall(n) for n in set(estimates.get(1, (0, []))[1]) if n.startswith("fe2") and exists(n))
    rve_1 = q.get(1, NAN) - fe2_1
    fe2_quick = wall("fe2_base")
    # the full ramp: 6 cm in 5 mm steps against the quick ramp (cost ~ load steps)
    settle_ratio = (0.06 / 0.005) / (float(SW.get("settle", ["0.006"])[0]) / float(SW.get("fe2_step", ["0.002"])[0]))
    qc = {s: sum(cpu(n) for n in set(estimates[s][1]) if exists(n) and fin(cpu(n))) for s in estimates}
    t0_, t1_, t2_ = wall("mesh_c_r0"), wall("mesh_c_r1"), wall("mesh_c_r2")
    g6 = t2_ / t1_ if fin(t1_) and t1_ > 0 else NAN
    full6 = t0_ + t1_ + t2_ * (1 + g6 + g6 * g6) + wall("fe2_base") + wall("fe2_r1") * (1 + 4)
    rows = [
        ["1 cell size", fmt(q.get(1, NAN)),
         fmt(rve_1 * (5 / 3) * (16050 / 4050) + fe2_quick * settle_ratio * (150 + 500 + 1000) / 150),
         "cells: seeds 3 → 5, spheres summed over the sizes 4,050 → 16,050 (cost ∝ spheres at a fixed strain); FE²: "
         "150/500/1,000-sphere cells, the 6 cm ramp in 5 mm steps (cost ∝ spheres × load steps, from the 150-sphere run)"],
        ["2 quasi-static control", fmt(q.get(2, NAN)),
         fmt(q.get(2, NAN) * (5 / 2) * (1000 / 500) * ((1 / 1e-2 + 1 / 3e-3 + 1 / 1e-3 + 1 / 3e-4 + 1 / 1e-4) /
                                                        (1 / 1e-2 + 1 / 3e-3 + 1 / 1e-3 + 1 / 2.5e-4))),
         "seeds 2 → 5, 500 → 1,000 spheres, I down to 1e-4 (steps ∝ 1/I); trial_cost at 150/500/1,000 spheres"],
        ["3 capillary model", fmt(q.get(3, NAN)), fmt(q.get(3, NAN) * (5 / 2) * (1000 / 300)),
         "seeds 2 → 5, 300 → 1,000 spheres"],
        ["4 tangent", fmt(q.get(4, NAN)), fmt(q.get(4, NAN) * settle_ratio * (10 / 6)),
         "9 tangents instead of 5 (+ the reference), the 6 cm ramp in 5 mm steps (cost ∝ load steps)"],
        ["5 fidelity and strategy", fmt(q.get(5, NAN)), fmt(q.get(5, NAN) * settle_ratio * (11 / 8)),
         "11 settings instead of 8, the 6 cm ramp"],
        ["6 mesh", fmt(q.get(6, NAN)), fmt(full6),
         f"continuum r0–r4: each refinement ×{fmt(g6)} in time (the measured ratio r2/r1 of this run), so r3 and r4 cost "
         f"×{fmt(g6)} and ×{fmt(g6 * g6)} the r2 run; FE² one step on r0–r2 (r2: 4× the points of r1)"],
    ]
    tot = sum(num(r[2]) for r in rows if fin(num(r[2])))
    cq = sum(v for v in qc.values() if fin(v))
    wq = sum(v for v in q.values() if fin(v))
    L += ["## The full mode: what it sweeps and its estimated cost", "",
          "`examples/accuracy/run.sh --full` sweeps: 100, 150, 300, 500, 1,000, 2,000, 4,000 spheres against 8,000 over 5 "
          "packings (dry triaxial and wet suction path at 100, 300, 1,000, 4,000 and 8,000), FE² cells of 150 and 500 against "
          "1,000 spheres on a 6 cm ramp; I = 1e-2 … 3e-4 against 1e-4 on 1,000 spheres × 5 packings and the FE² point's "
          "tolerance 1e-2 … 1e-5, its inertial number and FIRE at 150, 500, 1,000 spheres; the capillary models on "
          "1,000-sphere cells × 5 packings; nine tangents; full, five adaptive settings and three calibrated continua, and "
          "impl-ex and explicit; meshes r0–r3 against r4 and FE² on r0–r2; every FE² run to 6 cm in 5 mm steps.", "",
          "**Estimated** cost (not measured: each study's quick wall time scaled by the ratio of the work of the sweeps, as "
          "stated per row; the same loaded machine):", "",
          md_table(["study", "quick wall [s] (measured)", "quick CPU [s] (measured)", "full wall [s] (estimate)", "scaling"],
                   [[r[0], r[1], fmt(qc.get(int(r[0].split()[0]), NAN)), r[2], r[3]] for r in rows]), "",
          f"Total, estimated: **{fmt(tot)} s ≈ {tot / 3600:.1f} h** of wall time on this machine at this load; the CPU "
          f"times of the quick run were {fmt(cq / wq)} of its wall times, so on an idle 2-core machine (fe2 on 2 ranks) "
          f"expect roughly {cq / wq * tot / 3600:.1f} h.", ""]
L += ["## How to read and re-run", "",
      "- `nice -n 10 examples/accuracy/run.sh --quick` (or `--full`) from the repository root after a build "
      "(targets `rve`, `fe2`, `trial_cost`); `--build DIR`, `--out DIR` (default `out/accuracy/MODE`), `--np N` (fe2 ranks), "
      "`--studies \"1 3\"`. A finished case is kept: an interrupted run resumes. Progress on stderr (study, case, elapsed, ETA).",
      "- Each CSV's header names its units. Errors are relative unless the header says otherwise; "
      "the wall times are of this machine under the load stated above, so compare them within a study.",
      "- The quick mode's references are its own largest or tightest setting, not the converged answer: an error here is "
      "the distance to that reference."]
open(REPORT, "w").write("\n".join(L) + "\n")
# the headline table alone (for the README)
open(os.path.join(FIGDIR, "headline.md"), "w").write(
    md_table(["study", "error budget", "setting to use", "its cost"],
             [[sections[s][0], *headline[s]] for s in STUDIES if s in headline]) + "\n")
print(f"report.py: wrote {REPORT} and {len(os.listdir(FIGDIR))} files in {FIGDIR}", file=sys.stderr)
