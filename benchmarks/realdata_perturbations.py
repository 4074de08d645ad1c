#!/usr/bin/python3
"""The shared real recordings rewritten as other devices and loggers would write them.

usage: realdata_perturbations.py SHANKCAL [--realdata DIR] [--out TABLE.md] [--only NAME ...]

Each shin recording in DIR (default: ../shared/realdata next to the repository) is
calibrated as it is (with its documented `--axes`, realdata_benchmark.RECORDING_KINDS),
then as each of these copies, and each copy's answer is compared with the original's:

 - *format only*, which must change nothing: Windows line ends (CRLF); the columns in
   another order (mapped by their header names); the time in ms since the Unix epoch
   (`--time-unit ms`), and the gyro in deg/s (`--gyro-unit deg/s`; its decimals cannot
   be the file's exactly, so the rates move by parts in 1e9). "identical" means the
   OFF.csv files are byte for byte the same;
 - *sampling*, which changes the data: every other row (half the rate), and 3 % of the
   rows dropped at random (seeded; irregular timing with short gaps);
 - `--axes auto` instead of the documented mapping: the offset only (the bias is in the
   sensor frame, which a half turn about y of the mapping changes; README, "Bring your
   own device"), and so do OFF.csv's bias columns.

Per copy: the shift of the mean offset over the windows both runs used (and against the
original's mean offset sigma over them), the change of
the mean bias (norm, deg/s) and its largest |change / sigma| per axis (the original's
`bias_sigma_rad_s`), and the count of rest windows before -> after. Never tuned on: a
check that the answer does not hang on the file's format or on a sample here and there.
Needs numpy (Debian: /usr/bin/python3 with python3-numpy).
"""
import argparse
import filecmp
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from realdata_benchmark import RECORDING_KINDS  # noqa: E402  (the documented mappings)

DROP_SHARE = 0.03
DROP_SEED = 1


def calibrate(exe, csv_path, out_dir, tag, args):
    """Runs calibrate; returns (json, OFF rows) or (None, message)."""
    out_json = os.path.join(out_dir, tag + ".json")
    out_csv = os.path.join(out_dir, tag + ".off.csv")
    run = subprocess.run([exe, "calibrate", csv_path, "--out", out_json, "--offset-csv",
                          out_csv, "--quiet"] + args, capture_output=True, text=True)
    if run.returncode not in (0, 6):  # 6: warned under --strict (not passed here)
        last = run.stderr.strip().splitlines()[-1] if run.stderr.strip() else ""
        return None, f"exit {run.returncode}: {last[:160]}"
    with open(out_json) as f:
        result = json.load(f)
    off = np.genfromtxt(out_csv, delimiter=",", names=True, dtype=None, encoding=None)
    return (result, off, out_csv), ""


def mean_offset_over(off, times):
    used = np.isin(np.round(off["t"], 3), times)
    return float(np.mean(off["offset_deg"][used])) if used.any() else math.nan


def mean_sigma_over(off, times):
    used = np.isin(np.round(off["t"], 3), times)
    return float(np.mean(off["sigma_deg"][used])) if used.any() else math.nan


def used_times(off):
    return np.round(off["t"][off["used"] == 1], 3)


def write_lines(path, lines, line_end="\n"):
    with open(path, "w", newline="") as f:
        for line in lines:
            f.write(line + line_end)


def copies(source, lines, work, axes):
    """(label, csv path, calibrate args, compare the bias) for each copy of `source` (its
    `lines`, written into `work`); `axes` is its documented mapping, which every copy but
    the last is read with."""
    header, rows = lines[0], lines[1:]
    names = header.split(",")
    mapping = ["--axes=" + axes]
    out = []
    path = os.path.join(work, "crlf.csv")
    write_lines(path, lines, "\r\n")
    out.append(("CRLF line ends", path, mapping, True))
    order = [0] + list(range(len(names) - 1, 0, -1))
    path = os.path.join(work, "reordered.csv")
    write_lines(path, [",".join(names[i] for i in order)] +
                [",".join(r.split(",")[i] for i in order) for r in rows])
    out.append(("columns reordered", path, mapping, True))
    t_col = names.index("t")
    in_ms = []
    for r in rows:
        fields = r.split(",")
        # ms after 2023-11-14 (1.7e12 ms), exact in the file's own decimals (at most 6)
        fields[t_col] = "%.3f" % (float(fields[t_col]) * 1000.0 + 1.7e12)
        in_ms.append(",".join(fields))
    path = os.path.join(work, "ms.csv")
    write_lines(path, [header] + in_ms)
    out.append(("t in ms since 1970", path, mapping + ["--time-unit", "ms"], True))
    gyro = [names.index(c) for c in ("gx", "gy", "gz")]
    in_deg = []
    for r in rows:
        fields = r.split(",")
        for i in gyro:  # 9 significant digits: a few 1e-9 of a rate, not exactly the file's
            fields[i] = "%.9g" % math.degrees(float(fields[i]))
        in_deg.append(",".join(fields))
    path = os.path.join(work, "degs.csv")
    write_lines(path, [header] + in_deg)
    out.append(("gyro in deg/s", path, mapping + ["--gyro-unit", "deg/s"], True))
    path = os.path.join(work, "half_rate.csv")
    write_lines(path, [header] + rows[::2])
    out.append(("every other row", path, mapping, True))
    keep = np.random.default_rng(DROP_SEED).random(len(rows)) >= DROP_SHARE
    path = os.path.join(work, "thinned.csv")
    write_lines(path, [header] + [r for r, k in zip(rows, keep) if k])
    out.append(("3 % of rows dropped", path, mapping, True))
    # The file as it is, its mapping found from the data: the bias is in that mapping's
    # frame, so only the offset compares.
    out.append(("--axes auto", source, ["--axes", "auto"], False))
    return out


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("shankcal")
    parser.add_argument("--realdata", default=os.path.join(here, "..", "..", "shared",
                                                           "realdata"))
    parser.add_argument("--out", help="Markdown table to write (else stdout only)")
    parser.add_argument("--only", nargs="*", default=None, help="recording name prefixes")
    args = parser.parse_args()
    exe = os.path.abspath(args.shankcal)
    if not os.path.isdir(args.realdata):
        sys.exit(f"no shared recordings at {args.realdata}")
    table = ["| recording | copy | offset shift, deg (/ sigma) | bias change (deg/s, norm) | "
             "max abs(change / sigma) | rest windows | OFF.csv |", "|---|---|---|---|---|---|---|"]
    identical = {}
    shifts = {}
    for name in sorted(os.listdir(args.realdata)):
        if not name.endswith(".csv") or name.endswith(".labels.csv"):
            continue
        axes = next((a for prefix, a, _ in RECORDING_KINDS if name.startswith(prefix)), None)
        if axes is None or (args.only and not any(name.startswith(p) for p in args.only)):
            continue
        source = os.path.join(args.realdata, name)
        with open(source) as f:
            lines = f.read().splitlines()
        with tempfile.TemporaryDirectory(prefix="shankcal-perturb-") as work:
            base, why = calibrate(exe, source, work, "base", ["--axes=" + axes])
            if base is None:
                table.append(f"| {name[:-4]} | (as it is) | {why} | | | | |")
                print(table[-1], flush=True)
                continue
            base_json, base_off, base_csv = base
            base_bias = np.degrees(np.array(base_json["bias_rad_s"]))
            base_sigma = np.degrees(np.array(base_json["bias_sigma_rad_s"]))
            base_rest = base_json["windows"]["rest"]
            for label, path, arguments, compare_bias in copies(source, lines, work, axes):
                got, why = calibrate(exe, path, work, "copy", arguments)
                if got is None:
                    table.append(f"| {name[:-4]} | {label} | {why} | | | | |")
                    print(table[-1], flush=True)
                    continue
                copy_json, copy_off, copy_csv = got
                both = np.intersect1d(used_times(base_off), used_times(copy_off))
                shift = mean_offset_over(copy_off, both) - mean_offset_over(base_off, both)
                shift_z = abs(shift) / mean_sigma_over(base_off, both)
                same = filecmp.cmp(base_csv, copy_csv, shallow=False)
                identical.setdefault(label, []).append(same)
                shifts.setdefault(label, []).append((abs(shift), shift_z))
                if compare_bias:
                    change = np.degrees(np.array(copy_json["bias_rad_s"])) - base_bias
                    z = np.max(np.abs(change) / np.maximum(base_sigma, 1e-12))
                    bias_cells = f"{np.linalg.norm(change):.3f} | {z:.1f}"
                else:
                    bias_cells = "n/a (the mapping's frame) | n/a"
                rest = f"{base_rest} -> {copy_json['windows']['rest']}"
                table.append(f"| {name[:-4]} | {label} | {shift:+.3f} ({shift_z:.2f}) | "
                             f"{bias_cells} | {rest} | "
                             f"{'identical' if same else 'differs'} |")
                print(table[-1], flush=True)
    summary = ["", "| copy | recordings | OFF.csv identical | largest offset shift, deg | "
               "largest shift / sigma |", "|---|---|---|---|---|"]
    for label in identical:
        summary.append(f"| {label} | {len(identical[label])} | {sum(identical[label])} | "
                       f"{max(s for s, _ in shifts[label]):.3f} | "
                       f"{max(z for _, z in shifts[label]):.2f} |")
    print("\n".join(summary))
    if args.out:
        with open(args.out, "w") as f:
            f.write("\n".join(table + summary) + "\n")


if __name__ == "__main__":
    main()
