#!/usr/bin/python3
"""The caisson domain at rest (issue 13, item 1): every water particle's excess pore pressure
stays within a bound while the caisson is held above the soil.

  check_at_rest.py RUN_DIR T_HOLD BOUND_PA

Reads the timeseries column epwp_abs_max (the largest |EPWP| of any water particle at the row's
step) for every row with time <= T_HOLD and fails if one exceeds BOUND_PA.
"""
import csv
import sys


def main():
    run, t_hold, bound = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    rows = list(csv.DictReader(open(run + "/timeseries.csv")))
    held = [r for r in rows if float(r["time"]) <= t_hold]
    if len(held) < 10:
        sys.exit("FAIL: only %d time-series rows up to %g s" % (len(held), t_hold))
    worst = max(held, key=lambda r: float(r["epwp_abs_max"]))
    peak = float(worst["epwp_abs_max"])
    print("largest |EPWP| up to %g s: %.1f Pa at t = %s s (bound %g Pa, %d rows)"
          % (t_hold, peak, worst["time"], bound, len(held)))
    if not peak < bound:
        sys.exit("FAIL: |EPWP| %.1f Pa exceeds %g Pa at t = %s s" % (peak, bound, worst["time"]))


if __name__ == "__main__":
    main()
