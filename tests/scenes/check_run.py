#!/usr/bin/python3
"""Checks one caisson-sim run directory: the files every run writes, their layout, and bounds on
summary.json entries.

  check_run.py RUN_DIR [--expect 'errors.pressure_rel_l2 < 0.02']... [--columns a,b,c]
               [--png NAME]... [--status completed]
"""
import argparse
import json
import os
import re
import sys
import xml.etree.ElementTree as ET


def get(d, dotted):
    """Resolves "a.b.c" against nested dicts; a key may itself contain dots ("u_l2_Tv_0.05"):
    the longest prefix that is a key wins."""
    if isinstance(d, dict) and dotted in d:
        return d[dotted]
    parts = dotted.split(".")
    for cut in range(len(parts) - 1, 0, -1):
        head = ".".join(parts[:cut])
        if isinstance(d, dict) and head in d:
            return get(d[head], ".".join(parts[cut:]))
    raise KeyError(dotted)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--expect", action="append", default=[])
    ap.add_argument("--columns", default="")
    ap.add_argument("--png", action="append", default=[])
    ap.add_argument("--status", default="completed")
    ap.add_argument("--no-particles", action="store_true")
    a = ap.parse_args()
    fails = []

    for f in ("parameters.prm", "timeseries.csv", "summary.json"):
        if not os.path.isfile(os.path.join(a.run, f)):
            fails.append("missing " + f)
    if fails:
        sys.exit("FAIL: " + "; ".join(fails))

    s = json.load(open(os.path.join(a.run, "summary.json")))
    for k in ("scene", "wall_seconds", "steps", "particles", "particle_steps_per_second", "errors"):
        if k not in s:
            fails.append("summary.json lacks '%s'" % k)
    if s.get("status") != a.status:
        fails.append("status is %s (%s), expected %s" % (s.get("status"), s.get("message", ""), a.status))

    header = open(os.path.join(a.run, "timeseries.csv")).readline().strip().split(",")
    need = ["time", "step", "dt", "dt_criterion", "wall_seconds"] + [c for c in a.columns.split(",") if c]
    for c in need:
        if c not in header:
            fails.append("timeseries.csv lacks column '%s'" % c)

    if "set " not in open(os.path.join(a.run, "parameters.prm")).read():
        fails.append("parameters.prm has no entries")

    for e in a.expect:
        m = re.match(r"\s*([\w.:+-]+)\s*(<=|>=|<|>)\s*([-+0-9.eE]+)\s*$", e)
        if not m:
            sys.exit("bad --expect '%s'" % e)
        key, op, bound = m.group(1), m.group(2), float(m.group(3))
        try:
            v = get(s, key)
        except KeyError:
            fails.append("summary.json lacks '%s'" % key)
            continue
        ok = {"<": v < bound, "<=": v <= bound, ">": v > bound, ">=": v >= bound}[op]
        print("%s = %.6g (%s %g): %s" % (key, v, op, bound, "ok" if ok else "FAIL"))
        if not ok:
            fails.append("%s = %g, expected %s %g" % (key, v, op, bound))

    if not a.no_particles:
        xdmf = os.path.join(a.run, "particles.xdmf")
        if not os.path.isfile(xdmf):
            fails.append("missing particles.xdmf")
        else:
            root = ET.parse(xdmf).getroot()
            items = [d.text.strip() for d in root.iter("DataItem")]
            times = [t.get("Value") for t in root.iter("Time")]
            if len(times) < 2:
                fails.append("particles.xdmf has %d time steps" % len(times))
            try:
                import h5py
                for it in items[:50]:
                    fname, path = it.split(":", 1)
                    with h5py.File(os.path.join(a.run, fname), "r") as h:
                        if path not in h:
                            fails.append("%s lacks %s" % (fname, path))
            except ImportError:
                print("note: h5py not available, HDF5 datasets not opened")

    for png in a.png:
        p = os.path.join(a.run, png)
        try:
            import matplotlib  # noqa: F401
            if not os.path.isfile(p):
                fails.append("missing plot " + png)
        except ImportError:
            print("note: matplotlib not available, %s not required" % png)

    if fails:
        sys.exit("FAIL: " + "; ".join(fails))
    print("PASS")


if __name__ == "__main__":
    main()
