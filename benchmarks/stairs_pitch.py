"""Does the accelerometer's pitch show short stairs flights? A measurement, not a part of
shankcal: it decided that `calibrate` does not use it (issue 11, item 4).

usage: stairs_pitch.py SHANKCAL [--realdata DIR]

For every labelled shared recording with an accelerometer (NCSU, HuGaDB): the pitch of the
mean specific force of each 1 s walking cell (rms rate > 60 deg/s) in the sensor's x-y
plane, a +-2 cell rolling median of it, and the cells flagged where that median is more
than max(3 sigma, 4 deg) from the recording's walking median (sigma = 1.4826 MAD of the
rolling medians). Then `calibrate` on the whole file, on the file without the flagged
cells, and on the file without the labelled stairs; printed: per recording, how many stairs
and level cells were flagged, and the median level-walking offset of the first two runs
minus the third's.

Measured at 1a37ad5: level walking and stairs-up differ in pitch by 3-8 deg on HuGaDB and
7-14 deg on NCSU, against a per-cell spread of 2-5 deg. The rule flagged 0-7 of 15-290
stairs cells on HuGaDB and 0-46 of 56-149 on NCSU, and up to 32 level cells falsely. Cutting
them did not move the level offset towards its stairs-free value (HuGaDB various_01_10_LS
+1.03 deg either way, 01_11_LS -0.97). Needs numpy.
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import realdata_benchmark as rb  # noqa: E402  (the recordings' axes and labels)

WALKING_RMS_DEG_S = 60.0


def offsets(shankcal, rec, path):
    rec.write(path)
    subprocess.run([shankcal, "calibrate", path, "--out", path + ".json", "--offset-csv",
                    path + ".off.csv"], capture_output=True, check=False)
    rows = list(csv.DictReader(open(path + ".off.csv")))
    t = np.array([float(r["t"]) for r in rows])
    off = np.array([float(r["offset_deg"]) if r["offset_deg"] else np.nan for r in rows])
    return t, off


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("shankcal")
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--realdata", default=os.path.join(here, "..", "..", "shared", "realdata"))
    args = parser.parse_args(argv)
    for name in sorted(os.listdir(args.realdata)):
        kind = next((k for k in rb.RECORDING_KINDS if name.startswith(k[0])), None)
        if kind is None or kind[2] is None or not name.endswith(".csv") or name.endswith(".labels.csv"):
            continue
        rec = rb.load_recording(os.path.join(args.realdata, name), kind[2], kind[1])
        if rec.a is None or rec.labels is None:
            continue
        cells = rb.cell_index(rec.t, rec.t[0])
        n = cells[-1] + 1
        count = np.bincount(cells, minlength=n)
        with np.errstate(invalid="ignore", divide="ignore"):
            accel = np.stack([np.bincount(cells, rec.a[:, i], n) for i in range(3)], 1) / count[:, None]
            rms = np.sqrt(np.bincount(cells, (rec.g ** 2).sum(1), n) / count)
        walking = rms > math.radians(WALKING_RMS_DEG_S)
        if not walking.any():
            continue
        pitch = np.degrees(np.arctan2(accel[:, 0], accel[:, 1]))
        rolling = np.full(n, np.nan)
        walking_cells = np.flatnonzero(walking)
        for j, c in enumerate(walking_cells):
            near = walking_cells[max(0, j - 2):j + 3]
            rolling[c] = np.median(pitch[near[np.abs(near - c) <= 4]])
        centre = np.median(pitch[walking])
        sigma = 1.4826 * np.median(np.abs(rolling[walking] - np.median(rolling[walking])))
        flagged = walking & (np.abs(rolling - centre) > max(3 * sigma, 4.0))
        label = np.array([np.bincount(rec.labels[cells == c]).argmax() if count[c] else -1
                          for c in range(n)])
        stairs = walking & np.isin(label, rb.STAIRS_LABELS[kind[2]])
        level = walking & np.isin(label, rb.LEVEL_LABELS[kind[2]])
        with tempfile.TemporaryDirectory() as tmp:
            runs = [offsets(args.shankcal, r, os.path.join(tmp, tag + ".csv")) for tag, r in (
                ("full", rec), ("cut", rec.subset(~flagged[cells])),
                ("nostairs", rec.subset(~np.isin(rec.labels, rb.STAIRS_LABELS[kind[2]]))))]

        def level_median(t, off):
            c = np.clip(np.floor(t - 0.5 + 1e-9).astype(int), 0, n - 1)
            keep = level[c] & np.isfinite(off)
            return float(np.median(off[keep])) if keep.any() else float("nan")

        full, cut, stairs_free = (level_median(*r) for r in runs)
        print(f"{rec.name:32s} stairs cells {stairs.sum():4d}, flagged {(flagged & stairs).sum():3d}; "
              f"level cells {level.sum():4d}, flagged {(flagged & level).sum():3d}; level offset "
              f"minus stairs-free: whole file {full - stairs_free:+.2f}, flagged cut "
              f"{cut - stairs_free:+.2f} deg", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
