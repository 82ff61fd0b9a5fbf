#!/usr/bin/env python3
"""The wet FE² footings on the refined mesh beside the default mesh and dry (issue #17).

    python3 plot.py OUT.png REFINED_100_CSV REFINED_20_CSV DATA_DIR

DATA_DIR is docs/notes/data (the default-mesh wet curves of Dec 24); the dry curves
on the two meshes are the rows of docs/notes/2026-12-22-refined-mesh-and-broken-cells.md.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def footing_curve(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(l for l in f if not l.startswith("#"))
                if r.get("stage", "footing") == "footing"]  # the data/ copies: footing rows only
    return ([0.0] + [100 * float(r["settlement_m"]) for r in rows],
            [0.0] + [float(r["pressure_Pa"]) / 1e3 for r in rows])


out, w100, w20, data = sys.argv[1:5]
fig, ax = plt.subplots(figsize=(8, 4.8))
for path, label, style in (
        (w100, "wet 100 kPa, refined (288 points)", "C0-"),
        (w20, "wet 20 kPa, refined (288 points)", "C1-"),
        (f"{data}/2026-12-24-footing_fe2_wet100_explicit_curve.csv", "wet 100 kPa, default (72 points)", "C0:"),
        (f"{data}/2026-12-24-footing_fe2_wet20_explicit_curve.csv", "wet 20 kPa, default (72 points)", "C1:")):
    s, q = footing_curve(path)
    ax.plot(s, q, style, lw=1.4, label=label)
# dry, Dec 22 note's table (kPa at 0, 1, 2, 4, 6, 8, 10, 12, 15, 20, 25 cm)
sd = [0, 1, 2, 4, 6, 8, 10, 12, 15, 20, 25]
ax.plot(sd, [0, 60.0, 101.1, 173.1, 224.4, 216.3, 201.2, 202.9, 182.6, 176.0, 179.7], "k-o",
        ms=3, lw=1, label="dry, refined (Dec 22)")
ax.plot(sd, [0, 60.4, 102.9, 182.2, 243.7, 267.0, 256.0, 248.5, 200.8, 126.6, 114.3], "k:o",
        ms=3, lw=1, label="dry, default (Dec 22)")
ax.set_xlabel("settlement [cm] (B = 1 m)")
ax.set_ylabel("mean footing pressure [kPa]")
ax.set_title("FE² footing, explicit + hold to 0.5 % out of balance")
ax.grid(alpha=0.3)
ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1))
fig.tight_layout()
fig.savefig(out, dpi=100)
print("wrote", out)
