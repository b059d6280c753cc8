#!/usr/bin/python3
"""The reduced self-weight caisson (issue 18, item 5c): it stagnates while the digging pauses and
moves again when the digging resumes.

  check_stagnation.py RUN_DIR PAUSE_FROM PAUSE_TO MIN_ADVANCE [WINDOW]

Fails unless summary.json's events.stagnation holds an event that starts before PAUSE_TO (in
the pause, or before it when the caisson had already outrun the digging) and ends (end_time,
the start of the first event window that moves) no earlier than PAUSE_TO - WINDOW (the event
windows, Caisson/event_window, default 1 s, are not aligned with the pause): the caisson is at
rest at the end of the pause; and unless the
blade advances by more than MIN_ADVANCE metres from the end of the pause to the end of the run
(the depth column of timeseries.csv).  The times are model times (Caisson/time_scale = 1).
"""
import csv
import json
import sys


def main():
    run = sys.argv[1]
    t0, t1, min_advance = float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
    window = float(sys.argv[5]) if len(sys.argv) > 5 else 1.0
    s = json.load(open(run + "/summary.json"))
    events = s.get("events", {}).get("stagnation", [])
    print("stagnations:", events)
    inside = [e for e in events
              if e["time"] < t1 and e["end_time"] is not None and e["end_time"] >= t1 - window]
    if not inside:
        sys.exit("FAIL: no stagnation that lasts to the end of the pause [%g, %g] s" % (t0, t1))
    for e in inside:
        print("at rest from %.2f s (%.3f m, %s) to %.2f s" % (
            e["time"], e["depth"], "digging paused" if e["digging_paused"] else "while digging",
            e["end_time"]))
    rows = list(csv.DictReader(open(run + "/timeseries.csv")))
    after = [r for r in rows if float(r["time"]) >= t1 - 1e-9]
    if len(after) < 2:
        sys.exit("FAIL: no time-series rows after the pause")
    advance = float(after[-1]["depth"]) - float(after[0]["depth"])
    print("blade depth at the end of the pause %.3f m, at the end %.3f m: advance %.3f m "
          "(bound > %g m)" % (float(after[0]["depth"]), float(after[-1]["depth"]), advance,
                              min_advance))
    if not advance > min_advance:
        sys.exit("FAIL: the caisson advanced %.3f m after the pause, not more than %g m"
                 % (advance, min_advance))


if __name__ == "__main__":
    main()
