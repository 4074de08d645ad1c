#!/usr/bin/env python3
"""The re-seat steps of simulated days against the simulator's truth.

usage: synthetic_steps.py SCRATCH NAME [NAME ...]

SCRATCH is `synthetic_days.sh`'s scratch folder: NAME.truth.csv (the simulator's truth,
columns t and offset_deg) and out/NAME.json (calibrate's output) for each day NAME, and
out/NAME_no_reseat.json for the same day simulated without its re-seat, when present.
Days whose truth has no re-seat (the 14 h days, and the _no_reseat days themselves) only
count their steps as false.

A step's JSON size is the refit's jump between the pieces' data edges next to the pause:
the change of the offset across the whole pause. The truth is scored two ways:
 - the re-seat itself: the truth 3 s after it minus 3 s before;
 - across the pause: the truth at the pause's end minus at its start, which is what the
   step reports (the simulated band drifts on through the pause: 10 deg over the 2 h
   days, 1.8 deg over seed 6's 22-minute pause).
A step is "found" when its pause holds the re-seat. Prints a Markdown table and a summary.
"""
import bisect
import csv
import json
import math
import os
import sys

RESEAT_JUMP_DEG = 0.2  # a truth change between samples this large is the re-seat
SIZE_TOLERANCE_DEG = 0.75  # issue 11's target for a step's size


class Truth:
    def __init__(self, path):
        with open(path) as f:
            rows = list(csv.DictReader(f))
        self.t = [float(r["t"]) for r in rows]
        self.offset = [float(r["offset_deg"]) for r in rows]

    def at(self, t):
        return self.offset[min(bisect.bisect_left(self.t, t), len(self.t) - 1)]

    def reseat_time(self):
        """The first re-seat (a jump between consecutive samples), or None."""
        for k in range(1, len(self.t)):
            if abs(self.offset[k] - self.offset[k - 1]) > RESEAT_JUMP_DEG:
                return self.t[k]
        return None


def steps_of(path):
    with open(path) as f:
        return json.load(f).get("steps", [])


def describe(step):
    return f"{step['size_deg']:+.2f} at {step['t_s']:.0f} s"


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    scratch, names = argv[0], argv[1:]
    rows = []
    found = missed = within_reseat = within_pause = false_steps = clean_days = 0
    z_squares = []
    for name in names:
        if name.endswith("_no_reseat"):
            continue
        truth = Truth(os.path.join(scratch, name + ".truth.csv"))
        steps = steps_of(os.path.join(scratch, "out", name + ".json"))
        clean_path = os.path.join(scratch, "out", name + "_no_reseat.json")
        clean = steps_of(clean_path) if os.path.exists(clean_path) else None
        if clean is not None:
            clean_days += 1
            false_steps += len(clean)
        t_reseat = truth.reseat_time()
        if t_reseat is None:  # a day without a re-seat: every step is false
            clean_days += 1
            false_steps += len(steps)
            rows.append(f"| {name} | none | {', '.join(map(describe, steps)) or 'none'} | | | |")
            continue
        reseat_deg = truth.at(t_reseat + 3.0) - truth.at(t_reseat - 3.0)
        inside = [s for s in steps if s["pause_begin_s"] <= t_reseat <= s["pause_end_s"]]
        elsewhere = [s for s in steps if s not in inside]
        false_steps += len(elsewhere)
        cells = [f"{reseat_deg:+.2f} at {t_reseat:.0f} s"]
        if inside:
            found += 1
            s = inside[0]
            across_deg = truth.at(s["pause_end_s"]) - truth.at(s["pause_begin_s"])
            error_reseat = s["size_deg"] - reseat_deg
            error_pause = s["size_deg"] - across_deg
            within_reseat += abs(error_reseat) <= SIZE_TOLERANCE_DEG
            within_pause += abs(error_pause) <= SIZE_TOLERANCE_DEG
            z = error_pause / s["sigma_deg"]
            z_squares.append(z * z)
            cells += [f"{s['size_deg']:+.2f} +- {s['sigma_deg']:.2f} in its "
                      f"{s['pause_end_s'] - s['pause_begin_s']:.0f} s pause",
                      f"{error_reseat:+.2f}",
                      f"{across_deg:+.2f}: {error_pause:+.2f} ({z:+.1f} sigma)"]
        else:
            missed += 1
            cells += ["not in its pause", "", ""]
        extra = ", ".join(map(describe, elsewhere))
        cells.append(("elsewhere: " + extra if extra else "")
                     + ("; " if extra and clean else "")
                     + ("without the re-seat: " + ", ".join(map(describe, clean)) if clean else ""))
        rows.append(f"| {name} | " + " | ".join(cells) + " |")
    print("| day | re-seat (truth, 3 s either side) | found | size error vs the re-seat "
          "| truth across the pause: size error | false steps |")
    print("|---|---|---|---|---|---|")
    print("\n".join(rows))
    print()
    rms_z = math.sqrt(sum(z_squares) / len(z_squares)) if z_squares else float("nan")
    print(f"Re-seats found in their pause: {found} of {found + missed}; size within "
          f"{SIZE_TOLERANCE_DEG} deg of the re-seat: {within_reseat}, of the truth across the "
          f"pause: {within_pause}; RMS(error / sigma) against the latter {rms_z:.2f}. "
          f"False steps: {false_steps} (on {clean_days} step-free days and elsewhere on the "
          f"others).")


if __name__ == "__main__":
    main(sys.argv[1:])
