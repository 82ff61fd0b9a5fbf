#!/usr/bin/env python3
"""Render fields of an fe2 run (fields_NNNN.pvtu, 2D) as PNG maps.

Usage:
  python3 examples/plot/plot_fields.py OUT_DIR [--step N] [--fields a,b,...]
                                       [--scale S] [--output DIR]

OUT_DIR is an fe2 output directory; the last fields_NNNN.pvtu is used unless
--step N picks fields_N.pvtu. Each field is drawn on the mesh displaced by
--scale times the displacement (default 1: the true deformed shape; 0: the
undeformed mesh), one colour per output cell (the mean of its vertices).
Default fields: deviatoric_strain, dem_past_peak (DEM runs), mc_utilisation and
the displacement magnitude |u|. Writes fields_<name>.png into --output (default
OUT_DIR). Reads deal.II's VTU files (ascii, binary or zlib-compressed) with the
standard library only; needs matplotlib.
"""
import argparse
import base64
import glob
import os
import re
import struct
import sys
import xml.etree.ElementTree as ET
import zlib


def decode(array, compressed):
    text = (array.text or "").strip()
    if array.get("format") == "ascii":
        return [float(v) for v in text.split()]
    fmt = {"Float32": "f", "Float64": "d", "Int32": "i", "UInt8": "B", "Int64": "q",
           "UInt32": "I"}[array.get("type")]
    if not text:
        return []
    if compressed:
        # header of 32-bit words: blocks, block size, last size, compressed sizes
        first = base64.b64decode(text[:8])
        nblocks = struct.unpack("<I", first[:4])[0]
        hlen = 4 * ((4 * (3 + nblocks) + 2) // 3)
        sizes = struct.unpack("<%dI" % (3 + nblocks), base64.b64decode(text[:hlen]))[3:]
        data = base64.b64decode(text[hlen:])
        raw, at = b"", 0
        for size in sizes:
            raw += zlib.decompress(data[at:at + size])
            at += size
    else:
        raw = base64.b64decode(text)
        raw = raw[4:4 + struct.unpack("<I", raw[:4])[0]]
    n = len(raw) // struct.calcsize(fmt)
    return list(struct.unpack("<%d%s" % (n, fmt), raw))


def read_piece(path):
    root = ET.parse(path).getroot()
    compressed = root.get("compressor") is not None
    piece = root.find("UnstructuredGrid/Piece")
    xyz = decode(piece.find("Points/DataArray"), compressed)
    conn = decode(piece.find("Cells/DataArray[@Name='connectivity']"), compressed)
    offs = decode(piece.find("Cells/DataArray[@Name='offsets']"), compressed)
    arrays = {}
    for a in piece.find("PointData") or []:
        arrays[a.get("Name")] = (int(a.get("NumberOfComponents", "1")), decode(a, compressed))
    cells, start = [], 0
    for o in offs:
        cells.append([int(c) for c in conn[start:int(o)]])
        start = int(o)
    return xyz, cells, arrays


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--step", type=int)
    ap.add_argument("--fields", default="deviatoric_strain,dem_past_peak,mc_utilisation,|u|")
    ap.add_argument("--scale", type=float, default=1.0)
    ap.add_argument("--output")
    args = ap.parse_args()
    files = sorted(glob.glob(os.path.join(args.dir, "fields_*.pvtu")))
    if args.step is not None:
        files = [f for f in files if f.endswith("fields_%04d.pvtu" % args.step)]
    if not files:
        sys.exit("plot_fields: no fields_*.pvtu in %s (Output/Write fields, Output every)"
                 % args.dir)
    pvtu = files[-1]
    pieces = [os.path.join(os.path.dirname(pvtu), p.get("Source"))
              for p in ET.parse(pvtu).getroot().iter("Piece")]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.collections import PolyCollection
    except ImportError:
        sys.exit("plot_fields: needs matplotlib (Debian: python3-matplotlib)")
    polys, values = [], {}
    names = args.fields.split(",")
    for path in pieces:
        xyz, cells, arrays = read_piece(path)
        if "displacement" not in arrays:
            sys.exit("plot_fields: %s has no displacement array" % path)
        nu, u = arrays["displacement"]
        for c in cells:
            poly = []
            for v in c:  # VTK_QUAD: counter-clockwise vertices
                poly.append((xyz[3 * v] + args.scale * u[nu * v],
                             xyz[3 * v + 1] + args.scale * u[nu * v + 1]))
            polys.append(poly)
            for name in names:
                if name == "|u|":
                    val = sum((u[nu * v] ** 2 + u[nu * v + 1] ** 2) ** 0.5 for v in c) / len(c)
                elif name in arrays:
                    n, a = arrays[name]
                    val = sum(a[n * v] for v in c) / len(c)
                else:
                    continue
                values.setdefault(name, []).append(val)
    out = args.output or args.dir
    os.makedirs(out, exist_ok=True)
    step = re.search(r"fields_(\d+)", pvtu).group(1)
    units = {"|u|": "m", "deviatoric_strain": "-", "mc_utilisation": "-",
             "dem_past_peak": "share of points"}
    for name in names:
        if name not in values:
            print("plot_fields: no field %s in %s, skipped" % (name, pvtu), file=sys.stderr)
            continue
        fig, ax = plt.subplots(figsize=(7, 3.6))
        pc = PolyCollection(polys, array=values[name], cmap="viridis", edgecolors="none")
        ax.add_collection(pc)
        ax.autoscale()
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title("%s, output %s (displacement x %g)" % (name, step, args.scale))
        fig.colorbar(pc, ax=ax, label="%s [%s]" % (name, units.get(name, "")))
        fig.tight_layout()
        fname = os.path.join(out, "fields_%s.png" % name.replace("|", "").replace("/", "_"))
        fig.savefig(fname, dpi=110)
        plt.close(fig)
        print("plot_fields: wrote %s" % fname)


if __name__ == "__main__":
    main()
