#!/usr/bin/python3
"""Checks the band statistics of a caisson run's summary.json against resistance.csv,
recomputed here: for every report, the mean and the sample standard deviation of each column
over the rows with depth in (d - band, d].

  check_band.py RUN_DIR
"""
import csv
import json
import math
import os
import sys


def main():
    run = sys.argv[1]
    s = json.load(open(os.path.join(run, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(run, "resistance.csv"))))
    fails = []
    if not rows or "epwp_blade" not in rows[0]:
        sys.exit("FAIL: resistance.csv has no epwp_blade column")
    reports = s.get("reports", {})
    if not reports:
        sys.exit("FAIL: summary.json has no reports")
    checked = 0
    for tag, r in reports.items():
        b = r.get("band")
        if b is None:
            fails.append("%s: no band" % tag)
            continue
        lo, hi = b["from_depth"], b["to_depth"]
        for col in ("outer_friction", "inner_friction", "blade_resistance", "total_resistance",
                    "epwp_blade"):
            vals = [float(x[col]) for x in rows
                    if lo < float(x["depth"]) <= hi + 1e-9 and math.isfinite(float(x[col]))]
            if len(vals) < 2:
                continue
            mean = sum(vals) / len(vals)
            std = math.sqrt(sum((v - mean) ** 2 for v in vals) / (len(vals) - 1))
            scale = max(abs(mean), std, 1e-12)
            got_mean, got_std = b[col + "_mean"], b[col + "_std"]
            if abs(got_mean - mean) > 1e-9 * scale or abs(got_std - std) > 1e-6 * scale:
                fails.append("%s %s: summary %g +- %g, recomputed %g +- %g over %d rows"
                             % (tag, col, got_mean, got_std, mean, std, len(vals)))
            checked += 1
        # the report's own window (the last averaging_window of the band) lies in the band
        if not (lo < r["blade_depth"] <= hi + 1.0):
            fails.append("%s: report depth %g outside its band (%g, %g]" % (tag, r["blade_depth"], lo, hi))
    if checked == 0:
        fails.append("no band had two rows to check")
    if fails:
        sys.exit("FAIL: " + "; ".join(fails))
    print("band statistics of %d report(s) agree with resistance.csv (%d columns checked)"
          % (len(reports), checked))


if __name__ == "__main__":
    main()
