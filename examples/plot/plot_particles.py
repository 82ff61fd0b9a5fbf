#!/usr/bin/env python3
"""A quick picture of a cell's particle files (no ParaView needed).

Usage:
  python3 examples/plot/plot_particles.py PARTICLE_DIR [--index K] [--output FILE]

PARTICLE_DIR holds spheres.pvd, interactions.pvd and box.pvd as rve
(Output/Particle interval), fe2 (Output/Particle points) or
unsat_fe2.ParticleWriter write them (docs/rve.md, "Particle output"). Output K of
the series (default: the last) is drawn in two 3D panels: the contacts as lines
whose width grows with the normal force (the force chains; the sphere centres
as dots sized by radius), and the capillary bridges coloured by their liquid
volume; the periodic box as its edges. Writes particles_K.png into
PARTICLE_DIR (or --output). Reads the .vtu files with the standard library
(plot_fields.read_piece); needs matplotlib. For the real thing open
spheres.pvd in ParaView with a Glyph filter (sphere, scale by radius, factor 2)
and interactions.pvd coloured by normal_force or bridge_volume.
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_fields import read_piece  # noqa: E402


def series(directory, what):
    path = os.path.join(directory, what + ".pvd")
    if not os.path.exists(path):
        sys.exit("plot_particles: no %s (a particle directory has spheres.pvd, "
                 "interactions.pvd, box.pvd)" % path)
    return [(float(d.get("timestep")), os.path.join(directory, d.get("file")))
            for d in ET.parse(path).getroot().iter("DataSet")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--index", type=int, default=-1, help="output of the series (default last)")
    ap.add_argument("--output")
    ap.add_argument("--dpi", type=int, default=100)
    args = ap.parse_args()
    s, i, b = (series(args.dir, w) for w in ("spheres", "interactions", "box"))
    if not s:
        sys.exit("plot_particles: %s/spheres.pvd lists no output" % args.dir)
    try:
        k = range(len(s))[args.index]
    except IndexError:
        sys.exit("plot_particles: --index %d, the series has %d outputs" % (args.index, len(s)))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from mpl_toolkits.mplot3d.art3d import Line3DCollection
    except ImportError:
        sys.exit("plot_particles: needs matplotlib (Debian: python3-matplotlib)")
    xyz, _, sa = read_piece(s[k][1])
    lxyz, lines, la = read_piece(i[k][1])
    bxyz, _, _ = read_piece(b[k][1])
    pts = [xyz[3 * j:3 * j + 3] for j in range(len(xyz) // 3)]
    radius = sa["radius"][1]
    seg = {1: [], 2: []}
    val = {1: [], 2: []}
    for c in lines:
        a, e = c
        kind = int(la["kind"][1][a])
        seg[kind].append([lxyz[3 * a:3 * a + 3], lxyz[3 * e:3 * e + 3]])
        val[kind].append(la["normal_force"][1][a] if kind == 1 else la["bridge_volume"][1][a])
    box = [bxyz[3 * j:3 * j + 3] for j in range(8)]
    # VTK hexahedron vertex order: bottom 0-1-2-3, top 4-5-6-7
    edges = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4),
             (0, 4), (1, 5), (2, 6), (3, 7)]
    rmax = max(radius)
    fig = plt.figure(figsize=(11, 5.2))
    for n, (kind, title) in enumerate(((1, "contacts: width ~ normal force"),
                                       (2, "capillary bridges: colour = liquid volume"))):
        ax = fig.add_subplot(1, 2, n + 1, projection="3d")
        ax.add_collection3d(Line3DCollection([[box[p], box[q]] for p, q in edges],
                                             colors="0.5", linewidths=0.6))
        ax.scatter([p[0] for p in pts], [p[1] for p in pts], [p[2] for p in pts],
                   s=[12 * (r / rmax) ** 2 for r in radius], c="0.3", depthshade=False)
        if seg[kind]:
            v = val[kind]
            vmax = max(v) if max(v) > 0 else 1.0
            if kind == 1:
                col = Line3DCollection(seg[kind], colors="tab:red",
                                       linewidths=[0.2 + 3.0 * max(x, 0) / vmax for x in v])
            else:
                col = Line3DCollection(seg[kind], cmap="viridis", linewidths=1.2)
                col.set_array(v)
                fig.colorbar(col, ax=ax, shrink=0.6, label="bridge volume [m$^3$]")
            ax.add_collection3d(col)
        lo = [min(p[d] for p in box) for d in range(3)]
        hi = [max(p[d] for p in box) for d in range(3)]
        ax.set_xlim(lo[0], hi[0]); ax.set_ylim(lo[1], hi[1]); ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect([hi[d] - lo[d] for d in range(3)])
        ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.set_zlabel("z [m]")
        ax.set_title("%s (%d)" % (title, len(seg[kind])), fontsize=9)
    fig.suptitle("%s: output %d of %d (.pvd time %g), %d spheres"
                 % (os.path.basename(os.path.normpath(args.dir)), k, len(s), s[k][0], len(pts)),
                 fontsize=10)
    fig.tight_layout()
    out = args.output or os.path.join(args.dir, "particles_%d.png" % k)
    fig.savefig(out, dpi=args.dpi)
    print("plot_particles: wrote " + out)


if __name__ == "__main__":
    main()
