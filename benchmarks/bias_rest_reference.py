#!/usr/bin/python3
"""How firm the still-window reference of the bias is, and how far a pause's shank turns.

usage: bias_rest_reference.py SHANKCAL [--realdata DIR] [--out TABLE.md]

Issue 11's first target compares the JSON `bias_rad_s` with the mean rate of the
recording's still windows. That mean depends on which windows count as still, because
still windows sway: so, per recording (mapped onto the sensor frame S as in
realdata_benchmark.py), this prints

 - the calibrated bias's error, largest axis (deg/s), against the still-window mean for
   four per-axis std thresholds of a still 1 s cell (0.75, 1.0, 1.5 and 2.0 deg/s; mean
   rate below 5 deg/s; realdata_benchmark.py uses 1.5), and how far each of these
   references lies from the 1.5 one;
 - the JSON `bias_sigma_rad_s` (largest axis);
 - the net turn of the shank across each still pause of 2 s or more (runs of still cells
   at 1.5 deg/s): the angle between the accelerometer's mean in the pause's first and
   last cell (recordings with ax, ay, az), in degrees. It bounds how well a pause of T s
   can give the bias (turn / T), whatever its noise (src/calibration/bias_estimate.cc,
   kPauseTurnDeg);
 - the same for the quiet pauses that the real-data benchmark's part 2 leaves (its still
   cells and 1 s either side cut out; runs of 3 or more cells with every axis below
   5 deg/s and the mean rate below 5 deg/s: CalibrationOptions::quiet_*), which give the
   bias when a recording has no rest;
 - and a second table: the bias from those quiet pauses (their duration-weighted mean
   rate, as `calibrate` takes it) against the still cells' mean, and the same with each
   pause's net turn across gravity taken out (the accelerometer's direction at the
   pause's first and last cell, both quasi-static; the turn about gravity assumed zero),
   a measurement of what the accelerometer would add (`calibrate` keeps none).

Needs numpy (Debian: /usr/bin/python3 with python3-numpy).
"""
import argparse
import math
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import realdata_benchmark as rb  # noqa: E402

THRESHOLDS_DEG_S = (0.75, 1.0, 1.5, 2.0)
REFERENCE_THRESHOLD_DEG_S = 1.5
MIN_PAUSE_CELLS = 2
QUIET_STD_DEG_S = 5.0  # CalibrationOptions::quiet_axis_spread_max_deg_s
MIN_QUIET_CELLS = 3    # CalibrationOptions::quiet_min_pause_s, in 1 s cells


def pause_turns_deg(rec, std_deg_s=REFERENCE_THRESHOLD_DEG_S, min_cells=MIN_PAUSE_CELLS):
    """Net turn across each run of >= min_cells cells whose every axis' std is below
    std_deg_s (still, or quiet), from the accelerometer."""
    if rec.a is None:
        return []
    ids, cells, _ = rb.still_cells(rec, std_deg_s)
    if len(ids) == 0:
        return []
    turns = []
    for first, end in zip(*rb.still_runs(ids)):
        last = end - 1
        if end - first < min_cells:
            continue
        a0, a1 = rec.a[cells == first].mean(0), rec.a[cells == last].mean(0)
        cos = a0 @ a1 / (np.linalg.norm(a0) * np.linalg.norm(a1))
        turns.append(math.degrees(math.acos(min(1.0, max(-1.0, cos)))))
    return turns


def quiet_pause_bias_errors(cut, reference):
    """The bias from the quiet pauses of `cut` (a recording with its still cells and 1 s
    either side cut out) minus `reference` (the still cells' mean), deg/s, norm: (plain,
    with the turn across gravity taken out, pauses), or None without an accelerometer or
    quiet pauses."""
    if cut.a is None:
        return None
    ids, cells, _ = rb.still_cells(cut, QUIET_STD_DEG_S)
    if len(ids) == 0:
        return None
    plain, turned, durations = [], [], []
    for first, end in zip(*rb.still_runs(ids)):
        if end - first < MIN_QUIET_CELLS:
            continue
        inside = (cells >= first) & (cells < end)
        t, g = cut.t[inside], cut.g[inside]
        duration = t[-1] - t[0]
        # The rate integrated over the pause, and the turn that gravity's direction shows:
        # gravity in the sensor's frame moves as dn/dt = -w x n, so n_first x n_last =
        # -phi across gravity (small angles), and phi across it is n_last x n_first.
        integral = (0.5 * (g[1:] + g[:-1]) * np.diff(t)[:, None]).sum(0)
        n0 = cut.a[cells == first].mean(0)
        n1 = cut.a[cells == end - 1].mean(0)
        n0, n1 = n0 / np.linalg.norm(n0), n1 / np.linalg.norm(n1)
        plain.append(g.mean(0))
        turned.append((integral - np.cross(n1, n0)) / duration)
        durations.append(duration)
    if not durations:
        return None
    w = np.array(durations)[:, None]
    error = lambda means: float(np.linalg.norm(np.degrees(
        (np.array(means) * w).sum(0) / w.sum() - reference)))
    return error(plain), error(turned), len(durations)


def main(argv):
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("shankcal", help="the shankcal binary to measure")
    p.add_argument("--realdata", default=os.path.join(repo, "..", "shared", "realdata"))
    p.add_argument("--out", help="also write the Markdown table here")
    args = p.parse_args(argv)
    exe = os.path.abspath(args.shankcal)

    head = ["recording"] + [f"err vs {s} (ref - 1.5 ref)" for s in THRESHOLDS_DEG_S] + [
        "sigma", "pause turns (deg)"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    met = {s: [0, 0] for s in THRESHOLDS_DEG_S}
    all_turns, quiet_turns, quiet_rows = [], [], []
    for f in sorted(os.listdir(args.realdata)):
        if not f.endswith(".csv") or f.endswith(".labels.csv"):
            continue
        kind_row = next(((ax, k) for pre, ax, k in rb.RECORDING_KINDS if f.startswith(pre)), None)
        if kind_row is None:
            continue
        rec = rb.load_recording(os.path.join(args.realdata, f), kind_row[1], kind_row[0])
        refs = {s: rb.still_cells(rec, s)[2] for s in THRESHOLDS_DEG_S}
        if refs[REFERENCE_THRESHOLD_DEG_S] is None:
            continue
        turns = pause_turns_deg(rec)
        all_turns += turns
        still_ids, cells_of, _ = rb.still_cells(rec)
        cut = rec.subset(~rb.near_still(cells_of, still_ids))
        quiet_turns += pause_turns_deg(cut, QUIET_STD_DEG_S, MIN_QUIET_CELLS)
        quiet = quiet_pause_bias_errors(cut, refs[REFERENCE_THRESHOLD_DEG_S])
        if quiet is not None:
            quiet_rows.append(f"| {rec.name} | {quiet[2]} | {quiet[0]:.2f} | {quiet[1]:.2f} |")
        with tempfile.TemporaryDirectory(prefix="shankcal-rest-") as d:
            try:
                cal = rb.Shankcal(exe, d).calibrate(rec, "full")
            except rb.Failure as e:
                lines.append(f"| {rec.name} | {e} |")
                continue
        bias = np.array(cal.json["bias_rad_s"])
        sigma = np.array(cal.json["bias_sigma_rad_s"])
        cells = []
        for s in THRESHOLDS_DEG_S:
            ref = refs[s]
            if ref is None:
                cells.append("n/a")
                continue
            err = np.degrees(np.abs(bias - ref)).max()
            apart = np.degrees(np.abs(ref - refs[REFERENCE_THRESHOLD_DEG_S])).max()
            met[s][0] += err <= 0.05
            met[s][1] += 1
            cells.append(f"{err:.3f} ({apart:.3f})")
        lines.append(f"| {rec.name} | " + " | ".join(cells) +
                     f" | {np.degrees(sigma).max():.3f} | " +
                     (" ".join(f"{x:.2f}" for x in turns) or "-") + " |")
    lines.append("")
    lines.append("Within 0.05 deg/s of the still-window mean: " + "; ".join(
        f"{m}/{n} at {s} deg/s" for s, (m, n) in met.items()) + ".")
    if all_turns:
        t = np.array(all_turns)
        lines.append(f"Net turn across {len(t)} still pauses of {MIN_PAUSE_CELLS} s or more: "
                     f"median {np.median(t):.2f} deg, RMS {np.sqrt(np.mean(t ** 2)):.2f} deg, "
                     f"largest {t.max():.2f} deg.")
    if quiet_turns:
        t = np.array(quiet_turns)
        lines.append(f"Net turn across {len(t)} quiet pauses of {MIN_QUIET_CELLS} s or more "
                     f"(the still cells and 1 s either side cut out): median "
                     f"{np.median(t):.2f} deg, RMS {np.sqrt(np.mean(t ** 2)):.2f} deg, "
                     f"largest {t.max():.2f} deg.")
    if quiet_rows:
        lines += ["", "| recording (rest cut out) | quiet pauses | bias err, their mean (deg/s, "
                  "norm) | ... with the turn across gravity taken out |", "|---|---|---|---|"]
        lines += quiet_rows
    rb.emit("\n".join(lines) + "\n", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
