#!/usr/bin/python3
"""Stiff pore water in the caisson (issue 13, item 4): the excess pore pressure stays a field,
not noise.

  check_stiff_water.py RUN_DIR REPORT MAX_BOUND_PA X_FAR P99_BOUND_PA

Fails if the largest |EPWP| of any water particle at any time-series row (timeseries.csv column
epwp_abs_max) reaches MAX_BOUND_PA, or if the 99th percentile of |EPWP| over the water particles
beyond x = X_FAR in pore_pressure_REPORT.csv reaches P99_BOUND_PA.
"""
import csv
import sys


def percentile(values, q):
    values = sorted(values)
    if not values:
        return float("nan")
    k = (len(values) - 1) * q / 100.0
    lo = int(k)
    hi = min(lo + 1, len(values) - 1)
    return values[lo] + (values[hi] - values[lo]) * (k - lo)


def main():
    run, report = sys.argv[1], sys.argv[2]
    max_bound, x_far, p99_bound = float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
    rows = list(csv.DictReader(open(run + "/timeseries.csv")))
    if len(rows) < 5:
        sys.exit("FAIL: only %d time-series rows" % len(rows))
    worst = max(rows, key=lambda r: float(r["epwp_abs_max"]))
    peak = float(worst["epwp_abs_max"])
    field = list(csv.DictReader(open("%s/pore_pressure_%s.csv" % (run, report))))
    far = [abs(float(r["epwp"])) for r in field if float(r["x"]) > x_far]
    p99 = percentile(far, 99)
    print("largest |EPWP| of the run: %.1f kPa at t = %s s (bound %.1f kPa)"
          % (peak / 1e3, worst["time"], max_bound / 1e3))
    print("p99 |EPWP| beyond x = %g m at %s: %.1f kPa over %d particles (bound %.1f kPa)"
          % (x_far, report, p99 / 1e3, len(far), p99_bound / 1e3))
    failed = []
    if not peak < max_bound:
        failed.append("largest |EPWP| %.1f kPa" % (peak / 1e3))
    if not p99 < p99_bound:
        failed.append("far-field p99 %.1f kPa" % (p99 / 1e3))
    if failed:
        sys.exit("FAIL: " + ", ".join(failed))


if __name__ == "__main__":
    main()
