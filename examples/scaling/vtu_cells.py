#!/usr/bin/python3
"""Read cell arrays of a deal.II .vtu piece (binary, vtkZLibDataCompressor) with the
standard library and numpy only (no VTK, no h5py).

    /usr/bin/python3 examples/scaling/vtu_cells.py OUTDIR/fields_NNNN.R.vtu [NAME ...]

prints, per mesh cell, the named arrays (default: mpi_rank dem_steps). fe2 writes its
cell averages as point data of deal.II patches: one patch per mesh cell, of
(subdivisions + 1)^dim points that all carry the cell's value (a Q2 cell in 2D: 3 x 3
= 9 points), so `mesh_cells` keeps every points_per_cell-th point.
"""
import base64
import re
import struct
import sys
import zlib

import numpy as np

_TYPES = {"Float32": np.float32, "Float64": np.float64, "Int32": np.int32,
          "UInt8": np.uint8, "Int64": np.int64, "UInt32": np.uint32}


def _decode(text, dtype):
    """vtkZLibDataCompressor: a base64 header of uint32 [blocks, block size, last
    block size, compressed sizes...], then the base64 compressed blocks."""
    text = text.strip()
    head = base64.b64decode(text[:24])  # enough for the first 3 words + 1 size
    nblocks = struct.unpack("<I", head[:4])[0]
    header_chars = 4 * ((4 * (3 + nblocks) + 2) // 3)
    header = base64.b64decode(text[:header_chars])
    words = struct.unpack("<%dI" % (3 + nblocks), header[:4 * (3 + nblocks)])
    data = base64.b64decode(text[header_chars:])
    out, pos = [], 0
    for size in words[3:]:
        out.append(zlib.decompress(data[pos:pos + size]))
        pos += size
    return np.frombuffer(b"".join(out), dtype=dtype)


def cell_arrays(path, names):
    xml = open(path).read()
    cell_data = xml[xml.index("<PointData"):xml.index("</PointData>")]
    result = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="(\w+)"[^>]*>(.*?)</DataArray>',
                         cell_data, re.S):
        if m.group(2) in names:
            result[m.group(2)] = _decode(m.group(3), _TYPES[m.group(1)]).astype(float)
    return result


def mesh_cells(path, points_per_cell=9, names=("mpi_rank", "dem_steps")):
    """The named arrays per mesh cell (every points_per_cell-th point)."""
    a = cell_arrays(path, names)
    return {k: v[::points_per_cell] for k, v in a.items()}


if __name__ == "__main__":
    names = sys.argv[2:] or ["mpi_rank", "dem_steps"]
    a = mesh_cells(sys.argv[1], names=names)
    for row in zip(*(a[n] for n in names)):
        print(" ".join("%g" % x for x in row))
