#!/usr/bin/python3
"""How far apart two step-free blocks of walking windows lie on a real recording.

usage: step_free_jumps.py SHANKCAL [--realdata DIR] [--side N] [--out TABLE.md]

The step detector (src/estimators/step_detection.h) compares the windows on either side of
a pause: the median of up to 60 windows' own optima before it against the median of 60
after it. What a 3 deg re-seat must stand out from is therefore the difference of those two
medians where there is no re-seat. This script measures it on each shared recording (the
kinds and mappings of realdata_benchmark.py): `calibrate` once, its used windows (OFF.csv
`used` = 1) in time order, and at every 10th window with N (default 60) used windows on
each side, the jump between the two blocks, measured three ways:
  - median: the difference of the medians of the windows' own optima (each window's STL
    argmin on a 0.25 deg sweep, at the calibration's bias): the detector's statistic;
  - summed STL: the difference of the argmins of the blocks' summed STL curves (the fit's
    criterion, each window weighted by how sharply its curve bends);
  - weighted median: the windows' optima weighted by their curves' bend at the optimum.
Reported per recording: the standard deviation of each over the splits (there is no step
in them, so this is the statistic's own spread on real walking), the detector's own sigma
for the median's difference (pi/2 s^2 (1/n + 1/n) / c, s = 1.4826 MAD, c from the lag-1
correlation; StepDetectionOptions), 3 deg in units of the median's measured spread, and
how the blocks' median optimum follows the azimuth of their mean specific force in the
sensor's x-z plane (blocks of N every N/2: correlation and slope; a band turned about the
sensor's y moves both alike, slope 1, while the gait's lean moves the azimuth alone), with
the azimuth's own spread and that of its difference from the optimum.
Recordings with fewer than 2 N used windows are listed without figures.
Needs numpy (Debian: /usr/bin/python3 with python3-numpy).
"""
import argparse
import csv
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import realdata_benchmark as rb  # noqa: E402  (the recordings' kinds, reading, calibrate)

SWEEP_RAD = np.radians(np.arange(-90.0, 90.0, 0.25))
AXES_S = np.stack([np.sin(SWEEP_RAD), np.zeros_like(SWEEP_RAD), np.cos(SWEEP_RAD)], axis=1)
BEND_SPAN = 4  # sweep steps either side of the optimum (1 deg) for the curve's bend


def window_curves(rec, off_rows):
    """(optimum deg, STL curve, mean specific force or None) of each used window, in time
    order, at the window's bias."""
    out = []
    for r in off_rows:
        if r["used"] != "1":
            continue
        center = float(r["t"])
        bias = np.array([float(r["bx"]), float(r["by"]), float(r["bz"])])
        i0, i1 = np.searchsorted(rec.t, [center - 0.5, center + 0.5])
        if i1 - i0 < 3:
            continue
        w = rec.g[i0:i1 - 1] - bias
        dt = np.diff(rec.t[i0:i1])
        rate = np.linalg.norm(w, axis=1) + 1e-12
        half_chord = np.sin(rate * dt / 2.0)
        cross = np.linalg.norm(np.cross((w / rate[:, None])[:, None, :], AXES_S[None]), axis=2)
        curve = (2.0 * np.arcsin(np.clip(half_chord[:, None] * cross, 0.0, 1.0))).sum(axis=0)
        force = None if rec.a is None else rec.a[i0:i1].mean(axis=0)
        out.append((np.degrees(SWEEP_RAD[np.argmin(curve)]), curve, force))
    return out


def azimuth_tracking(windows, side):
    """(correlation, slope, sd of the azimuth, sd of optimum minus azimuth) of the blocks'
    median optimum against the azimuth of their mean
    specific force in the sensor's x-z plane (atan2(x, z), deg), over blocks of `side`
    windows every side / 2; None without an accelerometer. A band turned about S.y by d
    moves both by d (slope 1); the gait's lean moves the azimuth alone."""
    if not windows or windows[0][2] is None:
        return None
    optima, azimuths = [], []
    for start in range(0, len(windows) - side + 1, side // 2):
        block = windows[start:start + side]
        force = np.mean([f for _, _, f in block], axis=0)
        optima.append(np.median([o for o, _, _ in block]))
        azimuths.append(np.degrees(np.arctan2(force[0], force[2])))
    if len(optima) < 4:
        return None
    optima = np.array(optima)
    azimuths = np.array(azimuths)
    azimuths = (azimuths - np.median(azimuths) + 180.0) % 360.0 - 180.0
    return (float(np.corrcoef(optima, azimuths)[0, 1]), float(np.polyfit(azimuths, optima, 1)[0]),
            float(np.std(azimuths)), float(np.std(optima - azimuths)))


def bend(curve):
    i = int(np.argmin(curve))
    lo, hi = max(i - BEND_SPAN, 0), min(i + BEND_SPAN, len(curve) - 1)
    return max(curve[lo] + curve[hi] - 2.0 * curve[i], 1e-12)


def weighted_median(values, weights):
    order = np.argsort(values)
    cum = np.cumsum(np.asarray(weights)[order])
    return np.asarray(values)[order][np.searchsorted(cum, cum[-1] / 2.0)]


def detector_sigma(before, after):
    """The detector's sigma of the difference of the two medians (step_detection.h)."""
    dev = np.concatenate([before - np.median(before), after - np.median(after)])
    s = 1.4826 * np.median(np.abs(dev))
    lag = np.corrcoef(dev[:-1], dev[1:])[0, 1] if len(dev) > 2 and dev.std() > 0 else 0.0
    r = min(max(lag, 0.0), 0.8)
    c = (1.0 - r) / (1.0 + r)
    return np.sqrt(np.pi / 2.0 * s * s * (1.0 / len(before) + 1.0 / len(after)) / c)


def measure(exe, path, side):
    axes, kind, _ = rb.recording_kind(exe, path)
    rec = rb.load_recording(path, kind, axes)
    with tempfile.TemporaryDirectory(prefix="shankcal-jumps-") as d:
        rb.Shankcal(exe, d).calibrate(rec, "full")
        with open(os.path.join(d, "full.off.csv"), newline="") as f:
            off_rows = list(csv.DictReader(f))
    windows = window_curves(rec, off_rows)
    optima = np.array([o for o, _, _ in windows])
    jumps = {"median": [], "summed STL": [], "weighted median": []}
    sigmas = []
    for split in range(side, len(windows) - side + 1, 10):
        before, after = windows[split - side:split], windows[split:split + side]
        ob, oa = optima[split - side:split], optima[split:split + side]
        jumps["median"].append(np.median(oa) - np.median(ob))
        summed = lambda block: np.degrees(SWEEP_RAD[np.argmin(sum(c for _, c, _ in block))])
        jumps["summed STL"].append(summed(after) - summed(before))
        wmed = lambda block: weighted_median([o for o, _, _ in block],
                                             [bend(c) for _, c, _ in block])
        jumps["weighted median"].append(wmed(after) - wmed(before))
        sigmas.append(detector_sigma(ob, oa))
    return rec.name, len(windows), jumps, sigmas, azimuth_tracking(windows, side)


def main(argv):
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("shankcal")
    p.add_argument("--realdata", default=os.path.join(repo, "..", "shared", "realdata"))
    p.add_argument("--side", type=int, default=rb.SIDE_WINDOWS)
    p.add_argument("--out")
    args = p.parse_args(argv)
    exe = os.path.abspath(args.shankcal)
    files = sorted(f for f in os.listdir(args.realdata)
                   if f.endswith(".csv") and not f.endswith(".labels.csv"))
    lines = [f"Step-free jumps between blocks of {args.side} used windows (shankcal: `{exe}`; "
             f"recordings: `{os.path.abspath(args.realdata)}`), deg", "",
             "| recording | used windows | splits | sd, median | sd, summed STL | "
             "sd, weighted median | detector's sigma (median over splits) | 3 deg / sd, median | "
             "blocks' optimum against their force azimuth: corr, slope; azimuth sd, sd of "
             "the difference |",
             "|---|---|---|---|---|---|---|---|---|"]
    for f in files:
        try:
            name, n, jumps, sigmas, tracking = measure(exe, os.path.join(args.realdata, f),
                                                       args.side)
        except rb.Failure as e:
            lines.append(f"| {f[:-4]} | {e} | | | | | | | |")
            continue
        if not sigmas:
            lines.append(f"| {name} | {n} | 0 (fewer than {2 * args.side}) | | | | | | |")
            continue
        sd = {k: float(np.std(v)) for k, v in jumps.items()}
        lines.append(f"| {name} | {n} | {len(sigmas)} | {sd['median']:.2f} | "
                     f"{sd['summed STL']:.2f} | {sd['weighted median']:.2f} | "
                     f"{np.median(sigmas):.2f} | {3.0 / sd['median']:.1f} | " +
                     ("n/a" if tracking is None else
                      f"{tracking[0]:+.2f}, {tracking[1]:+.2f}; {tracking[2]:.2f}, "
                      f"{tracking[3]:.2f}") +
                     " |")
    rb.emit("\n".join(lines) + "\n", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
