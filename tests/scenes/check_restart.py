#!/usr/bin/python3
"""Checks that a run continued from a checkpoint is a bit-for-bit continuation.

  check_restart.py RUN_DIR WORK_DIR -- caisson-sim SCENE.prm [--set ...]...

RUN_DIR is a finished run that wrote checkpoints (Output/checkpoint_interval, at least two kept:
one before the end and the one at the end).  The script copies RUN_DIR to WORK_DIR, deletes the
final checkpoint there, continues the run with `--restart` from the newest checkpoint before
the end, and compares with the uninterrupted run:
  - every dataset and attribute of the two final checkpoints (particle arrays in storage order,
    the scene's accumulators, the structure's state), exactly (NaN equals NaN); only the wall
    clock (state/run.wall_seconds) may differ;
  - timeseries.csv row by row (all columns but wall_seconds), exactly as text;
  - every other CSV file of the run (resistance, sidewall pressure, pore pressure), exactly;
  - summary.json, exactly, apart from the wall-clock and restart entries.
The reference is the run itself: any state the checkpoint forgets shows up as a difference."""
import csv
import glob
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

WALL_KEYS = {"wall_seconds", "wall_seconds_since_restart", "restarted_from",
             "particle_steps_per_second", "timers_seconds"}


def checkpoints(run):
    return sorted(glob.glob(os.path.join(run, "checkpoints", "step_*.h5")))


def compare_h5(a_path, b_path):
    diffs = []
    a, b = h5py.File(a_path, "r"), h5py.File(b_path, "r")
    names = []
    a.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
    other = []
    b.visititems(lambda n, o: other.append(n) if isinstance(o, h5py.Dataset) else None)
    for n in sorted(set(names) ^ set(other)):
        diffs.append("dataset %s only in one file" % n)
    for n in names:
        if n == "state/run.wall_seconds" or n not in b:
            continue
        x, y = a[n][()], b[n][()]
        same = x.shape == y.shape and np.array_equal(x, y, equal_nan=(x.dtype.kind == "f"))
        if not same:
            diffs.append("dataset %s differs" % n)
    for k in a.attrs:
        # the file's checksum covers the wall clock's dataset too: the datasets are compared
        # one by one above, and each one's own checksum is checked on opening
        if k == "checksum":
            continue
        if a.attrs[k] != b.attrs.get(k):
            diffs.append("attribute %s: %r vs %r" % (k, a.attrs[k], b.attrs.get(k)))
    return len(names), diffs


def csv_rows(path, drop=()):
    with open(path) as f:
        rows = list(csv.reader(f))
    keep = [i for i, c in enumerate(rows[0]) if c not in drop]
    return [[r[i] for i in keep] for r in rows]


def strip(d):
    if isinstance(d, dict):
        return {k: strip(v) for k, v in d.items() if k not in WALL_KEYS}
    return d


def main():
    if len(sys.argv) < 5 or sys.argv[3] != "--":
        sys.exit(__doc__)
    run, work, command = sys.argv[1], sys.argv[2], sys.argv[4:]
    ref = checkpoints(run)
    if len(ref) < 2:
        sys.exit("FAILED: %s has %d checkpoints; need one before the end and the final one"
                 % (run, len(ref)))
    final, start = ref[-1], ref[-2]
    shutil.rmtree(work, ignore_errors=True)
    shutil.copytree(run, work)
    os.remove(os.path.join(work, "checkpoints", os.path.basename(final)))
    restart_from = os.path.join(work, "checkpoints", os.path.basename(start))
    with h5py.File(start, "r") as f:
        t0, step0 = f.attrs["time"], int(f.attrs["step"])
    print("restart from %s (t = %.6g s, step %d)" % (restart_from, t0, step0))
    rc = subprocess.call(command + ["--output", work, "--restart", restart_from])
    if rc != 0:
        sys.exit("FAILED: the restarted run exited with %d" % rc)

    fails = []
    n, diffs = compare_h5(final, os.path.join(work, "checkpoints", os.path.basename(final)))
    print("final checkpoint: %d datasets compared, %d differ" % (n, len(diffs)))
    fails += diffs[:20]
    a = csv_rows(os.path.join(run, "timeseries.csv"), drop=("wall_seconds",))
    b = csv_rows(os.path.join(work, "timeseries.csv"), drop=("wall_seconds",))
    print("timeseries.csv: %d and %d rows" % (len(a), len(b)))
    if a != b:
        bad = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
        fails.append("timeseries.csv differs from row %d on" % bad)
    for path in sorted(glob.glob(os.path.join(run, "*.csv"))):
        name = os.path.basename(path)
        if name == "timeseries.csv":
            continue
        other = os.path.join(work, name)
        if not os.path.exists(other) or csv_rows(path) != csv_rows(other):
            fails.append("%s differs" % name)
        else:
            print("%s: identical" % name)
    sa = strip(json.load(open(os.path.join(run, "summary.json"))))
    sb = strip(json.load(open(os.path.join(work, "summary.json"))))
    if sa != sb:
        keys = sorted(k for k in set(sa) | set(sb) if sa.get(k) != sb.get(k))
        fails.append("summary.json differs in " + ", ".join(keys))
    else:
        print("summary.json: identical apart from the wall clock")
    if fails:
        sys.exit("FAILED:\n  " + "\n  ".join(fails))
    print("bit-for-bit continuation from t = %.6g s" % t0)


if __name__ == "__main__":
    main()
