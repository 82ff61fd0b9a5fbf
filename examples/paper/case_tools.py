#!/usr/bin/env python3
"""Per-case helpers of examples/paper/run.sh (standard library only).

  case_tools.py confinement WET_CASE_DIR OUT.json
      The effective confinement of a wet case: its confining pressure plus
      the capillary part s chi + B (history.csv sigeff_* - sigtot_*, Pa,
      compression positive) of the held components (triaxial: xx and zz,
      simple shear: yy and zz), at its effective limit state (summary.json
      lode_limit_states, effective, the report's correction: none for
      triaxial, lade_duncan for simple shear) and, for the record, at the
      start of loading (row 0). Writes both to OUT.json and prints the
      limit-state one (the value run.sh uses: a dry test held at it reaches
      its limit state with the same held effective stress as the wet state it
      is compared with, up to the same servo lag as the dry test at the total
      confinement; the held effective and total stresses are in OUT.json too).

  case_tools.py distant WET_CASE_DIR
      The distant bridges (0 < gap < rupture distance) at the effective limit
      state, from the particle output of that history row
      (particles/interactions_R.vtu, rve Output/Particle interval = 1): their
      number, their share of the capillary force (sum of |f|), and their share
      of the capillary-force stress (1/V) sum f l (x) l/|l| (its mean part and
      its deviator projected on the deviator of all bridges), and that stress
      against the effective stress of the row (mean over p', deviator over
      q'). Writes WET_CASE_DIR/distant.json and removes particles/ (only this
      row is needed; 150 rows of files are ~20 MB a case).
"""
import base64
import csv
import json
import math
import os
import shutil
import struct
import sys
import xml.etree.ElementTree as ET
import zlib


def rows_of(d):
    with open(os.path.join(d, "history.csv")) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(l for l in f if l[:1] != "#")]


def summary_of(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def limit_row(s):
    crit = "none" if s["path"] == "triaxial" else "lade_duncan"
    return s["lode_limit_states"]["effective"][crit]["row"], crit


def held(path):
    return ("xx", "zz") if path == "triaxial" else ("yy", "zz")


def confinement(d, out):
    s, rows = summary_of(d), rows_of(d)
    k, crit = limit_row(s)
    comp = held(s["path"])
    val = lambda r: sum(r["sigeff_" + c] for c in comp) / len(comp)
    cap = lambda r: sum(r["sigeff_" + c] - r["sigtot_" + c] for c in comp) / len(comp)  # noqa: E731
    # the nominal confinement plus the capillary part (s chi + B) of the held
    # components: a wall servo holds 5-9 % above its target at the limit state
    # (wet or dry), and the dry test at the effective confinement does the same
    conf = s["confining_pressure"]
    res = {"source": d, "path": s["path"], "components": list(comp), "criterion": crit, "row": k,
           "confining_Pa": conf, "limit_state_Pa": conf + cap(rows[k]), "start_Pa": conf + cap(rows[0]),
           "held_effective_limit_state_Pa": val(rows[k]), "held_total_limit_state_Pa":
           sum(rows[k]["sigtot_" + c] for c in comp) / len(comp)}
    with open(out, "w") as f:
        json.dump(res, f, indent=1)
    print("%.6g" % res["limit_state_Pa"])


def decode(array, compressed):
    """Values of a VTU DataArray (deal.II's base64 binary, zlib blocks or not)."""
    text = (array.text or "").strip()
    if array.get("format") == "ascii":
        return [float(v) for v in text.split()]
    fmt = {"Float32": "f", "Float64": "d", "Int32": "i", "UInt8": "B", "Int64": "q", "UInt32": "I"}[array.get("type")]
    if not text:
        return []
    if not compressed:
        raw = base64.b64decode(text)
        raw = raw[4:4 + struct.unpack("<I", raw[:4])[0]]
    else:
        nblocks = struct.unpack("<I", base64.b64decode(text[:24])[:4])[0]
        hlen = 4 * ((12 + 4 * nblocks + 2) // 3)
        header = struct.unpack("<%dI" % (3 + nblocks), base64.b64decode(text[:hlen]))
        data = base64.b64decode(text[hlen:])
        raw, at = b"", 0
        for size in header[3:]:
            raw += zlib.decompress(data[at:at + size])
            at += size
    return list(struct.unpack("<%d%s" % (len(raw) // struct.calcsize(fmt), fmt), raw))


def read_vtu(path):
    root = ET.parse(path).getroot()
    compressed = root.get("compressor") is not None
    piece = root.find("UnstructuredGrid/Piece")
    arrays = {a.get("Name"): decode(a, compressed) for a in piece.find("PointData").iter("DataArray")}
    pts = decode(piece.find("Points/DataArray"), compressed)
    return [tuple(pts[3 * i:3 * i + 3]) for i in range(len(pts) // 3)], arrays


def invariants(t):
    """p and the deviator (6 components xx yy zz xy xz yz) of a symmetric tensor."""
    p = (t[0] + t[1] + t[2]) / 3
    return p, (t[0] - p, t[1] - p, t[2] - p, t[3], t[4], t[5])


def ddot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5])


def distant(d):
    s, rows = summary_of(d), rows_of(d)
    k, crit = limit_row(s)
    f = os.path.join(d, "particles", "interactions_%06d.vtu" % k)
    if not os.path.exists(f):
        sys.exit("case_tools.py distant: no %s (run the case with Output/Particle interval = 1)" % f)
    pts, a = read_vtu(f)
    # two points per line, each point carrying the line's value: every other entry
    kind, state, fn = a["kind"][::2], a["state"][::2], a["normal_force"][::2]
    acc = {"all": [0.0] * 6, "distant": [0.0] * 6}
    force = {"all": 0.0, "distant": 0.0}
    count = {"all": 0, "distant": 0}
    for i in range(len(kind)):
        if int(round(kind[i])) != 2:
            continue
        x0, x1 = pts[2 * i], pts[2 * i + 1]
        l = [x1[j] - x0[j] for j in range(3)]
        n = math.sqrt(sum(v * v for v in l))
        # f l (x) l / |l|: the bridge's term of the Love-Weber sum, compression positive (f < 0: a pull)
        t = (l[0] * l[0], l[1] * l[1], l[2] * l[2], l[0] * l[1], l[0] * l[2], l[1] * l[2])
        keys = ("all", "distant") if int(round(state[i])) == 1 else ("all",)
        for key in keys:
            count[key] += 1
            force[key] += abs(fn[i])
            for j in range(6):
                acc[key][j] += fn[i] * t[j] / n
    r = rows[k]
    if count["all"] != int(r["bridges"]) or count["distant"] != int(r["distant_bridges"]):
        sys.exit("case_tools.py distant: %s: %d bridges, %d distant; history row %d: %d, %d"
                 % (f, count["all"], count["distant"], k, r["bridges"], r["distant_bridges"]))
    pa, da = invariants(acc["all"])
    pd, dd = invariants(acc["distant"])
    # 1/V from the row's capillary-force stress (sigcap_p = pa / V), so that the
    # sums are in Pa without the cell volume
    vinv = r["sigcap_p"] / pa if pa else 0.0
    pd, dd = pd * vinv, tuple(x * vinv for x in dd)
    eff = [r["sigeff_" + c] for c in ("xx", "yy", "zz", "xy", "xz", "yz")]
    pe, de = invariants(eff)
    qe = math.sqrt(1.5 * ddot(de, de))
    res = {"row": k, "criterion": crit, "bridges": count["all"], "distant_bridges": count["distant"],
           "distant_count_share": count["distant"] / max(count["all"], 1),
           "distant_force_share": force["distant"] / force["all"] if force["all"] else 0.0,
           "distant_stress_p_share": pd / (pa * vinv) if pa else 0.0,
           "distant_stress_dev_share": ddot(dd, da) / ddot(da, da) / vinv if vinv and ddot(da, da) else 0.0,
           "distant_p_Pa": pd,
           # against the effective stress of the row: |p| of their stress over p', and
           # their deviator projected on the effective one, in units of q'
           "distant_p_over_peff": abs(pd) / pe,
           "distant_dev_over_qeff": 1.5 * ddot(dd, de) / qe / qe if qe else 0.0}
    with open(os.path.join(d, "distant.json"), "w") as f:
        json.dump(res, f, indent=1)
    shutil.rmtree(os.path.join(d, "particles"))


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "confinement":
        confinement(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 3 and sys.argv[1] == "distant":
        distant(sys.argv[2])
    else:
        sys.exit(__doc__)
