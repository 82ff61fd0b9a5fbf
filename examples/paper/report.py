#!/usr/bin/env python3
"""Figures, results.json and report.md of the effective-stress study reproduction.

Reads the cases run by examples/paper/run.sh, one --run directory per packing
seed (RUN/cases.txt, RUN/run_info.txt, RUN/cases/NAME/{summary.json,
history.csv,used.prm}), and writes DOCS/results.json, DOCS/report.md and
DOCS/*.png. Every number of report.md is first put into results.json and read
back from it; the study's numbers are the STUDY constants below (the paper's
tables and text). Numbers need only the standard library; figures need
matplotlib.

Conventions (docs/rve.md): stresses compression positive [Pa]; p = tr/3,
q = sqrt(3/2)|dev|, Lode angle theta in [0, 60] deg, 0 = triaxial compression.
Limit states and their Lode corrections are the rve's own (summary.json
"lode_limit_states", macro/lode_criteria.h): for each criterion (none,
mohr_coulomb, matsuoka_nakai, lade_duncan) the row of the largest mobilised
friction angle and its triaxial-compression stress ratio eta = 6 sin phi /
(3 - sin phi). As in the study, a triaxial limit state is read uncorrected
(theta = 0 by construction; its measured theta of a few degrees is noise of
sigma_xx against sigma_zz) and only simple-shear states are corrected.
Means over seeds come with 95 % intervals: mean +- t(0.975, n-1) s / sqrt(n).
run.sh's bias cases (cases.txt lines with a sixth field eff:W or fab:W; their
confinement.json, and the wet cases' distant.json, from case_tools.py) are kept
out of every study table and of the dry envelope and read only by
analyse_bias ("Where the signed bias comes from").
"""
import argparse
import csv
import json
import math
import os
import sys

# ---- the study's numbers (the paper: Fig. 3, Tables 1 and 2, Sect. 3) ----
STUDY = {
    "friction_angle_deg": 29.0,
    "porosity": 0.36, "porosity_tol": 0.01,
    "spheres": 20000,
    "ss_lode_deg": [22.0, 30.0],
    "Sr_tx": {"10_10": 8.7, "10_50": 1.0, "10_100": 0.32, "10_300": 0.046, "5_100": 0.32, "5_300": 0.045},
    "Sr_ss": {"10": 10.1, "50": 1.2, "100": 0.37, "300": 0.054},
    "pendular_Sr_max_percent": 20.0,
}
CRITERIA = ("none", "mohr_coulomb", "matsuoka_nakai", "lade_duncan")
CRIT_NAME = {"none": "uncorrected", "mohr_coulomb": "Mohr-Coulomb", "matsuoka_nakai": "Matsuoka-Nakai",
             "lade_duncan": "Lade-Duncan"}
MEASURES = ("stress", "effective", "effective_M")
MEASURE_NAME = {"stress": "total", "effective": "σ + sχ + B (study)", "effective_M": "σ + sχ + B + M"}
# tolerances of the checks (absolute; see report.md "Checks")
TOL = {"phi_deg": 1.0, "path_offset": 0.05, "case_offset": 0.10, "Sr_ratio": 0.20,
       "Sr_10_50": 0.10, "dev_Pa": 20.0, "window": 0.2, "start_window": 0.1, "overlap_f": 0.05}
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262,
        10: 2.228, 15: 2.131, 20: 2.086, 30: 2.042}


def t975(df):
    if df <= 0:
        return float("nan")
    return T975.get(df) or T975[max(k for k in T975 if k <= df)]


def stats(v):
    """mean, 95 % half-width (NaN for one value), n, the values."""
    v = [x for x in v if x is not None and math.isfinite(x)]
    n = len(v)
    if n == 0:
        return {"mean": None, "ci95": None, "n": 0, "values": []}
    m = sum(v) / n
    hw = t975(n - 1) * math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1) / n) if n > 1 else None
    return {"mean": m, "ci95": hw, "n": n, "values": v}


def fmt_stat(s, d=3, scale=1.0, unit="", sign=False):
    """'mean ± ci95' of a stats() entry with d decimals ('–' if missing; no ± for one seed)."""
    if not s or s["mean"] is None:
        return "–"
    f = f"{{:{'+' if sign else ''}.{d}f}}"
    if s["ci95"] is None:
        return f.format(s["mean"] * scale) + unit
    return f.format(s["mean"] * scale) + f" ± {s['ci95'] * scale:.{d}f}" + unit


def invariants(t):
    """p, q, theta [rad] of a symmetric tensor (xx, yy, zz, xy, xz, yz) (figures only)."""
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


def tensor(r, prefix):
    return tuple(r[prefix + "_" + k] for k in ("xx", "yy", "zz", "xy", "xz", "yz"))


def phi_of_ratio(eta):
    return math.degrees(math.asin(3 * eta / (6 + eta)))


def ratio_of_phi(phi_deg):
    s = math.sin(math.radians(phi_deg))
    return 6 * s / (3 - s)


# results.json keys -> the names to look up in used.prm, newest first: some
# entries were renamed (docs/architecture.md, "One vocabulary"), and an
# older run's used.prm has the older name
NAMES = {"Packing/Pressure": ("Packing/Packing pressure", "Packing/Pressure"),
         "Material/Inter-particle friction angle": ("Material/Inter-particle friction angle",
                                                    "Material/Friction angle")}


def prm_entry(prm, key):
    """The value of results.json's `key` in a used.prm of any version."""
    for name in NAMES.get(key, (key,)):
        if name in prm:
            return prm[name]
    return None


def used_prm(path):
    """'Subsection/Entry' -> value of a deal.II used.prm."""
    out, sec = {}, []
    for line in open(path):
        t = line.split("#")[0].strip()
        if t.startswith("subsection "):
            sec.append(t[len("subsection "):].strip())
        elif t == "end" and sec:
            sec.pop()
        elif t.startswith("set "):
            k, _, v = t[4:].partition("=")
            out["/".join(sec + [k.strip()])] = v.strip()
    return out


def strain_of(r, path):
    return r["eps_yy"] if path == "triaxial" else abs(2.0 * r["eps_xy"])


def window(rows, path, lo, hi):
    """Rows whose path strain lies in [lo, hi] of the last row's strain."""
    e_end = strain_of(rows[-1], path)
    return [r for r in rows if lo * e_end <= strain_of(r, path) <= hi * e_end + 1e-15]


def wmean(rows, f):
    return sum(f(r) for r in rows) / len(rows) if rows else float("nan")


def read_run(run):
    cases = []
    with open(os.path.join(run, "cases.txt")) as f:
        for line in f:
            if line.strip():
                # a sixth field marks a bias case (run.sh: eff:W or fab:W, W its wet case;
                # its confinement "eff" is read from its summary below)
                n, path, bnd, conf, suc, *ref = line.split()
                cases.append(dict(name=n, path=path, boundary=bnd, conf=float("nan") if conf == "eff" else float(conf),
                                  suction=float(suc), ref=ref[0] if ref else None))
    for c in cases:
        d = os.path.join(run, "cases", c["name"])
        with open(os.path.join(d, "summary.json")) as f:
            c["summary"] = json.load(f)
        if "lode_limit_states" not in c["summary"]:
            sys.exit(f"report.py: {d}/summary.json has no lode_limit_states (an older rve: rerun the case)")
        with open(os.path.join(d, "history.csv")) as f:
            c["rows"] = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(l for l in f if l[:1] != "#")]
        try:
            c["cpu"] = float(open(os.path.join(d, "cpu_s")).read())
        except (OSError, ValueError):
            c["cpu"] = float("nan")
        for extra in ("confinement", "distant"):
            f = os.path.join(d, extra + ".json")
            if os.path.exists(f):
                with open(f) as fh:
                    c[extra] = json.load(fh)
        if c["ref"]:
            c["conf"] = c["summary"]["confining_pressure"]
            if c["ref"].startswith("fab:"):
                # the CPU time of its wet consolidation (run.sh: RUN/prep/W)
                try:
                    c["cpu"] += float(open(os.path.join(run, "prep", c["ref"][4:], "cpu_s")).read())
                except (OSError, ValueError):
                    c["cpu"] = float("nan")
    with open(os.path.join(run, "packing", "summary.json")) as f:
        pack = json.load(f)
    # the bias cases stay out of every study table and of the dry envelope
    pack["bias_cases"] = [c for c in cases if c["ref"]]
    cases = [c for c in cases if not c["ref"]]
    info = {}
    try:
        for line in open(os.path.join(run, "run_info.txt")):
            k, _, v = line.strip().partition(" ")
            info[k] = v
    except OSError:
        pass
    try:
        pack["cpu"] = float(open(os.path.join(run, "packing", "cpu_s")).read())
    except (OSError, ValueError):
        pack["cpu"] = float("nan")
    return cases, pack, info


def ls_of(c, measure, crit):
    """Limit state of case c (rve summary): dict friction_angle_deg, stress_ratio_tc, p, q, theta_deg, row.
    Triaxial paths are read uncorrected (see the module doc)."""
    use = "none" if c["path"] == "triaxial" else crit
    return c["summary"]["lode_limit_states"][measure][use]


def analyse(cases, pack):
    """Per-seed numbers: a flat dict 'key' -> float."""
    S = {}
    dry = [c for c in cases if c["suction"] == 0]
    wet = [c for c in cases if c["suction"] > 0]
    tx = [c for c in dry if c["path"] == "triaxial"]
    # the dry envelope per criterion: q_TC = M p through the origin, all dry states
    for crit in CRITERIA:
        pts = [(ls_of(c, "stress", crit)["p"], ls_of(c, "stress", crit)["stress_ratio_tc"]) for c in dry]
        M = sum(p * p * e for p, e in pts) / sum(p * p for p, _ in pts)
        S[f"env/{crit}/M"] = M
        S[f"env/{crit}/phi_deg"] = phi_of_ratio(M)
        S[f"env/{crit}/dry_rms"] = math.sqrt(sum((e / M - 1) ** 2 for _, e in pts) / len(pts))
        for key in (("triaxial", "periodic"), ("triaxial", "walls"), ("simple_shear", "periodic")):
            v = [ls_of(c, "stress", crit)["stress_ratio_tc"] for c in dry if (c["path"], c["boundary"]) == key]
            if v:
                S[f"dry_path/{crit}/{key[0]}_{key[1]}/eta"] = sum(v) / len(v)
                S[f"dry_path/{crit}/{key[0]}_{key[1]}/offset"] = sum(v) / len(v) / M - 1
    pts = [(ls_of(c, "stress", "none")["p"], ls_of(c, "stress", "none")["stress_ratio_tc"]) for c in tx]
    S["tx/phi_deg"] = phi_of_ratio(sum(p * p * e for p, e in pts) / sum(p * p for p, _ in pts))
    ptx = [c for c in tx if c["boundary"] == "periodic"]
    if ptx:
        pts = [(ls_of(c, "stress", "none")["p"], ls_of(c, "stress", "none")["stress_ratio_tc"]) for c in ptx]
        S["tx_periodic/phi_deg"] = phi_of_ratio(sum(p * p * e for p, e in pts) / sum(p * p for p, _ in pts))
    # the triaxial line alone (the study's reference for the simple-shear correction)
    Mtx = ratio_of_phi(S["tx/phi_deg"])
    for c in dry:
        n = c["name"]
        for crit in CRITERIA:
            l = c["summary"]["lode_limit_states"]["stress"][crit]
            S[f"case/{n}/dry/{crit}/phi_deg"] = l["friction_angle_deg"]
            S[f"case/{n}/dry/{crit}/eta"] = l["stress_ratio_tc"]
            S[f"case/{n}/dry/{crit}/theta_deg"] = l["theta_deg"]
            S[f"case/{n}/dry/{crit}/p"] = l["p"]
            S[f"case/{n}/dry/{crit}/q"] = l["q"]
            S[f"case/{n}/dry/{crit}/offset_tx"] = l["stress_ratio_tc"] / Mtx - 1
    for crit in CRITERIA:
        v = [S[f"case/{c['name']}/dry/{crit}/offset_tx"] for c in dry if c["path"] == "simple_shear"]
        if v:
            S[f"ss_dry_offset_tx/{crit}"] = sum(v) / len(v)
    # wet limit states: signed offsets from the envelope and from the dry states of the same path
    for c in wet:
        n = c["name"]
        r0 = c["rows"][0]
        S[f"case/{n}/Sr0"] = 100 * r0["Sr"]
        S[f"case/{n}/bridges0"] = r0["bridges"]
        S[f"case/{n}/distant0"] = r0["distant_bridges"]
        S[f"case/{n}/overlaps0"] = r0["overlapping_menisci"]
        S[f"case/{n}/overlaps_max"] = max(r["overlapping_menisci"] for r in c["rows"])
        S[f"case/{n}/overlap_per_bridge0"] = r0["overlapping_menisci"] / max(r0["bridges"], 1)
        for crit in CRITERIA:
            M = S[f"env/{crit}/M"]
            dp = S.get(f"dry_path/{crit}/{c['path']}_{c['boundary']}/eta")
            for m in MEASURES:
                l = ls_of(c, m, crit)
                S[f"case/{n}/{m}/{crit}/offset"] = l["stress_ratio_tc"] / M - 1
                S[f"case/{n}/{m}/{crit}/phi_deg"] = l["friction_angle_deg"]
                if dp:
                    S[f"case/{n}/{m}/{crit}/offset_path"] = l["stress_ratio_tc"] / dp - 1
                S[f"case/{n}/{m}/{crit}/p"] = l["p"]
                S[f"case/{n}/{m}/{crit}/q_tc"] = l["stress_ratio_tc"] * l["p"]
        # the pendular check: the overlapping menisci's double count, bounded as
        # f = overlaps / (2 bridges) of the liquid (each overlap at most half of
        # each of its two bridges, bridges of mean volume), applied to the
        # capillary stress s chi + B at the effective limit state
        f = min(1.0, r0["overlapping_menisci"] / (2.0 * max(r0["bridges"], 1)))
        S[f"case/{n}/overlap_bound"] = f
        k = c["summary"]["lode_limit_states"]["effective"]["none" if c["path"] == "triaxial" else "lade_duncan"]["row"]
        r = c["rows"][k]
        tot, cap = tensor(r, "sigtot"), tuple(a + b for a, b in zip(tensor(r, "schi"), tensor(r, "B")))
        for lab, g in (("eff", 1.0), ("eff_reduced", 1.0 - f)):
            p, q, th = invariants(tuple(t + g * x for t, x in zip(tot, cap)))
            S[f"case/{n}/overlap/{lab}_eta"] = q / p  # theta is the same path's: compare the two
        S[f"case/{n}/overlap/eta_change"] = S[f"case/{n}/overlap/eff_reduced_eta"] / S[f"case/{n}/overlap/eff_eta"] - 1
        S[f"case/{n}/overlap/Sr_bound_percent"] = 100 * r0["Sr"] * f
        # window means (the trends): the last 20 % of the path's strain, and the first 10 %
        end = window(c["rows"], c["path"], 1 - TOL["window"], 1.0)
        start = window(c["rows"], c["path"], 0.0, TOL["start_window"])
        for col in ("schi_dyx", "B_dyx", "schi_p", "M_p", "sigeff_p", "sigtot_p", "M_dyx"):
            S[f"case/{n}/end/{col}"] = wmean(end, lambda r: r[col])
            S[f"case/{n}/start/{col}"] = wmean(start, lambda r: r[col])
        S[f"case/{n}/end/cap_dyx"] = wmean(end, lambda r: r["schi_dyx"] + r["B_dyx"])
        S[f"case/{n}/end/sigtot_dyx"] = wmean(end, lambda r: r["sigtot_dyx"])
        for w in ("start", "end"):
            S[f"case/{n}/{w}/M_over_schi"] = S[f"case/{n}/{w}/M_p"] / S[f"case/{n}/{w}/schi_p"]
            S[f"case/{n}/{w}/M_over_peff"] = S[f"case/{n}/{w}/M_p"] / S[f"case/{n}/{w}/sigeff_p"]
        rl = c["rows"][k]
        S[f"case/{n}/ls/M_over_schi"] = rl["M_p"] / rl["schi_p"]
        S[f"case/{n}/ls/M_over_peff"] = rl["M_p"] / rl["sigeff_p"]
        S[f"case/{n}/ls/schi_p"] = rl["schi_p"]
        S[f"case/{n}/ls/M_p"] = rl["M_p"]
        S[f"case/{n}/ls/sigeff_p"] = rl["sigeff_p"]
    # signed bias per path group of the wet effective states
    groups = {"wall triaxial 10 kPa": lambda c: c["path"] == "triaxial" and c["conf"] == 10e3,
              "wall triaxial 5 kPa": lambda c: c["path"] == "triaxial" and c["conf"] == 5e3,
              "periodic simple shear 10 kPa": lambda c: c["path"] == "simple_shear"}
    def offsets(cs, m, crit, kind):
        v = [S.get(f"case/{c['name']}/{m}/{crit}/{kind}") for c in cs]
        return [x for x in v if x is not None]

    for crit in CRITERIA:
        for m in MEASURES:
            for kind in ("offset", "offset_path"):
                for g, sel in groups.items():
                    v = offsets([c for c in wet if sel(c)], m, crit, kind)
                    if v:
                        S[f"bias/{g}/{m}/{crit}/{kind}"] = sum(v) / len(v)
                v = offsets(wet, m, crit, kind)
                if v:
                    S[f"rms/{m}/{crit}/{kind}"] = math.sqrt(sum(x * x for x in v) / len(v))
    # wall box
    wb = [c["summary"]["wall_box"] for c in cases if c["summary"].get("wall_box")]
    if wb:
        b = wb[0]
        S["wall_box/porosity"] = b["porosity"]
        if b.get("core_porosity") is not None:
            S["wall_box/core_porosity"] = b["core_porosity"]
            V = b["lengths"][0] * b["lengths"][1] * b["lengths"][2]
            Vc = 1.0
            for L in b["lengths"]:
                Vc *= max(L - 2 * b["core_inset"], 0.0)
            if V > Vc:
                S["wall_box/layer_porosity"] = (b["porosity"] * V - b["core_porosity"] * Vc) / (V - Vc)
            S["wall_box/core_volume_share"] = Vc / V
    gen = pack.get("generation", {})
    S["packing/porosity"] = gen.get("porosity")
    S["packing/coordination"] = gen.get("coordination")
    S["packing/friction"] = gen.get("friction_during_compression")
    S["packing/pressure"] = gen.get("pressure")
    S["time/wall_s"] = pack.get("wall_time", 0.0) + sum(c["summary"]["wall_time"] for c in cases)
    S["time/cpu_cases_s"] = sum(c["cpu"] for c in cases)
    S["time/cpu_packing_s"] = pack.get("cpu", float("nan"))
    S["time/cpu_dry_s"] = sum(c["cpu"] for c in dry)
    S["time/cpu_wet_s"] = sum(c["cpu"] for c in wet)
    if pack["bias_cases"]:
        S["time/cpu_bias_s"] = sum(c["cpu"] for c in pack["bias_cases"])
    S["time/cpu_total_s"] = S["time/cpu_cases_s"] + S["time/cpu_packing_s"]
    # the wall box's S_r against the periodic cell's at the same suction and
    # confinement, and what the bridges per void volume predict for it
    # (S_r = liquid / void; the liquid per bridge taken equal in both)
    per = {c["suction"]: c for c in wet if c["path"] == "simple_shear" and c["conf"] == 10e3}
    nper = next((c["summary"]["initial_porosity"] for c in cases if c["boundary"] == "periodic"), None)
    for c in wet:
        if c["boundary"] != "walls" or c["conf"] != 10e3 or c["suction"] not in per or nper is None:
            continue
        q = per[c["suction"]]
        nb = c["summary"]["porosity_after_consolidation"]
        npq = q["summary"]["porosity_after_consolidation"]
        S[f"case/{c['name']}/Sr_over_periodic"] = c["rows"][0]["Sr"] / q["rows"][0]["Sr"]
        # bridges per void volume, V_void = n V = n V_s / (1 - n), V_s the same
        S[f"case/{c['name']}/bridges_per_void_over_periodic"] = (
            (c["rows"][0]["bridges"] * (1 - nb) / nb) / (q["rows"][0]["bridges"] * (1 - npq) / npq))
    analyse_bias(S, cases, pack["bias_cases"])
    return {k: v for k, v in S.items() if v is not None}


BIAS_GROUPS = {"wall triaxial 10 kPa": lambda c: c["path"] == "triaxial" and c["conf"] == 10e3,
               "wall triaxial 5 kPa": lambda c: c["path"] == "triaxial" and c["conf"] == 5e3,
               "periodic simple shear 10 kPa": lambda c: c["path"] == "simple_shear"}
# what a wet effective state is set against: the report's own-path mean; the
# dry case of the same path at the same total confinement; the dry case at
# the wet case's effective confinement (eff_W); the same from W's wet fabric (fab_W)
BIAS_REFS = ("own_path", "same_total", "eff", "fab")


def analyse_bias(S, cases, bias):
    """Where the signed bias comes from (run.sh bias cases): per wet case W and
    per path group, the offset q_TC/(M p) - 1 of W's effective limit state
    (triaxial uncorrected, simple shear Lade-Duncan, as the bias table) from
    each reference of BIAS_REFS, their differences (the parts explained), the
    effective confinement, the coordination at the start of loading and the
    distant bridges at the limit state."""
    crit = "lade_duncan"
    by_ref = {c["ref"]: c for c in bias}
    wet = [c for c in cases if c["suction"] > 0]
    dry = [c for c in cases if c["suction"] == 0]
    eta = lambda c, m: ls_of(c, m, crit)["stress_ratio_tc"]  # noqa: E731
    for c in wet:
        n = c["name"]
        b = f"bias_case/{n}"
        ew = eta(c, "effective")
        if f"case/{n}/effective/{crit}/offset_path" in S:
            S[f"{b}/offset/own_path"] = S[f"case/{n}/effective/{crit}/offset_path"]
        same = [d for d in dry if (d["path"], d["boundary"], d["conf"]) == (c["path"], c["boundary"], c["conf"])]
        refs = {"same_total": same[0] if same else None, "eff": by_ref.get("eff:" + n), "fab": by_ref.get("fab:" + n)}
        for k, d in refs.items():
            if d is None:
                continue
            S[f"{b}/offset/{k}"] = ew / eta(d, "stress") - 1
            S[f"{b}/coordination0/{k}"] = d["rows"][0]["coordination"]
            S[f"{b}/porosity0/{k}"] = d["summary"]["porosity_after_consolidation"]
        S[f"{b}/conf_Pa"] = c["conf"]
        S[f"{b}/coordination0/wet"] = c["rows"][0]["coordination"]
        S[f"{b}/porosity0/wet"] = c["summary"]["porosity_after_consolidation"]
        e = refs["eff"]
        if e is not None and e.get("confinement"):
            S[f"{b}/conf_eff_ls_Pa"] = e["confinement"]["limit_state_Pa"]
            S[f"{b}/conf_eff_start_Pa"] = e["confinement"]["start_Pa"]
        if c.get("distant"):
            for k in ("bridges", "distant_bridges", "distant_count_share", "distant_force_share",
                      "distant_stress_p_share", "distant_stress_dev_share", "distant_p_over_peff",
                      "distant_dev_over_qeff"):
                S[f"{b}/distant/{k}"] = c["distant"][k]
            # first-order bound on what their stress can do to q/p: |dp|/p' + |dq|/q'
            S[f"{b}/distant/eta_bound"] = c["distant"]["distant_p_over_peff"] + abs(c["distant"]["distant_dev_over_qeff"])
        if f"{b}/offset/same_total" in S and f"{b}/offset/eff" in S:
            S[f"{b}/part/confinement"] = S[f"{b}/offset/same_total"] - S[f"{b}/offset/eff"]
        if f"{b}/offset/eff" in S and f"{b}/offset/fab" in S:
            S[f"{b}/part/fabric"] = S[f"{b}/offset/eff"] - S[f"{b}/offset/fab"]
    keys = sorted({k.split("/", 2)[2] for k in S if k.startswith("bias_case/")})
    for g, sel in BIAS_GROUPS.items():
        cs = [c for c in wet if sel(c)]
        for k in keys:
            v = [S[f"bias_case/{c['name']}/{k}"] for c in cs if f"bias_case/{c['name']}/{k}" in S]
            if v and len(v) == len(cs):
                S[f"bias_group/{g}/{k}"] = sum(v) / len(v)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--run", required=True, action="append", help="run directory of one seed (repeat)")
    ap.add_argument("--docs", required=True)
    ap.add_argument("--mode", default="default")
    ap.add_argument("--compare", help="results.json of a larger run, set beside this one")
    a = ap.parse_args()
    os.makedirs(a.docs, exist_ok=True)

    runs = [read_run(r) for r in a.run]
    cases0, pack0, info0 = runs[0]
    per_seed = [analyse(c, p) for c, p, _ in runs]
    keys = sorted(set().union(*per_seed))
    agg = {k: stats([s.get(k) for s in per_seed]) for k in keys}
    names = [c["name"] for c in cases0]
    for cs, _, _ in runs[1:]:
        if [c["name"] for c in cs] != names:
            sys.exit("report.py: the runs have different case lists")
    dry = [c for c in cases0 if c["suction"] == 0]
    wet = [c for c in cases0 if c["suction"] > 0]
    prm = used_prm(os.path.join(a.run[0], "cases", cases0[0]["name"], "used.prm"))
    nsph = cases0[0]["summary"]["spheres"]
    seeds = [int(i.get("seed", k + 1)) if i.get("seed", "").isdigit() else k + 1 for k, (_, _, i) in enumerate(runs)]

    def num(key, name=None):
        s = agg.get(key)
        return s["mean"] if s else None

    # ---- checks: every one judged on seed means, with an absolute tolerance ----
    checks = []

    def check(name, ok, detail, why):
        checks.append({"name": name, "pass": bool(ok), "detail": detail, "tolerance": why})

    def pm(key, d=3, scale=1.0, unit=""):
        return fmt_stat(agg.get(key), d, scale, unit)

    def pmf(key):
        return fmt_stat(agg.get(key), 3, sign=True)

    phi = num("tx/phi_deg")
    check("dry friction angle of the triaxial limit states = 29° (study Fig. 3)",
          abs(phi - STUDY["friction_angle_deg"]) <= TOL["phi_deg"], pm("tx/phi_deg", 2, unit="°"),
          f"|mean − 29°| ≤ {TOL['phi_deg']:g}° (the study gives 29° to the degree)")
    for crit in CRITERIA[1:]:
        k = f"ss_dry_offset_tx/{crit}"
        if k in agg:
            check(f"dry simple shear on the triaxial line after the {CRIT_NAME[crit]} correction (study Fig. 3)",
                  abs(num(k)) <= TOL["path_offset"], pmf(k),
                  f"|mean of q_TC/(M_TX p) − 1| ≤ {TOL['path_offset']:g}")
    # S_r against the tables
    sr_study = {}
    for c in wet:
        key = (f"{c['conf'] / 1e3:g}_{c['suction'] / 1e3:g}" if c["path"] == "triaxial" else f"{c['suction'] / 1e3:g}")
        ref = (STUDY["Sr_tx"] if c["path"] == "triaxial" else STUDY["Sr_ss"]).get(key)
        sr_study[c["name"]] = ref
    for path, lab in (("triaxial", "wall triaxial (Table 1)"), ("simple_shear", "periodic simple shear (Table 2)")):
        cs = [c for c in wet if c["path"] == path and sr_study.get(c["name"])]
        if cs:
            r = [num(f"case/{c['name']}/Sr0") / sr_study[c["name"]] for c in cs]
            check(f"initial S_r of the {lab} within {100 * TOL['Sr_ratio']:.0f} % of the study",
                  all(abs(x - 1) <= TOL["Sr_ratio"] for x in r),
                  "ours/study " + ", ".join(f"{x:.2f}" for x in r), f"|ours/study − 1| ≤ {TOL['Sr_ratio']:g} in every case")
        lo = [c for c in cs if c["suction"] == 10e3 and c["conf"] == 10e3]
        hi = [c for c in cs if c["suction"] == 50e3 and c["conf"] == 10e3]
        if lo and hi:
            ours = num(f"case/{lo[0]['name']}/Sr0") / num(f"case/{hi[0]['name']}/Sr0")
            ref = sr_study[lo[0]["name"]] / sr_study[hi[0]["name"]]
            check(f"{lab}: S_r(10 kPa)/S_r(50 kPa) as the study's {ref:.3g}", abs(ours / ref - 1) <= TOL["Sr_10_50"],
                  f"{ours:.3g}", f"|ours/study − 1| ≤ {TOL['Sr_10_50']:g} (the shape of the bridge volume law)")
    for gname, sel in (("wall triaxial 10 kPa", lambda c: c["path"] == "triaxial" and c["conf"] == 10e3),
                       ("periodic simple shear 10 kPa", lambda c: c["path"] == "simple_shear")):
        g = sorted([c for c in wet if sel(c)], key=lambda c: c["suction"])
        if len(g) < 2:
            continue
        tol = TOL["dev_Pa"]

        def steps(col, sign):
            v = [abs(num(f"case/{c['name']}/end/{col}")) for c in g]
            return v, all(sign * (b - a) > tol for a, b in zip(v, v[1:]))
        v, ok = steps("cap_dyx", +1)
        check(f"{gname}: |deviatoric capillary stress s·χ + B| grows with suction (study Fig. 6)", ok,
              ", ".join(f"{x:.0f}" for x in v) + " Pa",
              f"each step > {tol:g} Pa, means over the last {100 * TOL['window']:.0f} % of the strain")
        v, ok = steps("schi_dyx", +1)
        check(f"{gname}: |deviatoric s·χ| grows with suction (study Figs. 7, 9)", ok,
              ", ".join(f"{x:.0f}" for x in v) + " Pa", f"each step > {tol:g} Pa, same window")
        v, ok = steps("B_dyx", -1)
        check(f"{gname}: |deviatoric B| falls with suction (study Figs. 8, 10)", ok,
              ", ".join(f"{x:.0f}" for x in v) + " Pa", f"each step < −{tol:g} Pa, same window")
        s_lo, s_hi = g[0], g[-1]
        b_lo, x_lo = abs(num(f"case/{s_lo['name']}/end/B_dyx")), abs(num(f"case/{s_lo['name']}/end/schi_dyx"))
        b_hi, x_hi = abs(num(f"case/{s_hi['name']}/end/B_dyx")), abs(num(f"case/{s_hi['name']}/end/schi_dyx"))
        check(f"{gname}: B is the main deviatoric capillary term at the lowest suction (study Sect. 3.3)",
              b_lo - x_lo > tol, f"|B| {b_lo:.0f} Pa vs |s·χ| {x_lo:.0f} Pa at {s_lo['suction'] / 1e3:g} kPa",
              f"|B| − |s·χ| > {tol:g} Pa, same window")
        check(f"{gname}: s·χ is the main deviatoric capillary term at the highest suction (study Sect. 3.3)",
              x_hi - b_hi > tol, f"|s·χ| {x_hi:.0f} Pa vs |B| {b_hi:.0f} Pa at {s_hi['suction'] / 1e3:g} kPa",
              f"|s·χ| − |B| > {tol:g} Pa, same window")
    groups = ("wall triaxial 10 kPa", "wall triaxial 5 kPa", "periodic simple shear 10 kPa")
    for crit in CRITERIA[1:]:
        ks = [f"bias/{g}/effective/{crit}/offset" for g in groups if f"bias/{g}/effective/{crit}/offset" in agg]
        if not ks:
            continue
        each = [num(f"case/{c['name']}/effective/{crit}/offset") for c in wet]
        check(f"effective limit states (σ + sχ + B) on the one dry envelope, {CRIT_NAME[crit]} correction of simple "
              "shear (study Fig. 11)",
              all(abs(num(k)) <= TOL["path_offset"] for k in ks) and all(abs(x) <= TOL["case_offset"] for x in each),
              "path means " + "; ".join(f"{k.split('/')[1]} {pmf(k)}" for k in ks)
              + f"; cases {min(each):+.3f} to {max(each):+.3f}",
              f"|path mean| ≤ {TOL['path_offset']:g} and every case within ±{TOL['case_offset']:g}")

    # ---- results.json: every number the report quotes ----
    wb0 = next((c["summary"]["wall_box"] for c in cases0 if c["summary"].get("wall_box")), None)
    # the box edge in D50 from its measured lengths (uniform in D: mean = median)
    d50 = float(prm.get("Packing/D50", "nan"))
    box_d = (wb0["lengths"][0] * wb0["lengths"][1] * wb0["lengths"][2]) ** (1 / 3) / d50 if wb0 else None
    box_d_study = box_d * (STUDY["spheres"] / nsph) ** (1 / 3) if box_d else None
    res = {
        "spheres": nsph, "seeds": seeds, "mode": a.mode, "processor": info0.get("cpu"),
        "parameters": {k: prm_entry(prm, k) for k in (
            "Packing/D50", "Packing/Size ratio", "Packing/Pressure", "Packing/Target porosity", "Material/Density",
            "Material/Young modulus", "Material/Stiffness ratio", "Material/Inter-particle friction angle", "Material/Damping",
            "Loading/Inertial number", "Capillary bridges/Surface tension", "Capillary bridges/Contact angle",
            "Capillary bridges/Model", "Cell/Wall compaction friction")},
        "study": STUDY, "tolerances": TOL,
        "stats": agg,
        "checks": checks,
        "cases": [{k: c[k] for k in ("name", "path", "boundary", "conf", "suction")} for c in cases0],
        # run.sh's bias cases (seed 1's confinement; each seed's is in stats: bias_case/W/conf_eff_ls_Pa)
        "bias_cases": [{k: c[k] for k in ("name", "path", "boundary", "conf", "ref")} for c in pack0["bias_cases"]],
        "Sr_study": sr_study,
        "wall_box_width_diameters": box_d, "wall_box_width_diameters_study": box_d_study,
        "wall_layer_weight_ratio_to_study": box_d_study / box_d if box_d else None,
        # the run conditions of each seed's last run.sh call (its times are in stats: time/*)
        "run_info": [{k: v for k, v in i.items() if k in ("cpu", "cores", "nice", "loadavg_start", "loadavg_end")}
                     for _, _, i in runs],
        # the keys of the former single-seed results.json (means), for --compare and the smoke test
        "friction_angle_deg": num("env/mohr_coulomb/phi_deg"), "friction_angle_tx_deg": num("tx/phi_deg"),
        "dry_rms": num("env/mohr_coulomb/dry_rms"),
        "rms_total": num("rms/stress/mohr_coulomb/offset"), "rms_eff": num("rms/effective/mohr_coulomb/offset"),
        "rms_effM": num("rms/effective_M/mohr_coulomb/offset"),
        "initial_Sr_percent": {c["name"]: num(f"case/{c['name']}/Sr0") for c in wet},
        "wall_time_s": num("time/wall_s"), "cpu_time_cases_s": num("time/cpu_cases_s"),
        "wall_box_porosity": num("wall_box/porosity"), "wall_box_core_porosity": num("wall_box/core_porosity"),
    }
    # D50 by number (the generator: diameters uniform in D between d_min and
    # r d_min, D50 their median by number) or by mass (median of the mass
    # distribution, mass ~ D^3: D50_mass^4 = d_min^4 (1 + r^4)/2)
    r_ = float(prm.get("Packing/Size ratio", "nan"))
    dmin = 2 * d50 / (1 + r_)
    d50_mass = dmin * ((1 + r_ ** 4) / 2) ** 0.25
    # the signed bias explained (report "Where the signed bias comes from"): each
    # part (a difference of two offsets, paired per seed) over the offset from
    # the dry case at the same total confinement; the interval is the part's
    # (the denominator's own scatter not propagated)
    res["bias_origin"] = {}
    for gname in BIAS_GROUPS:
        tot = agg.get(f"bias_group/{gname}/offset/same_total")
        if not tot or tot["mean"] in (None, 0):
            continue
        o = {}
        for part in ("confinement", "fabric"):
            s = agg.get(f"bias_group/{gname}/part/{part}")
            if s and s["mean"] is not None:
                o[part] = {"fraction": s["mean"] / tot["mean"],
                           "ci95": s["ci95"] / abs(tot["mean"]) if s["ci95"] is not None else None}
        s = agg.get(f"bias_group/{gname}/distant/eta_bound")
        if s and s["mean"] is not None:
            o["distant_bound"] = {"fraction": s["mean"] / tot["mean"],
                                  "ci95": s["ci95"] / abs(tot["mean"]) if s["ci95"] is not None else None}
        res["bias_origin"][gname] = o
    res["d50_reading"] = {"by_number_m": d50, "mass_median_of_our_packing_m": d50_mass,
                          "number_median_if_mass_meant_m": d50 * d50 / d50_mass,
                          "scale_if_mass_meant": d50 / d50_mass}
    # what the mass reading gives for S_r: ours at k s, log-log interpolation
    # (extrapolation beyond our lowest suction with its first slope)
    k_ = res["d50_reading"]["scale_if_mass_meant"]
    mass_sr = {}
    for c in wet:
        same = sorted([x for x in wet if (x["path"], x["boundary"], x["conf"]) == (c["path"], c["boundary"], c["conf"])],
                      key=lambda x: x["suction"])
        if len(same) < 2:
            continue
        ls_ = [math.log(x["suction"]) for x in same]
        lv = [math.log(num(f"case/{x['name']}/Sr0")) for x in same]
        t = math.log(k_ * c["suction"])
        j = max(0, min(len(ls_) - 2, next((i for i in range(len(ls_) - 1) if t <= ls_[i + 1]), len(ls_) - 2)))
        mass_sr[c["name"]] = math.exp(lv[j] + (lv[j + 1] - lv[j]) * (t - ls_[j]) / (ls_[j + 1] - ls_[j]))
    res["d50_reading"]["Sr0_percent_if_mass_meant"] = mass_sr
    fit = {}
    for path, lab in (("triaxial", "Table 1 (wall box)"), ("simple_shear", "Table 2 (periodic)")):
        ns_ = [c["name"] for c in wet if c["path"] == path and sr_study.get(c["name"]) and c["name"] in mass_sr]
        if ns_:
            rl = lambda v: math.sqrt(sum(x * x for x in v) / len(v))  # noqa: E731
            fit[lab] = {"number": rl([math.log(num(f"case/{n}/Sr0") / sr_study[n]) for n in ns_]),
                        "mass": rl([math.log(mass_sr[n] / sr_study[n]) for n in ns_])}
    res["d50_reading"]["fit"] = fit
    # calibration sentence: the seed-1 periodic triaxial at 10 kPa is the calibration run
    cal = next((c for c in cases0 if c["name"] == "tx_p_10"), None)
    if cal:
        l = cal["summary"]["lode_limit_states"]["stress"]["none"]
        res["calibration"] = {"case": "tx_p_10", "seed": seeds[0], "q_over_p": l["stress_ratio_tc"], "conf": cal["conf"],
                              "friction_angle_deg": l["friction_angle_deg"]}
    cmp_res = None
    if a.compare:
        with open(a.compare) as f:
            cmp_res = json.load(f)
    # the figures come next; they add their names to res["figures"]
    res["figures"] = []
    figures(a.docs, runs, per_seed, agg, res)
    tmp = os.path.join(a.docs, "results.json.tmp")
    with open(tmp, "w") as f:
        json.dump(res, f, indent=1)
    os.replace(tmp, os.path.join(a.docs, "results.json"))
    # the report is written from results.json as read back
    with open(os.path.join(a.docs, "results.json")) as f:
        R = json.load(f)
    write_report(a, R, cases0, cmp_res)
    return 0


def figures(docs, runs, per_seed, agg, res):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    kpa = 1e-3
    cases0 = runs[0][0]
    dry = [c for c in cases0 if c["suction"] == 0]
    wet = [c for c in cases0 if c["suction"] > 0]

    def save(fig, name, caption):
        fig.tight_layout()
        fig.savefig(os.path.join(docs, name + ".tmp.png"), dpi=110)
        os.replace(os.path.join(docs, name + ".tmp.png"), os.path.join(docs, name + ".png"))
        plt.close(fig)
        res["figures"].append({"file": name + ".png", "caption": caption})

    # Fig. 3: dry limit states of every seed, the three corrections of simple shear
    fig, ax = plt.subplots(figsize=(6, 4.4))
    M = agg["env/none/M"]["mean"]
    Mtx = ratio_of_phi(agg["tx/phi_deg"]["mean"])
    pmax = max(c["summary"]["lode_limit_states"]["stress"]["none"]["p"] for cs, _, _ in runs for c in cs if c["suction"] == 0) * 1.15
    ax.plot([0, pmax * kpa], [0, Mtx * pmax * kpa], "k-", lw=1, label=f"triaxial line φ = {agg['tx/phi_deg']['mean']:.1f}°")
    marks = {"none": ("^", "none", "simple shear, uncorrected"), "mohr_coulomb": ("v", None, "simple shear, Mohr-Coulomb"),
             "matsuoka_nakai": ("D", None, "simple shear, Matsuoka-Nakai"), "lade_duncan": ("s", None, "simple shear, Lade-Duncan")}
    first = True
    for cs, _, _ in runs:
        for key, mk, lab in ((("triaxial", "periodic"), "o", "periodic triaxial"), (("triaxial", "walls"), "s", "wall triaxial")):
            v = [c for c in cs if (c["path"], c["boundary"]) == key and c["suction"] == 0]
            ax.plot([ls_of(c, "stress", "none")["p"] * kpa for c in v],
                    [ls_of(c, "stress", "none")["stress_ratio_tc"] * ls_of(c, "stress", "none")["p"] * kpa for c in v],
                    mk, color="C0" if key[1] == "periodic" else "C1", ms=4, label=lab if first else None)
        for j, crit in enumerate(CRITERIA):
            v = [c for c in cs if c["path"] == "simple_shear" and c["suction"] == 0]
            mk, mfc, lab = marks[crit]
            ax.plot([ls_of(c, "stress", crit)["p"] * kpa for c in v],
                    [ls_of(c, "stress", crit)["stress_ratio_tc"] * ls_of(c, "stress", crit)["p"] * kpa for c in v],
                    mk, color=f"C{j + 2}", mfc=mfc, ms=4, label=lab if first else None)
        first = False
    ax.set_xlabel("p [kPa]")
    ax.set_ylabel("q_TC [kPa]")
    ax.set_xlim(0)
    ax.set_ylim(0)
    ax.legend(fontsize=7)
    save(fig, "dry_limit_states", "Dry limit states of every seed (study Fig. 3): triaxial uncorrected, simple shear "
         "uncorrected and with the three Lode corrections; line: the triaxial fit through the origin.")

    def curves(cs, cols, title, name, caption, ylabels):
        if not cs:
            return
        fig, axs = plt.subplots(1, len(cols), figsize=(5 * len(cols), 3.8))
        axs = [axs] if len(cols) == 1 else axs
        for c in sorted(cs, key=lambda c: c["suction"]):
            e = [100 * strain_of(r, c["path"]) for r in c["rows"]]
            for ax, col in zip(axs, cols):
                ax.plot(e, [col(r) for r in c["rows"]], label=f"s = {c['suction'] * kpa:g} kPa")
        for ax, yl in zip(axs, ylabels):
            ax.set_xlabel("axial strain ε_yy [%]" if cs[0]["path"] == "triaxial" else "shear strain γ [%]")
            ax.set_ylabel(yl)
            ax.legend(fontsize=8)
        fig.suptitle(title, fontsize=10)
        save(fig, name, caption)

    tx10 = [c for c in wet if c["path"] == "triaxial" and c["conf"] == 10e3]
    ss10 = [c for c in wet if c["path"] == "simple_shear"]
    curves(tx10, [lambda r: r["schi_p"] * kpa, lambda r: r["schi_dyx"] * kpa], "s·χ, wall triaxial, 10 kPa (seed 1)",
           "tx_schi", "Mean and deviatoric (yy − xx) parts of s·χ, wall triaxial at 10 kPa, seed 1 (study Fig. 7).",
           ["mean of s·χ [kPa]", "yy − xx of s·χ [kPa]"])
    curves(tx10, [lambda r: r["B_dyx"] * kpa], "B, wall triaxial, 10 kPa (seed 1)", "tx_B",
           "Deviatoric (yy − xx) part of B, wall triaxial at 10 kPa, seed 1 (study Fig. 8).", ["yy − xx of B [kPa]"])
    curves(tx10, [lambda r: (r["schi_dyx"] + r["B_dyx"]) * kpa], "capillary stress s·χ + B, wall triaxial, 10 kPa (seed 1)",
           "tx_capillary_dev", "Deviatoric part of the capillary stress s·χ + B, seed 1 (study Fig. 6).",
           ["yy − xx of s·χ + B [kPa]"])
    curves(ss10, [lambda r: r["schi_p"] * kpa, lambda r: r["schi_dyx"] * kpa], "s·χ, periodic simple shear, 10 kPa (seed 1)",
           "ss_schi", "Mean and deviatoric parts of s·χ in simple shear, seed 1 (study Fig. 9).",
           ["mean of s·χ [kPa]", "yy − xx of s·χ [kPa]"])
    curves(ss10, [lambda r: r["B_dyx"] * kpa], "B, periodic simple shear, 10 kPa (seed 1)", "ss_B",
           "Deviatoric part of B in simple shear, seed 1 (study Fig. 10).", ["yy − xx of B [kPa]"])
    for cs, tag, lab in ((tx10, "tx", "wall triaxial, 10 kPa"), (ss10, "ss", "periodic simple shear, 10 kPa")):
        curves(cs, [lambda r: r["M_p"] / r["schi_p"], lambda r: r["M_p"] / r["sigeff_p"]],
               f"interface term M along the path, {lab} (seed 1)", f"{tag}_M",
               f"Mean part of the interface term M over the mean of s·χ (left) and over the effective mean stress "
               f"p' of σ + sχ + B (right) along the {lab} paths, seed 1.",
               ["M_p / (s·χ)_p", "M_p / p'"])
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
        save(fig, "tx_components", "Mean and deviatoric parts of total, capillary and effective stress, wall triaxial "
             "at 10 kPa, lowest and highest suction, seed 1 (study Fig. 5).")
    # Fig. 4 and 11
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.2))
    pm_ = []
    for cs, _, _ in runs:
        for c in cs:
            if c["suction"] > 0:
                pm_.append(ls_of(c, "stress", "lade_duncan")["p"])
    pmax = max(pm_) * 1.15
    for ax in axs:
        ax.plot([0, pmax * kpa], [0, Mtx * pmax * kpa], "k-", lw=1, label="dry triaxial line")
    for c in [c for c in wet if c["path"] == "triaxial" and c["suction"] == 100e3]:
        pq = [invariants(tensor(r, "sigtot"))[:2] for r in c["rows"]]
        axs[0].plot([p * kpa for p, q in pq], [q * kpa for p, q in pq], label=f"total, σ3 = {c['conf'] * kpa:g} kPa")
        pq = [invariants(tensor(r, "sigeff"))[:2] for r in c["rows"]]
        axs[0].plot([p * kpa for p, q in pq], [q * kpa for p, q in pq], "--", label=f"effective, σ3 = {c['conf'] * kpa:g} kPa")
    axs[0].set_title("wall triaxial, s = 100 kPa, seed 1 (study Fig. 4)", fontsize=9)
    first = True
    for cs, _, _ in runs:
        for m, mk, lab in (("stress", "x", "total"), ("effective", "o", "σ + sχ + B (study)"), ("effective_M", "+", "σ + sχ + B + M")):
            v = [c for c in cs if c["suction"] > 0]
            axs[1].plot([ls_of(c, m, "lade_duncan")["p"] * kpa for c in v],
                        [ls_of(c, m, "lade_duncan")["stress_ratio_tc"] * ls_of(c, m, "lade_duncan")["p"] * kpa for c in v],
                        mk, color={"stress": "C3", "effective": "C0", "effective_M": "C2"}[m], ms=4,
                        label=lab if first else None)
        first = False
    axs[1].set_title("limit states, wet cases, every seed (study Fig. 11)", fontsize=9)
    for ax, yl in zip(axs, ("q [kPa]", "q_TC (Lade-Duncan in simple shear) [kPa]")):
        ax.set_xlabel("p [kPa]")
        ax.set_ylabel(yl)
        ax.set_xlim(0)
        ax.set_ylim(0)
        ax.legend(fontsize=7)
    save(fig, "wet_limit_states", "Left: total and effective stress paths of the wall triaxials at 100 kPa suction (seed 1). "
         "Right: limit states of every wet case and seed for the three stress measures against the dry triaxial line "
         "(simple shear with the Lade-Duncan correction).")


def write_bias_origin(w, R, pm, m):
    """The section on the origin of the signed bias (run.sh's bias cases)."""
    S = R["stats"]
    O = R.get("bias_origin") or {}
    if not O:
        return
    w("## Where the signed bias comes from\n")
    w("Three candidate causes of the offset of the wet effective states (σ + sχ + B) above the dry states of their own "
      "path, each tested by runs that could come out either way (`run.sh`'s bias cases, per wet case W and seed):\n")
    w("- **Dry samples at the same effective pressure** (`eff_W`): the dry test of W's path and boundary at W's "
      "effective confinement: W's confinement plus the capillary part sχ + B of its held components (triaxial xx, zz; "
      "simple shear yy, zz) at W's effective limit state. The limit state, not the start of loading, because the two are "
      "compared there: a dry test holds its confinement, so its limit state has the same held effective stress as W's "
      "(up to the wall servo's lag, the same in the dry test at the total confinement). Both values below.")
    w("- **Fabric** (`fab_W`): W's own consolidation, wet (bridges on, isotropic to the total confinement), saved "
      "(`Packing/Save state = final`) and sheared dry at the same effective confinement: the wet contact fabric without "
      "the bridges. A wall box is compacted straight to that confinement with the material friction, so the loaded "
      "fabric is kept.")
    w("- **Distant bridges**: counted at W's effective limit state from its particle output (`distant.json`), with "
      "their share of the capillary force and of the capillary-force stress (1/V) Σ f l⊗l/|l|, and that stress over the "
      "effective stress (mean over p', deviator projected on the effective one over q'). Their sum bounds what they "
      "can do to q/p (first order).\n")
    w("Offset q_TC/(M p) − 1 of the wet effective states (triaxial uncorrected, simple shear Lade-Duncan) from the dry "
      "states of their own path, mean over the path's wet cases, ± 95 % over the seeds:\n")
    w("| path | own path (mean of its dry states: the table above) | at the total confinement (same-confinement dry "
      "case) | at the effective confinement | fabric-matched (wet fabric, dry, effective confinement) |")
    w("|---|---|---|---|---|")
    for g in O:
        w(f"| {g} | " + " | ".join(pm(f"bias_group/{g}/offset/{k}", 3, sign=True) for k in BIAS_REFS) + " |")
    w("")
    w("Per case, the same offsets and the distant bridges' bound on q/p (their stress |p|/p' + |deviator|/q' at the "
      "limit state):\n")
    w("| case | own path | at the total confinement | at the effective confinement | fabric-matched | distant-bridge "
      "bound |")
    w("|---|---|---|---|---|---|")
    for c in R["cases"]:
        n = c["name"]
        b = f"bias_case/{n}"
        if f"{b}/offset/same_total" in S:
            w(f"| {n} | " + " | ".join(pm(f"{b}/offset/{k}", 3, sign=True) for k in BIAS_REFS)
              + f" | {pm(b + '/distant/eta_bound', 4)} |")
    w("")
    w("Per case: effective confinement, coordination at the start of loading (after consolidation; contacts only) and "
      "the distant bridges at the limit state:\n")
    w("| case | eff. confinement at the limit state [kPa] | at the start of loading [kPa] | coordination: wet | dry, "
      "total conf. | dry, eff. conf. | fabric-matched | distant bridges | of all bridges | of the capillary force | of "
      "the capillary-force stress, mean | deviator | their stress: mean/p' | deviator/q' |")
    w("|---" * 14 + "|")
    for c in R["cases"]:
        n = c["name"]
        b = f"bias_case/{n}"
        if f"{b}/offset/same_total" not in S:
            continue
        w(f"| {n} | {pm(b + '/conf_eff_ls_Pa', 2, 1e-3)} | {pm(b + '/conf_eff_start_Pa', 2, 1e-3)} | "
          + " | ".join(pm(f"{b}/coordination0/{k}", 2) for k in ("wet", "same_total", "eff", "fab")) + " | "
          + f"{pm(b + '/distant/distant_bridges', 0)} | "
          + " | ".join(pm(f"{b}/distant/{k}", 3) for k in ("distant_count_share", "distant_force_share",
                                                            "distant_stress_p_share", "distant_stress_dev_share",
                                                            "distant_p_over_peff", "distant_dev_over_qeff"))
          + " |")
    w("")

    def frac(g, k):
        f = O[g].get(k)
        if not f:
            return None
        ci = f" ± {100 * f['ci95']:.0f}" if f.get("ci95") is not None else ""
        zero = f.get("ci95") is not None and abs(f["fraction"]) <= f["ci95"]
        return f"{100 * f['fraction']:.0f}{ci} %" + (" (not distinguishable from 0 at 95 %)" if zero else "")

    w("What each cause explains, as a share of the offset at the total confinement (a part is the drop of the offset "
      "from one column to the next, paired per seed, negative where the offset grows; its interval is the part's, the "
      "denominator's scatter not included):\n")
    for g in O:
        tot = pm(f"bias_group/{g}/offset/same_total", 3, sign=True)
        s = []
        if frac(g, "confinement"):
            s.append(f"the dry sample at the effective confinement ({pm(f'bias_group/{g}/conf_eff_ls_Pa', 2, 1e-3)} kPa "
                     f"instead of {m(f'bias_group/{g}/conf_Pa') * 1e-3:g}) explains "
                     f"{pm(f'bias_group/{g}/part/confinement', 3, sign=True)} of it, {frac(g, 'confinement')}")
        if frac(g, "fabric"):
            s.append(f"the wet fabric sheared dry at that confinement a further "
                     f"{pm(f'bias_group/{g}/part/fabric', 3, sign=True)}, {frac(g, 'fabric')} (coordination at the start "
                     f"of loading: wet {pm(f'bias_group/{g}/coordination0/wet', 2)}, the wet fabric dried "
                     f"{pm(f'bias_group/{g}/coordination0/fab', 2)}, dry at the effective confinement "
                     f"{pm(f'bias_group/{g}/coordination0/eff', 2)}, at the total "
                     f"{pm(f'bias_group/{g}/coordination0/same_total', 2)})")
        if frac(g, "distant_bound"):
            s.append(f"the distant bridges ({pm(f'bias_group/{g}/distant/distant_bridges', 0)} of "
                     f"{pm(f'bias_group/{g}/distant/bridges', 0)} bridges at the limit state, "
                     f"{pm(f'bias_group/{g}/distant/distant_force_share', 3)} of the capillary force) carry a stress "
                     f"of {pm(f'bias_group/{g}/distant/distant_p_over_peff', 4)} p' and "
                     f"{pm(f'bias_group/{g}/distant/distant_dev_over_qeff', 4, sign=True)} q', so they can move q/p by "
                     f"at most {pm(f'bias_group/{g}/distant/eta_bound', 4)}: {frac(g, 'distant_bound')} of the offset")
            # the bias is there at every suction: the case with the fewest distant bridges says more than the mean
            cs = [c for c in R["cases"] if c["suction"] > 0 and BIAS_GROUPS[g](c)
                  and f"bias_case/{c['name']}/distant/eta_bound" in S]
            if cs:
                hi = max(cs, key=lambda c: c["suction"])
                hn = f"bias_case/{hi['name']}"
                s.append(f"at its highest suction ({hi['name']}) their bound is {pm(hn + '/distant/eta_bound', 4)} "
                         f"against an offset of {pm(hn + '/offset/same_total', 3, sign=True)}")
        w(f"- **{g}** (offset {tot} at the total confinement): " + "; ".join(s) + "; what the fabric-matched dry "
          f"state leaves is {pm(f'bias_group/{g}/offset/fab', 3, sign=True)}.")
    w("")
    sig = [(g, k) for g in O for k in ("confinement", "fabric")
           if O[g].get(k) and O[g][k].get("ci95") is not None and abs(O[g][k]["fraction"]) > O[g][k]["ci95"]]
    left = "; ".join(f"{g} {pm(f'bias_group/{g}/offset/fab', 3, sign=True)}" for g in O)
    # the distant bridges at each group's highest suction: their bound over the offset there
    ratios = []
    for g in O:
        cs = [c for c in R["cases"] if c["suction"] > 0 and BIAS_GROUPS[g](c)
              and f"bias_case/{c['name']}/distant/eta_bound" in S]
        if cs:
            hi = max(cs, key=lambda c: c["suction"])["name"]
            ratios.append(m(f"bias_case/{hi}/distant/eta_bound") / m(f"bias_case/{hi}/offset/same_total"))
    dist = (f"the distant bridges' bound at each path's highest suction is at most {100 * max(ratios):.0f} % of the "
            "offset there" if ratios else "the distant bridges were not measured")
    if sig:
        w("Parts that differ from 0 at 95 %: " + ", ".join(f"{k} in {g} ({100 * O[g][k]['fraction']:.0f} %)"
                                                        for g, k in sig)
          + f". The fabric-matched dry states still leave: {left}.\n")
    else:
        w(f"No part of the effective confinement or of the fabric differs from 0 at 95 % in any path, and {dist}"
          + (": the three causes tested do not explain the bias" if ratios and max(ratios) < 0.5 else "")
          + f". The fabric-matched dry states still leave: {left}.\n")


def write_report(a, R, cases0, cmp_res):
    S = R["stats"]
    L = []
    w = L.append
    dry = [c for c in R["cases"] if c["suction"] == 0]
    wet = [c for c in R["cases"] if c["suction"] > 0]
    nsph, seeds = R["spheres"], R["seeds"]
    P = R["parameters"]
    ns = len(seeds)

    def m(key):
        s = S.get(key)
        return s["mean"] if s and s["mean"] is not None else float("nan")

    def pm(key, d=3, scale=1.0, unit="", sign=False):
        return fmt_stat(S.get(key), d, scale, unit, sign)

    def case_table(header, cells):
        """One row per wet case: the case name, then pm(case/NAME/KEY, digits, sign) per cell."""
        w("| case | " + " | ".join(header) + " |")
        w("|---" * (len(header) + 1) + "|")
        for c in wet:
            n = c["name"]
            w(f"| {n} | " + " | ".join(pm(f"case/{n}/{k}", d, sign=sg) for k, d, sg in cells) + " |")
        w("")

    def g(x, d=3):
        return "–" if x is None or not math.isfinite(x) else f"{x:.{d}g}"

    w("# Effective stress in unsaturated granular materials: reproduction with this project's DEM\n")
    w(f"Generated by `examples/paper/run.sh{'' if a.mode == 'default' else ' --' + a.mode}"
      f"{' --compare RESULTS' if cmp_res else ''}` ({nsph} spheres, {ns} packing seed{'s' if ns > 1 else ''} "
      f"{', '.join(str(s) for s in seeds)}; mode {a.mode}"
      + (f"; RESULTS: the results.json of a {cmp_res.get('spheres')}-sphere run of the script, set beside it under "
         "Run time" if cmp_res else "") + "). Every number below is read from `results.json` (next to this file), which "
      "`examples/paper/report.py` builds from the runs' `summary.json` / `history.csv` files; limit states and their "
      "Lode corrections are the `rve`'s own (`summary.json` → `lode_limit_states`, `macro/lode_criteria.h`). "
      + (f"Values are means over the {ns} seeds ± the half-width of their 95 % interval (Student t, {ns - 1} degrees "
         "of freedom). " if ns > 1 else "One seed: no intervals. ")
      + "The study's numbers are those of the paper (Fig. 3, Tables 1–2, Sects. 3.2–3.4).\n")
    if a.mode == "smoke":
        w("**Smoke run: tiny packing and 1–2 % strain, the numbers are not meaningful.**\n")

    w("## Set-up\n")
    w(f"- Packing: {nsph} spheres, D50 = {float(P['Packing/D50']) * 1e6:g} µm, diameters uniform with D_max/D_min = "
      f"{P['Packing/Size ratio']}, density {P['Material/Density']} kg/m³; generated periodic at "
      f"{float(P['Packing/Pressure']):g} Pa with the friction lowered to {pm('packing/friction', 4)} while compressing "
      f"to the target porosity {P['Packing/Target porosity']}: porosity **{pm('packing/porosity', 4)}** "
      f"(study: {R['study']['porosity']} ± {R['study']['porosity_tol']}), coordination {pm('packing/coordination', 2)}. "
      "Every case of a seed loads that seed's packing.")
    if "wall_box/porosity" in S:
        w(f"- Wall box: walls tangent to the outer spheres of the packing, compacted dry to {float(P['Packing/Pressure']):g} Pa "
          f"with the friction coefficient {P['Cell/Wall compaction friction']}, friction restored, re-equilibrated (wet cases "
          f"are wetted after): porosity **{pm('wall_box/porosity', 4)}** over the box (study: {R['study']['porosity']} ± "
          f"{R['study']['porosity_tol']}); more than one largest diameter from every wall (point sampling, "
          f"micro::core_porosity) **{pm('wall_box/core_porosity', 4)}**, in the wall layer (the rest, "
          f"{100 * (1 - m('wall_box/core_volume_share')):.0f} % of the box) {pm('wall_box/layer_porosity', 3)}. The box is "
          f"{g(R['wall_box_width_diameters'], 3)} D50 wide; the study's {R['study']['spheres']}-sphere box would be "
          f"{g(R['wall_box_width_diameters_study'], 3)} D50 wide, so its wall layer weighs "
          f"{g(R['wall_layer_weight_ratio_to_study'], 2)}× less (the layer's share falls as 1/width).")
    w(f"- Contacts: linear, kn = 2 E R1R2/(R1+R2) with E = {float(P['Material/Young modulus']) / 1e6:g} MPa, ks/kn = "
      f"{P['Material/Stiffness ratio']}, inter-particle friction angle {P.get('Material/Inter-particle friction angle', P.get('Material/Friction angle'))}°, local damping "
      f"{P['Material/Damping']}; walls frictionless, dry (no bridges with walls).")
    w(f"- Loading at inertial number {P['Loading/Inertial number']}: triaxial with σ_xx = σ_zz held; simple shear "
      "∂v_x/∂y imposed, σ_yy = σ_zz held, ε_xx = 0 (strains: run.sh).")
    w(f"- Water: γ = {P['Capillary bridges/Surface tension']} N/m, contact angle {P['Capillary bridges/Contact angle']}, "
      f"`{P['Capillary bridges/Model']}` bridge model (docs/capillary.md); bridges form at contact and live to their "
      "rupture gap; the servo holds the total stress.")

    dr = R["d50_reading"]
    w(f"- D50: the generator reads it as the median *by number* (diameters uniform in D); the mass median of our "
      f"packing is {dr['mass_median_of_our_packing_m'] * 1e6:.1f} µm. If the study's {dr['by_number_m'] * 1e6:g} µm is "
      f"by mass, its grains are {dr['scale_if_mass_meant']:.3f}× ours (number median "
      f"{dr['number_median_if_mass_meant_m'] * 1e6:.1f} µm). By scaling, not by a run: the dry cells do not change (the "
      "contact law is scale-free at fixed E/p), and a wet cell of grains k× ours at suction s is ours at suction k·s "
      f"(S_r depends on s R/γ only), with capillary stresses 1/k× larger against the confinement; k = "
      f"{dr['scale_if_mass_meant']:.3f} moves the suctions by that factor on our S_r(s) curves: S_r would be "
      + ", ".join(f"{n} {v:.3g} % ({v / R['Sr_study'][n]:.2f} of the study)"
                  for n, v in dr["Sr0_percent_if_mass_meant"].items() if R["Sr_study"].get(n))
      + ". " + " ".join(
          f"{lab}: the {'mass' if fit['mass'] < fit['number'] else 'number'} reading fits better (RMS of ln(ours/study) "
          f"{fit['number']:.3f} by number, {fit['mass']:.3f} by mass)."
          for lab, fit in dr["fit"].items()) + "\n")
    w("## Contact parameters: how the friction angle was chosen\n")
    cal = R.get("calibration")
    if cal:
        w(f"The inter-particle friction was chosen before these runs with a calibration triaxial (periodic, {nsph} spheres, "
          f"σ3 = {cal['conf'] / 1e3:g} kPa) on the seed-{cal['seed']} packing; that run is the case `{cal['case']}` of seed {cal['seed']} here: "
          f"peak q/p = {cal['q_over_p']:.4g}, i.e. φ = {cal['friction_angle_deg']:.2f}° (sin φ = 3 M/(6 + M)), against "
          f"the study's {R['study']['friction_angle_deg']:g}°.\n")

    w("## Dry limit states and the Lode correction (study Fig. 3)\n")
    w("Each column is the limit state of the `rve` under one criterion: the largest mobilised friction angle along the "
      "path (triaxial compression angle of the criterion's surface through the state). Mean ± 95 % over the seeds.\n")
    w("| case | uncorrected φ [°] | Mohr-Coulomb φ [°] | Matsuoka-Nakai φ [°] | Lade-Duncan φ [°] | θ at the limit state [°] |")
    w("|---|---|---|---|---|---|")
    for c in dry:
        n = c["name"]
        w(f"| {n} ({c['path'].replace('_', ' ')}, {c['boundary']}, {c['conf'] / 1e3:g} kPa) | "
          + " | ".join(pm(f"case/{n}/dry/{k}/phi_deg", 2) for k in CRITERIA) + f" | {pm(f'case/{n}/dry/none/theta_deg', 1)} |")
    w("")
    w(f"- Triaxial limit states (periodic and wall, uncorrected as in the study): **φ = {pm('tx/phi_deg', 2, unit='°')}** "
      f"(study {R['study']['friction_angle_deg']:g}°); periodic alone {pm('tx_periodic/phi_deg', 2, unit='°')}. The wall box "
      f"sits below the periodic cell: mean q/(M p) − 1 {pm('dry_path/none/triaxial_walls/offset', 3, sign=True)} against "
      f"{pm('dry_path/none/triaxial_periodic/offset', 3, sign=True)} (looser box).")
    w("- Mohr-Coulomb applied to a triaxial state reacts to its Lode-angle noise: the row of its largest mobilised angle is "
      "often one at θ of a few degrees (column θ is the uncorrected limit state), which is why the triaxial states stay "
      "uncorrected; Matsuoka-Nakai and Lade-Duncan are smooth at θ = 0 and agree with the uncorrected angle.")
    ss_th = ", ".join(pm("case/" + c["name"] + "/dry/none/theta_deg", 1) for c in dry if c["path"] == "simple_shear")
    w(f"- Simple shear Lode angle at the limit state: {ss_th}° "
      f"(study {R['study']['ss_lode_deg'][0]:g}–{R['study']['ss_lode_deg'][1]:g}°).\n")
    w("Offset of the dry simple-shear states from the triaxial line, q_TC/(M_TX p) − 1, and the envelope through all dry "
      "states for each correction:\n")
    w("| correction of simple shear | simple-shear offset from the triaxial line | simple-shear offset from the envelope of all dry states | φ of all dry states [°] | dry RMS q_TC/(M p) − 1 |")
    w("|---|---|---|---|---|")
    for k in CRITERIA:
        w(f"| {CRIT_NAME[k]} | {pm(f'ss_dry_offset_tx/{k}', 3, sign=True)} | "
          f"{pm(f'dry_path/{k}/simple_shear_periodic/offset', 3, sign=True)} | {pm(f'env/{k}/phi_deg', 2)} | "
          f"{pm(f'env/{k}/dry_rms', 3)} |")
    best = min(CRITERIA[1:], key=lambda k: abs(m(f"ss_dry_offset_tx/{k}")))
    w("")
    w(f"The study's claim, one Mohr-Coulomb line for all dry paths after its Lode correction, holds best with "
      f"**{CRIT_NAME[best]}**: the simple-shear states lie {pm(f'ss_dry_offset_tx/{best}', 3, sign=True)} from the triaxial "
      f"line, against {pm('ss_dry_offset_tx/mohr_coulomb', 3, sign=True)} with Mohr-Coulomb (the form this reproduction "
      f"used before) and {pm('ss_dry_offset_tx/none', 3, sign=True)} uncorrected. The study names its criterion only as a "
      "'Lode criterion' (its ref. 11).")
    zero = [k for k in CRITERIA if S.get(f"ss_dry_offset_tx/{k}", {}).get("ci95") is not None
            and abs(m(f"ss_dry_offset_tx/{k}")) <= S[f"ss_dry_offset_tx/{k}"]["ci95"]]
    if ns > 1:
        w("Within the seed intervals, the offset is compatible with 0 for: "
          + (", ".join(CRIT_NAME[k] for k in zero) if zero else "none of them")
          + "; not for: " + (", ".join(CRIT_NAME[k] for k in CRITERIA if k not in zero) or "–")
          + f" ({ns} seeds of {nsph} spheres" + ("; they cannot tell these apart)" if len(zero) > 1 else ")") + ".")
    w("")

    w("## Degrees of saturation and the pendular regime (study Tables 1 and 2)\n")
    w("At the start of loading (after consolidation). Overlapping menisci: pairs of wetted caps that intersect on one "
      "sphere (`overlapping_menisci` of history.csv): there the liquid of two bridges is counted twice and the pendular "
      "assumption breaks.\n")
    w("| case | S_r ours [%] | S_r study [%] | ours/study | bridges | distant | overlapping menisci | overlaps/bridge | largest along the path |")
    w("|---|---|---|---|---|---|---|---|---|")
    for c in wet:
        n = c["name"]
        ref = R["Sr_study"].get(n)
        w(f"| {n} | {pm(f'case/{n}/Sr0', 3)} | {g(ref)} | {g(m(f'case/{n}/Sr0') / ref if ref else None)} | "
          f"{pm(f'case/{n}/bridges0', 0)} | {pm(f'case/{n}/distant0', 1)} | {pm(f'case/{n}/overlaps0', 0)} | "
          f"{pm(f'case/{n}/overlap_per_bridge0', 3)} | {pm(f'case/{n}/overlaps_max', 0)} |")
    w("")
    w("What the overlaps can do. An overlap double counts at most the part of the two bridges next to the shared sphere, "
      "at most half of each; if its bridges have the mean volume, the counted liquid is high by at most f = overlaps/(2 "
      "bridges) of the total. The capillary stress s·χ + B is built from the same wetted caps and contours; the table "
      "applies the same fraction to it at the effective limit state (σ + (1 − f)(s·χ + B) against σ + s·χ + B):\n")
    case_table(["f (bound)", "S_r could be high by [percentage points]", "effective q/p at the limit state changes by"],
               [("overlap_bound", 3, False), ("overlap/Sr_bound_percent", 3, False), ("overlap/eta_change", 3, True)])
    fmax = R["tolerances"]["overlap_f"]
    ok_cases = [c for c in wet if m(f"case/{c['name']}/overlap_bound") < fmax]
    bad_cases = [c for c in wet if m(f"case/{c['name']}/overlap_bound") >= fmax]
    if bad_cases:
        w(f"- The pendular assumption stops holding where overlaps are a sizeable share of the bridges: f ≥ {fmax:g} in "
          + ", ".join(f"{c['name']} (s = {c['suction'] / 1e3:g} kPa)" for c in bad_cases)
          + (f"; below {fmax:g} at s ≥ {min(c['suction'] for c in ok_cases) / 1e3:g} kPa" if ok_cases else "")
          + f". The study's bound, S_r < {R['study']['pendular_Sr_max_percent']:g} %, is met by every case, so S_r alone "
          "does not flag it: the bridges are large enough at the lowest suction for their caps to meet on a sphere.")
    w("- The bound is an upper estimate, not a correction: merging the overlapping volumes would need the cap geometry "
      "per pair, which the cells do not write out.\n")

    w("## Effective limit states against the dry envelope (study Fig. 11)\n")
    w("Signed offset q_TC/(M p) − 1 of each wet limit state (M: the dry envelope through all dry states with the same "
      "correction; 0 = on the envelope; positive = above). Simple shear with the Lade-Duncan correction; triaxial "
      "uncorrected. Mean ± 95 % over the seeds.\n")
    case_table(["total", "σ + sχ + B (study)", "σ + sχ + B + M", "σ + sχ + B against the dry states of its own path"],
               [(k, 3, True) for k in ("stress/lade_duncan/offset", "effective/lade_duncan/offset",
                                       "effective_M/lade_duncan/offset", "effective/lade_duncan/offset_path")])
    w("The signed bias per path (mean offset of its wet effective states, σ + sχ + B), for each correction of simple "
      "shear; 'envelope': from the line through all dry states; 'own path': from the mean dry state of the same path and "
      "boundary:\n")
    w("| path | correction | from the envelope | from its own path's dry states | with M, from the envelope |")
    w("|---|---|---|---|---|")
    for gname in ("wall triaxial 10 kPa", "wall triaxial 5 kPa", "periodic simple shear 10 kPa"):
        for k in (CRITERIA if gname.startswith("periodic") else CRITERIA[1:2]):
            key = f"bias/{gname}/effective/{k}"
            if f"{key}/offset" not in S:
                continue
            lab = CRIT_NAME[k] if gname.startswith("periodic") else "(triaxial: uncorrected; envelope of the MC row)"
            w(f"| {gname} | {lab} | {pm(key + '/offset', 3, sign=True)} | {pm(key + '/offset_path', 3, sign=True)} | "
              f"{pm(f'bias/{gname}/effective_M/{k}/offset', 3, sign=True)} |")
    w("")
    w("RMS of the wet offsets (all cases), per correction:\n")
    w("| correction | total | σ + sχ + B | σ + sχ + B + M | σ + sχ + B, own path | dry RMS |")
    w("|---|---|---|---|---|---|")
    for k in CRITERIA:
        w(f"| {CRIT_NAME[k]} | {pm(f'rms/stress/{k}/offset')} | {pm(f'rms/effective/{k}/offset')} | "
          f"{pm(f'rms/effective_M/{k}/offset')} | {pm(f'rms/effective/{k}/offset_path')} | {pm(f'env/{k}/dry_rms')} |")
    w("")

    write_bias_origin(w, R, pm, m)

    w("## The interface term M along the paths\n")
    w("Mean part of M (the interface term the study leaves out of σ + sχ + B) over the mean of s·χ and over the "
      f"effective mean stress p' (of σ + sχ + B), in the first {100 * R['tolerances']['start_window']:.0f} % of the "
      f"strain, at the effective limit state and over the last {100 * R['tolerances']['window']:.0f} %:\n")
    case_table(["M_p/(s·χ)_p start", "at the limit state", "end", "M_p/p' start", "at the limit state", "end",
                "(s·χ)_p at the limit state [Pa]"],
               [("start/M_over_schi", 3, False), ("ls/M_over_schi", 3, False), ("end/M_over_schi", 3, False),
                ("start/M_over_peff", 4, False), ("ls/M_over_peff", 4, False), ("end/M_over_peff", 4, False),
                ("ls/schi_p", 0, False)])

    w("## Checks\n")
    w("Every check is judged on seed means with an absolute tolerance, trends on means over a strain window (the last "
      f"{100 * R['tolerances']['window']:.0f} % of the path). Each could fail: a bridge model with another volume law, "
      "another force split between s·χ and B, or an effective stress that does not collapse the paths misses it.\n")
    w("| check | result | ours | tolerance |")
    w("|---|---|---|---|")
    for ch in R["checks"]:
        w(f"| {ch['name']} | {'PASS' if ch['pass'] else '**MISS**'} | {ch['detail']} | {ch['tolerance']} |")
    w("")
    w("### The misses, and what the runs say about them\n")
    wsr = [c for c in wet if f"case/{c['name']}/Sr_over_periodic" in S]
    if wsr:
        w("- **S_r of the wall box** (Table 1): the periodic cell meets Table 2, the wall box is low at every suction. At "
          "the same suction and confinement the box's S_r is "
          + ", ".join(f"{m('case/' + c['name'] + '/Sr_over_periodic'):.3f}" for c in wsr)
          + " of the periodic cell's (s = " + ", ".join(f"{c['suction'] / 1e3:g}" for c in wsr) + " kPa), and its "
          "bridges per void volume are " + ", ".join(f"{m('case/' + c['name'] + '/bridges_per_void_over_periodic'):.3f}"
                                                   for c in wsr)
          + " of the periodic cell's: the looser box (porosity above) holds fewer bridges in more void, which accounts "
          "for the deficit within a few per cent. The box at the study's porosity is not built here (see the end).")
    w("- **Mohr-Coulomb and Matsuoka-Nakai corrections** of the dry simple shear: their surfaces lie inside "
      "Lade-Duncan's between the compression and extension corners, so they need a larger friction angle to reach the "
      f"same state at θ = {ss_th}°. Each state is read on the surface of its own mobilised angle (the former report "
      "mapped with the envelope's angle in M(θ) and measured against the envelope through all dry states, not against "
      "the triaxial line as here, so its Mohr-Coulomb offset was smaller).")
    smin = min(c["suction"] for c in wet)
    w(f"- **B at the lowest suction**: in our cells s·χ stays the larger deviatoric term even at {smin / 1e3:g} kPa "
      "(ratio |B|/|s·χ| "
      + ", ".join(f"{abs(m('case/' + c['name'] + '/end/B_dyx')) / abs(m('case/' + c['name'] + '/end/schi_dyx')):.2f}"
                  for c in wet if c["suction"] == smin)
      + " for " + ", ".join(c["name"] for c in wet if c["suction"] == smin)
      + f"), where the study finds B the main one. {smin / 1e3:g} kPa is also where the menisci overlap (f above): the pendular "
      "bridges there are outside their assumption, and both s·χ and B carry that error. Not explained further here.")
    w("- **Effective states on the one envelope**: with Lade-Duncan the triaxial paths sit on it, the wet simple shear "
      f"stays {pm('bias/periodic simple shear 10 kPa/effective/lade_duncan/offset', 3, sign=True)} above; against the dry "
      "states of their own path every path is above: "
      + "; ".join(f"{gname} {pm(f'bias/{gname}/effective/lade_duncan/offset_path', 3, sign=True)}"
                  for gname in ("wall triaxial 10 kPa", "wall triaxial 5 kPa", "periodic simple shear 10 kPa")
                  if f"bias/{gname}/effective/lade_duncan/offset_path" in S)
      + ". The wet effective states are stronger than the dry ones of the same path by a few per cent: a signed bias, "
      "not scatter. "
      + ("Where it comes from: see 'Where the signed bias comes from' above (dry samples at the effective confinement, "
         "the wet fabric sheared dry, the distant bridges)." if R.get("bias_origin") else
         "Where it comes from (fabric, distant bridges, dry samples at the same effective pressure) is not tested in "
         "this run (run.sh's bias cases were not run)."))
    w("- Trend misses by the tolerance: a step of a trend smaller than the tolerance counts as a miss; the values are in "
      "the table.\n")
    w("Removed from the former list, because they pass for nearly any bridge model: 'initial S_r falls with suction' "
      "(every pendular bridge shrinks as the Laplace pressure grows: replaced by S_r within "
      f"{100 * R['tolerances']['Sr_ratio']:.0f} % of Tables 1–2 and the "
      "S_r(10)/S_r(50) ratio); 'wet total limit states above the dry envelope' (any attractive bridge force strengthens "
      "the total stress); 'effective closer to the envelope than total' (subtracting any positive isotropic capillary "
      "pressure moves the states towards the dry line: replaced by the signed offsets within a tolerance); 'deviatoric "
      "capillary stress below 20 % of the deviator' (true of pendular bridges at S_r < 10 % whatever their law); 'dry "
      f"friction angle within 29 ± 3°' (any packing of this inter-particle friction: tightened to ± "
      f"{R['tolerances']['phi_deg']:g}°).\n")

    w("## Run time\n")
    walls, cpus = S["time/wall_s"]["values"], S["time/cpu_total_s"]["values"]
    for k, (i, s) in enumerate(zip(R["run_info"], seeds)):
        if k < len(walls) and k < len(cpus):
            w(f"- Seed {s}: {walls[k]:.0f} s wall (the rve runs' own wall times, packing and cases), {cpus[k]:.0f} s CPU; "
              f"last run.sh call on {i.get('cpu', '?')}, {i.get('cores', '?')} cores, nice {i.get('nice', '?')}, load "
              f"average (1 min) {i.get('loadavg_start', '?')} before and {i.get('loadavg_end', '?')} after (1 = one core "
              "busy; CPU/wall is the share of a core the run got).")
    w(f"- CPU time of the cases of one seed: {pm('time/cpu_cases_s', 0, unit=' s')} (dry {pm('time/cpu_dry_s', 0, unit=' s')}, "
      f"wet {pm('time/cpu_wet_s', 0, unit=' s')}); packing {pm('time/cpu_packing_s', 0, unit=' s')}"
      + (f"; the bias cases (eff_, fab_ with their wet consolidations; not in the seed totals above) "
         f"{pm('time/cpu_bias_s', 0, unit=' s')}" if "time/cpu_bias_s" in S else "") + ".")
    cmp_cpu = cmp_res.get("cpu_time_cases_s") if cmp_res else None
    if cmp_res and cmp_cpu and cmp_res.get("processor") != R.get("processor"):
        w(f"- {R['study']['spheres']} spheres (`--full`): not estimated here. The CPU times of the two sizes are not "
          f"comparable: the {cmp_res['spheres']}-sphere run records processor "
          f"'{cmp_res.get('processor') or 'unknown (its results.json predates the record)'}', this one '{R.get('processor')}'. "
          "Run both sizes on one machine to scale.")
    if cmp_res and cmp_cpu and cmp_res.get("processor") == R.get("processor"):
        n2 = cmp_res["spheres"]
        k = math.log(cmp_cpu / m("time/cpu_cases_s")) / math.log(n2 / nsph)
        est = cmp_cpu * (R["study"]["spheres"] / n2) ** k
        w(f"- {R['study']['spheres']} spheres (`--full`): the cases' CPU time of one seed grows from {m('time/cpu_cases_s'):.0f} s "
          f"here to {cmp_cpu:.0f} s with {n2} spheres (one seed), as N^{k:.2f}, so the study's size costs **≈ "
          f"{est / 3600:.1f} h** of one core per seed, plus its packing.")
    if cmp_res and cmp_res.get("spheres"):
        n2 = cmp_res["spheres"]
        w(f"\nBeside the {n2}-sphere run (one seed; its report: `--compare` of this one):\n")
        w(f"| quantity | {nsph} spheres ({ns} seeds) | {n2} spheres | study |")
        w("|---|---|---|---|")
        rows = [("dry triaxial friction angle [°]", pm("tx/phi_deg", 2), cmp_res.get("friction_angle_tx_deg"), f"{R['study']['friction_angle_deg']:g}"),
                ("dry friction angle, all states, MC-corrected [°] (larger run: if from the former report, its M(θ) mapping)", pm("env/mohr_coulomb/phi_deg", 2), cmp_res.get("friction_angle_deg"), "–"),
                ("wall box porosity", pm("wall_box/porosity", 4), cmp_res.get("wall_box_porosity"), f"{R['study']['porosity']} ± {R['study']['porosity_tol']}"),
                ("wall box core porosity", pm("wall_box/core_porosity", 4), cmp_res.get("wall_box_core_porosity"), "–"),
                ("RMS effective (σ + sχ + B), MC (same remark)", pm("rms/effective/mohr_coulomb/offset"), cmp_res.get("rms_eff"), "–"),
                ("CPU time of the cases [s]", pm("time/cpu_cases_s", 0), cmp_cpu, "–")]
        for name, x, y, st in rows:
            w(f"| {name} | {x} | {g(y, 4)} | {st} |")
        sr2 = cmp_res.get("initial_Sr_percent", {})
        for c in wet:
            n = c["name"]
            w(f"| initial S_r {n} [%] | {pm(f'case/{n}/Sr0', 3)} | {g(sr2.get(n))} | {g(R['Sr_study'].get(n))} |")
        w("")
    sens = os.path.exists(os.path.join(a.docs, "sensitivity.md"))
    if sens:
        w("- Sensitivity to the contact stiffness and the rate (seed 1, three cases): [sensitivity.md](sensitivity.md) "
          "(`examples/paper/sensitivity.sh`).")
    w(f"- Not yet run: {R['study']['spheres']} spheres (the study's size) and 2000 spheres over ≥ 5 seeds (later sessions: "
      "`run.sh --spheres 2000 --seeds 5`, `run.sh --full`, both resume case by case); the wall box at the study's "
      f"porosity {R['study']['porosity']} ± {R['study']['porosity_tol']}; "
      + ("" if sens else "the sensitivity to the contact stiffness and the rate; ")
      + "a run with the mass reading of D50 (the scaling argument is in the set-up).\n")

    w("## Files\n")
    w("`results.json`: `stats` (every quantity, keyed `case/NAME/...` per case, `env/CRITERION/...` for the dry "
      "envelope, `dry_path/...`, `bias/PATH/MEASURE/CRITERION/offset[_path]`, "
      "`bias_case/W/...` and `bias_group/PATH/...` (the bias cases: `offset/{own_path,same_total,eff,fab}`, "
      "`part/{confinement,fabric}`, `conf_eff_{ls,start}_Pa`, `coordination0/...`, `distant/...`), `rms/...`, `wall_box/...`, `packing/...`, "
      "`time/...` [s]; each {`mean`, `ci95` (half-width of the 95 % interval of the mean), `n`, `values` (one per seed)}; "
      "stresses [Pa], angles [°], S_r [%], offsets q_TC/(M p) − 1 [-]), `checks` ({name, pass, detail, tolerance}), "
      "`bias_origin` (per path: each part's fraction of the offset at the total confinement and its interval), "
      "`bias_cases` (run.sh's bias cases, seed 1's confinement), `parameters` (from the cases' used.prm), `study` (the paper's numbers), `tolerances`, `run_info` (run.sh's "
      "run_info.txt per seed), `figures`, and the former single-seed keys (`friction_angle_deg`, `rms_*`, "
      "`initial_Sr_percent`, ...: seed means) for `--compare`.\n")
    w("## Figures\n")
    if not R["figures"]:
        w("matplotlib is not installed: no figures (apt-get install python3-matplotlib python3-numpy).\n")
    for f in R["figures"]:
        w(f"![{f['caption']}]({f['file']})\n\n{f['caption']}\n")
    tmp = os.path.join(a.docs, "report.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(L) + "\n")
    os.replace(tmp, os.path.join(a.docs, "report.md"))


if __name__ == "__main__":
    sys.exit(main())
