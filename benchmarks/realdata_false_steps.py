#!/usr/bin/python3
"""False re-seat steps on real recordings: pauses spliced in where nobody re-seated.

usage: realdata_false_steps.py SHANKCAL [--realdata DIR] [--positions N] [--out TABLE.md]
                               [--only NAME ...]

Issue 11 asks for the false-positive rate of the step detector on step-free real
recordings. A recording's own pauses are few, and whether the band moved in them is not
known, so this script makes candidates where it surely did not: for each shared recording
with still windows and walking (the kinds and mappings of realdata_benchmark.py), N
(default 5) copies, each with 12 s of its own still samples spliced in between two walking
windows at 1/(N+1), ..., N/(N+1) of its walking (inside a bout: the spliced pause has the
same walking on either side), and `calibrate` on each. A step whose pause is the spliced
one is false, unless it is one of the recording's own steps (found in the recording as it
is: real re-seats, perhaps) that moved from its pause next door into the spliced one, with
its sign and a size within 2 sigma. Reported per recording: the steps of the recording as
it is, the false steps in the spliced pauses (size +- sigma), the own steps moved, and the
other steps that the splice added or removed against the recording as it is.
Needs numpy (Debian: /usr/bin/python3 with python3-numpy).
"""
import argparse
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import realdata_benchmark as rb  # noqa: E402  (kinds, reading, still cells, splicing)

MIN_WALKING_WINDOWS = 20  # fewer: the detector's sides (10 windows each) cannot form


def steps_text(steps):
    return ", ".join(f"{s['t_s']:.0f} s {s['size_deg']:+.2f}" for s in steps) or "none"


def measure(exe, path, positions, work):
    axes, kind, _ = rb.recording_kind(exe, path)
    rec = rb.load_recording(path, kind, axes)
    still_ids, cells, _ = rb.still_cells(rec)
    if len(still_ids) == 0:
        raise rb.Failure("no still windows to splice")
    sc = rb.Shankcal(exe, work)
    full = sc.calibrate(rec, "full")
    walk_t = full.t[full.informative]
    if len(walk_t) < MIN_WALKING_WINDOWS:
        raise rb.Failure(f"{len(walk_t)} walking windows")
    false_steps, relocated, moved = [], [], 0
    for k in range(1, positions + 1):
        j = int(round(k / (positions + 1) * (len(walk_t) - 1)))
        j = min(max(j, 0), len(walk_t) - 2)
        t_insert = 0.5 * (walk_t[j] + walk_t[j + 1])
        copy, begin, end = rb.splice_still_at(rec, still_ids, cells, t_insert)
        cal = sc.calibrate(copy, f"spliced_{k}")
        shift = copy.t[-1] - rec.t[-1]  # how far the splice moved the later samples
        # The recording's own steps, moved by the splice where they lie after it.
        own = [s["t_s"] + (shift if s["t_s"] > t_insert else 0.0) for s in full.steps]
        inside = [s for s in cal.steps if begin - 1.0 <= s["t_s"] <= end + 1.0]
        elsewhere = [s["t_s"] for s in cal.steps if s not in inside]
        lost = [o for o in own if min((abs(o - t) for t in elsewhere), default=np.inf) > 15.0]
        for s in inside:
            # An own step that left its pause for the spliced one next to it is the
            # recording's jump, not a false step: told apart by its sign and size.
            taken = [o for o, f in zip(own, full.steps) if o in lost
                     and np.sign(f["size_deg"]) == np.sign(s["size_deg"])
                     and abs(f["size_deg"] - s["size_deg"]) < 2.0 * s["sigma_deg"]]
            if taken:
                lost.remove(taken[0])
                relocated.append((s, begin, taken[0]))
            else:
                false_steps.append(s)
        moved += len(lost)
        moved += sum(min((abs(t - o) for o in own), default=np.inf) > 15.0 for t in elsewhere)
    return rec.name, len(walk_t), full.steps, false_steps, relocated, moved


def main(argv):
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("shankcal")
    p.add_argument("--realdata", default=os.path.join(repo, "..", "shared", "realdata"))
    p.add_argument("--positions", type=int, default=5)
    p.add_argument("--only", nargs="+", metavar="NAME")
    p.add_argument("--out")
    args = p.parse_args(argv)
    exe = os.path.abspath(args.shankcal)
    files = sorted(f for f in os.listdir(args.realdata)
                   if f.endswith(".csv") and not f.endswith(".labels.csv"))
    if args.only:
        files = [f for f in files if any(n in f for n in args.only)]
    start = time.monotonic()
    lines = [f"False steps in {args.positions} spliced 12 s pauses per recording (shankcal: "
             f"`{exe}`; recordings: `{os.path.abspath(args.realdata)}`)", "",
             "| recording | walking windows | steps as it is (t, deg) | false steps in the "
             "spliced pauses | their sizes (deg +- sigma) | own steps moved into a spliced "
             "pause | other steps added or lost |",
             "|---|---|---|---|---|---|---|"]
    total_pauses = total_false = total_moved = total_relocated = 0
    for f in files:
        try:
            with tempfile.TemporaryDirectory(prefix="shankcal-false-steps-") as work:
                name, n, own, false_steps, relocated, moved = measure(
                    exe, os.path.join(args.realdata, f), args.positions, work)
        except rb.Failure as e:
            lines.append(f"| {f[:-4]} | skipped: {e} | | | | | |")
            continue
        sizes = ", ".join(f"{s['size_deg']:+.2f} +- {s['sigma_deg']:.2f}" for s in false_steps)
        moves = ", ".join(f"{o:.0f} s -> {b:.0f} s ({s['size_deg']:+.2f})"
                          for s, b, o in relocated)
        lines.append(f"| {name} | {n} | {steps_text(own)} | {len(false_steps)} of "
                     f"{args.positions} | {sizes or '-'} | {moves or '-'} | {moved} |")
        total_pauses += args.positions
        total_false += len(false_steps)
        total_moved += moved
        total_relocated += len(relocated)
        print(f"[{time.monotonic() - start:6.1f} s] {name}", file=sys.stderr, flush=True)
    lines += ["", f"False steps: {total_false} in {total_pauses} spliced pauses; own steps "
              f"moved into one: {total_relocated}; other steps added or lost: {total_moved}."]
    rb.emit("\n".join(lines) + "\n", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
