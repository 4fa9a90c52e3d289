#!/usr/bin/env python3
"""When would a shorter drift window have charted the runs that creep?

For every case of the given sweep folders that ended `time_limit` (its metrics still moving at
t_end, the sweep's stationarity test, compare/sweep/sweep.hpp kDriftWindow), the first end time
T at which the largest relative range of L, L_a and v over the last w time units falls below the
sweep's kStationaryDrift (3e-3), for w = 2, 3, 5 and 10, and how far the metrics at T are from
those at the run's end. A window that charts early at an error below the measurement's (a pixel,
about 1 % of L) would let a slow level-3 case stop sooner; one that needs as long a run saves
nothing.

  scripts/drift_window.py data/circle_pore_tension_field data/circle_pore_tension_field_skalak
"""
import csv
import glob
import json
import os
import sys

STATIONARY = 3e-3
METRICS = ("length", "axial_length", "velocity")


def history(case):
    rows = list(csv.DictReader(open(os.path.join(case, "history.csv"))))
    t = [float(r["t"]) for r in rows]
    m = [[float(r[k]) for k in METRICS] for r in rows]
    return t, m


def drift(t, m, end, w):
    """Largest relative range of the metrics over [end - w, end]; None if the run is shorter."""
    idx = [i for i in range(len(t)) if end - w <= t[i] <= end]
    if not idx or t[0] > end - w:
        return None
    last = m[idx[-1]]
    return max((max(m[i][k] for i in idx) - min(m[i][k] for i in idx)) / abs(last[k])
               for k in range(len(METRICS)))


def error_at(t, m, end):
    i = max(j for j in range(len(t)) if t[j] <= end)
    return max(abs(m[i][k] - m[-1][k]) / abs(m[-1][k]) for k in range(len(METRICS)))


def main(folders):
    print("folder,case,t_end,window,first_stationary_t,metric_error_to_t_end")
    for folder in folders:
        for case in sorted(glob.glob(os.path.join(folder, "cases", "*"))):
            try:
                summary = json.load(open(os.path.join(case, "summary.json")))
                t, m = history(case)
            except (OSError, ValueError, KeyError):
                continue
            if summary.get("outcome") != "time_limit":
                continue
            for w in (2, 3, 5, 10):
                first = next((e / 2 for e in range(int(2 * w), int(2 * t[-1]) + 1)
                              if (d := drift(t, m, e / 2, w)) is not None and d < STATIONARY),
                             None)
                err = "%.2e" % error_at(t, m, first) if first is not None else ""
                print(f"{folder},{os.path.basename(case)},{t[-1]:g},{w},"
                      f"{'' if first is None else f'{first:g}'},{err}")


if __name__ == "__main__":
    main(sys.argv[1:])
