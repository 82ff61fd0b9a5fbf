#!/usr/bin/env python3
"""Check rve's particle files (docs/rve.md, "Particle output") against its own
history.csv and summary.json.

Usage: check_particles.py RUN_DIR [--wet] [--interval N]

For every output of the three .pvd series (spheres, interactions, box), all
parsed with xml.etree and the binary (zlib, base64) arrays decoded:
- the files are the ones the .pvd lists, at history rows 0, N, 2N, ... and
  the last; each file's CYCLE is that row's step and its .pvd time the row's
  time;
- spheres: NumberOfPoints = NumberOfCells = summary.json "spheres"; the ids
  are 0..N-1; every radius > 0; the per-sphere coordination sums to twice the
  contacts of the row (contacts = coordination x N / 2 of history.csv);
- VTK cell types: vertices (spheres), lines, one hexahedron (box); each line
  starts at the centre of its sphere id1 and is r1 + r2 + gap long (1e-5);
- interactions: NumberOfCells = contacts + bridges of the row (history.csv
  "bridges", 0 when dry), each line has 2 points; lines of kind 1 (contact)
  = contacts, of kind 2 (bridge) = bridges, bridges of state 1 (distant) =
  distant_bridges; contact normal forces >= 0, bridge normal forces < 0
  (compression positive); a wet run has bridges with a volume > 0;
- box: one cell of 8 points whose volume is the cell's,
  sum(4/3 pi r^3) / (1 - porosity), to 1e-4.
Prints one line per output and exits 1 on the first failure.
"""
import base64
import csv
import json
import math
import os
import struct
import sys
import xml.etree.ElementTree as ET
import zlib


def fail(msg):
    print("FAIL " + msg)
    sys.exit(1)


def decode(array, compressed):
    """Values of a VTU DataArray (ascii or deal.II's base64 binary)."""
    text = (array.text or "").strip()
    kind = array.get("type")
    if array.get("format") == "ascii":
        return [float(v) for v in text.split()]
    fmt = {"Float32": "f", "Float64": "d", "Int32": "i", "UInt8": "B", "Int64": "q",
           "UInt32": "I"}[kind]
    if not text:
        return []
    if not compressed:
        raw = base64.b64decode(text)
        n = struct.unpack("<I", raw[:4])[0]
        raw = raw[4:4 + n]
    else:
        # header: nblocks, block size, last block size, compressed sizes
        nblocks = struct.unpack("<I", base64.b64decode(text[:24])[:4])[0]
        hlen = 4 * ((12 + 4 * nblocks + 2) // 3)
        header = struct.unpack("<%dI" % (3 + nblocks), base64.b64decode(text[:hlen]))
        data = base64.b64decode(text[hlen:])
        raw = b""
        at = 0
        for size in header[3:]:
            raw += zlib.decompress(data[at:at + size])
            at += size
    count = len(raw) // struct.calcsize(fmt)
    return list(struct.unpack("<%d%s" % (count, fmt), raw))


def read_vtu(path):
    root = ET.parse(path).getroot()
    if root.get("type") != "UnstructuredGrid":
        fail("%s: not an UnstructuredGrid" % path)
    compressed = root.get("compressor") is not None
    field = {a.get("Name"): decode(a, compressed)[0]
             for a in root.iter("DataArray") if a.get("Name") in ("CYCLE", "TIME")}
    piece = root.find("UnstructuredGrid/Piece")
    arrays = {}
    pd = piece.find("PointData")
    for a in (pd if pd is not None else []):
        ncomp = int(a.get("NumberOfComponents", "1"))
        arrays[a.get("Name")] = (ncomp, decode(a, compressed))
    offsets = decode(piece.find("Cells/DataArray[@Name='offsets']"), compressed)
    types = decode(piece.find("Cells/DataArray[@Name='types']"), compressed)
    conn = decode(piece.find("Cells/DataArray[@Name='connectivity']"), compressed)
    xyz = decode(piece.find("Points/DataArray"), compressed)
    return {"points": int(piece.get("NumberOfPoints")),
            "cells": int(piece.get("NumberOfCells")), "field": field,
            "arrays": arrays, "offsets": offsets, "types": types,
            "connectivity": conn,
            "xyz": [xyz[3 * i:3 * i + 3] for i in range(len(xyz) // 3)]}


def per_cell(vtu, name):
    """Value of a point array at the first point of each cell (the lines carry
    one value per line on both of their points)."""
    ncomp, values = vtu["arrays"][name]
    starts = [0] + [int(o) for o in vtu["offsets"][:-1]]
    return [values[s * ncomp] for s in starts]


def main():
    run = sys.argv[1]
    wet = "--wet" in sys.argv
    interval = int(sys.argv[sys.argv.index("--interval") + 1])
    rows = list(csv.DictReader(l for l in open(os.path.join(run, "history.csv")) if l[:1] != "#"))
    summary = json.load(open(os.path.join(run, "summary.json")))
    n = summary["spheres"]
    pdir = os.path.join(run, "particles")
    series = {}
    for what in ("spheres", "interactions", "box"):
        root = ET.parse(os.path.join(pdir, what + ".pvd")).getroot()
        series[what] = [(float(d.get("timestep")), d.get("file"))
                        for d in root.iter("DataSet")]
    expect = sorted(set(list(range(0, len(rows), interval)) + [len(rows) - 1]))
    for what, entries in series.items():
        got = [int(f.split("_")[-1].split(".")[0]) for _, f in entries]
        if got != expect:
            fail("%s.pvd lists rows %s, expected %s" % (what, got, expect))
    for k, (t, sfile) in enumerate(series["spheres"]):
        row = rows[expect[k]]
        step = int(row["step"])
        contacts = round(float(row["coordination"]) * n / 2)
        bridges = int(float(row["bridges"])) if wet else 0
        distant = int(float(row["distant_bridges"])) if wet else 0
        if abs(t - float(row["time"])) > 1e-9 * max(1.0, abs(t)):
            fail("%s: pvd time %g, history time %s" % (sfile, t, row["time"]))
        sp = read_vtu(os.path.join(pdir, sfile))
        li = read_vtu(os.path.join(pdir, series["interactions"][k][1]))
        bx = read_vtu(os.path.join(pdir, series["box"][k][1]))
        for v, name in ((sp, sfile), (li, "interactions"), (bx, "box")):
            # deal.II writes no CYCLE for cycle 0 (its "unset" value)
            if int(round(v["field"].get("CYCLE", 0))) != step:
                fail("%s: CYCLE %s, history step %d" % (name, v["field"].get("CYCLE"), step))
        # spheres
        if sp["points"] != n or sp["cells"] != n:
            fail("%s: %d points, %d cells, the cell has %d spheres"
                 % (sfile, sp["points"], sp["cells"], n))
        for name, nc in (("id", 1), ("radius", 1), ("velocity", 3), ("spin", 3),
                         ("force", 3), ("coordination", 1), ("bridges", 1)):
            if name not in sp["arrays"] or sp["arrays"][name][0] != nc:
                fail("%s: array %s with %d components missing" % (sfile, name, nc))
        if sorted(int(i) for i in sp["arrays"]["id"][1]) != list(range(n)):
            fail("%s: ids are not 0..%d" % (sfile, n - 1))
        radii = sp["arrays"]["radius"][1]
        if min(radii) <= 0:
            fail("%s: radius <= 0" % sfile)
        zsum = sum(sp["arrays"]["coordination"][1])
        if round(zsum) != 2 * contacts:
            fail("%s: coordination sums to %g, 2 x contacts = %d" % (sfile, zsum, 2 * contacts))
        bsum = sum(sp["arrays"]["bridges"][1])
        if round(bsum) != 2 * bridges:
            fail("%s: bridges per sphere sum to %g, 2 x bridges = %d" % (sfile, bsum, 2 * bridges))
        # VTK cell types: vertices, lines, one hexahedron
        for v, t, name in ((sp, 1, "spheres"), (li, 3, "interactions"), (bx, 12, "box")):
            if any(x != t for x in v["types"]):
                fail("row %d: %s cells of VTK types %s, expected %d"
                     % (expect[k], name, sorted(set(v["types"])), t))
        # each line starts at the centre of id1 and is r1 + r2 + gap long
        centre = {int(i): sp["xyz"][j] for j, i in enumerate(sp["arrays"]["id"][1])}
        rad = {int(i): radii[j] for j, i in enumerate(sp["arrays"]["id"][1])}
        id1, id2 = per_cell(li, "id1"), per_cell(li, "id2")
        gap = per_cell(li, "gap")
        for c in range(li["cells"]):
            a = li["xyz"][int(li["connectivity"][2 * c])]
            b = li["xyz"][int(li["connectivity"][2 * c + 1])]
            length = math.dist(a, b)
            want = rad[int(id1[c])] + rad[int(id2[c])] + gap[c]
            if a != centre[int(id1[c])] or abs(length - want) > 1e-5 * want:
                fail("row %d line %d: from %s (centre %s), length %g, r1 + r2 + gap %g"
                     % (expect[k], c, a, centre[int(id1[c])], length, want))
        # interactions
        if li["cells"] != contacts + bridges or li["points"] != 2 * li["cells"]:
            fail("interactions of row %d: %d lines (%d points), history: %d contacts + %d bridges"
                 % (expect[k], li["cells"], li["points"], contacts, bridges))
        kind = per_cell(li, "kind")
        state = per_cell(li, "state")
        fn = per_cell(li, "normal_force")
        vol = per_cell(li, "bridge_volume")
        nc = sum(1 for x in kind if x == 1)
        nb = sum(1 for x in kind if x == 2)
        nd = sum(1 for x, s in zip(kind, state) if x == 2 and s == 1)
        if nc != contacts or nb != bridges or nd != distant:
            fail("row %d: %d contact, %d bridge (%d distant) lines; history %d, %d (%d)"
                 % (expect[k], nc, nb, nd, contacts, bridges, distant))
        if any(f < 0 for x, f in zip(kind, fn) if x == 1):
            fail("row %d: a contact with a tensile normal force" % expect[k])
        if any(not f < 0 for x, f in zip(kind, fn) if x == 2):
            fail("row %d: a bridge whose normal force is not tensile" % expect[k])
        if wet and not any(v > 0 for x, v in zip(kind, vol) if x == 2):
            fail("row %d: no bridge with a volume" % expect[k])
        # box
        if bx["cells"] != 1 or bx["points"] != 8:
            fail("box of row %d: %d cells, %d points" % (expect[k], bx["cells"], bx["points"]))
        volume = bx["arrays"]["volume"][1][0]
        solid = sum(4.0 / 3.0 * math.pi * r ** 3 for r in radii)
        want = solid / (1.0 - float(row["porosity"]))
        if abs(volume - want) > 1e-4 * want:
            fail("box of row %d: volume %g, the cell's %g" % (expect[k], volume, want))
        print("ok   row %d step %d: %d spheres, %d lines = %d contacts + %d bridges"
              % (expect[k], step, n, li["cells"], contacts, bridges))
    if not wet:
        return
    if not any(float(r["bridges"]) > 0 for r in rows):
        fail("a wet run without bridges")


if __name__ == "__main__":
    main()
