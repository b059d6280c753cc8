#!/usr/bin/python3
"""Compares summary.json entries of two caisson-sim runs.

  compare_runs.py RUN_A RUN_B KEY[:REL_TOL[:ABS_TOL]]...   (KEY dotted as in check_run.py)

Fails unless |a - b| <= REL_TOL * max(|a|, |b|) (default tolerance 0.01) or, where ABS_TOL is
given, |a - b| <= ABS_TOL (in the key's unit: for a quantity near zero), for every key."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_run import get  # noqa: E402


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    a = json.load(open(os.path.join(sys.argv[1], "summary.json")))
    b = json.load(open(os.path.join(sys.argv[2], "summary.json")))
    fails = []
    for spec in sys.argv[3:]:
        key, _, tols = spec.partition(":")
        tol, _, abs_tol = tols.partition(":")
        tol = float(tol) if tol else 0.01
        abs_tol = float(abs_tol) if abs_tol else 0.0
        va, vb = float(get(a, key)), float(get(b, key))
        rel = abs(va - vb) / max(abs(va), abs(vb), 1e-300)
        print("%s: %.6g vs %.6g, relative difference %.3g (bound %g), absolute %.3g (bound %g)"
              % (key, va, vb, rel, tol, abs(va - vb), abs_tol))
        if not (rel <= tol or abs(va - vb) <= abs_tol):
            fails.append(key)
    if fails:
        sys.exit("FAILED: " + ", ".join(fails))


if __name__ == "__main__":
    main()
