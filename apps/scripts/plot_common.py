"""Shared helpers of the plot scripts (Debian's python3-matplotlib, run with /usr/bin/python3)."""
import csv
import os
import sys


def matplotlib_pyplot():
    """Returns pyplot with the Agg backend, or exits with a warning if matplotlib is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        print("warning: matplotlib not available; no PNG made", file=sys.stderr)
        sys.exit(1)


def read_csv(path):
    """Reads a CSV with a header into a dict of column name -> list (floats where possible)."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for k in (rows[0].keys() if rows else []):
        vals = []
        for r in rows:
            try:
                vals.append(float(r[k]))
            except (TypeError, ValueError):
                vals.append(r[k])
        cols[k] = vals
    return cols


def out_dir():
    if len(sys.argv) < 2:
        print("usage: %s OUTPUT_DIR" % os.path.basename(sys.argv[0]), file=sys.stderr)
        sys.exit(2)
    return sys.argv[1]
