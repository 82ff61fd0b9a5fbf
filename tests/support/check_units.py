#!/usr/bin/env python3
"""Check the units of output files (docs/design.md, "Units in every file").

    check_units.py FILE...

A .csv: line 2 is "# units: U1,...,Un" with as many units as the header has
columns, none of them "?" (a column coupling::csv_unit does not know) or
empty; pandas-free readers see the table unchanged when they skip '#' lines
(every row has n fields and the first data row parses).
A .h5: every dataset has a non-empty string attribute "units"; the datasets
named in INTEGER (by their path's last parts) are stored as integers.
Prints one "ok"/"FAIL" line per file; exit 1 on a failure.
"""
import sys

INTEGER = {"state/failed", "state/contacts", "state/bridges", "steps/global_step",
           "points/cell_id", "points/quadrature_index", "points/length", "points/was_failed",
           "mesh/cell_id"}


def check_csv(path):
    lines = open(path).read().splitlines()
    if len(lines) < 2:
        return "fewer than 2 lines"
    header = lines[0].split(",")
    if not lines[1].startswith("# units: "):
        return "line 2 is not a '# units: ' line: %r" % lines[1][:60]
    units = lines[1][len("# units: "):].split(",")
    if len(units) != len(header):
        return "%d units for %d columns" % (len(units), len(header))
    bad = [h for h, u in zip(header, units) if u in ("", "?")]
    if bad:
        return "no unit for " + ", ".join(bad)
    rows = [l for l in lines[2:] if not l.startswith("#")]
    if any(len(r.split(",")) != len(header) for r in rows):
        return "a row without %d fields" % len(header)
    return None, "%d columns, %d rows; e.g. %s" % (
        len(header), len(rows), ", ".join("%s [%s]" % hu for hu in list(zip(header, units))[:4]))


def check_h5(path):
    import h5py
    import numpy as np
    problems, n = [], [0]

    def visit(name, obj):
        if not isinstance(obj, h5py.Dataset):
            return
        n[0] += 1
        u = obj.attrs.get("units")
        if isinstance(u, bytes):
            u = u.decode()
        if not isinstance(u, str) or not u:
            problems.append("%s has no units" % name)
        if any(name == k or name.endswith("/" + k) for k in INTEGER) and \
                not np.issubdtype(obj.dtype, np.integer):
            problems.append("%s is %s, not an integer type" % (name, obj.dtype))
    with h5py.File(path, "r") as f:
        f.visititems(visit)
    if problems:
        return "; ".join(problems)
    return None, "%d datasets, each with units" % n[0]


fail = 0
for p in sys.argv[1:]:
    try:
        r = check_csv(p) if p.endswith(".csv") else check_h5(p)
    except Exception as e:  # a file that cannot be read is a failure
        r = "%s: %s" % (type(e).__name__, e)
    if isinstance(r, tuple):
        print("ok   units of %s: %s" % (p, r[1]))
    else:
        print("FAIL units of %s: %s" % (p, r))
        fail = 1
sys.exit(fail)
