#!/usr/bin/env python3
"""Scores a calibration against simulator truth.

Usage: evaluate_synthetic.py OFFSETS.csv TRUTH.csv CAL.json [--json]

Prints the offset RMS error of the Ceres spline and of the raw grid in walking windows
(truth activity walk or curve), the bias error, and the per-activity grid deviation.
Standard library only, so that it runs on a bare machine.
"""
import csv
import json
import math
import sys

from half_turn import wrap_half_turn


def main(argv):
    off_path, truth_path, cal_path = argv[1:4]
    truth = {}
    with open(truth_path) as f:
        for row in csv.DictReader(f):
            truth[round(float(row["t"]) * 10)] = row
    spline_err, grid_err, sigma_ratio = [], [], []
    by_activity = {}
    with open(off_path) as f:
        for row in csv.DictReader(f):
            t = float(row["t"])
            tr = truth.get(round(t * 10))
            if tr is None or row["offset_deg"] == "":
                continue
            act = tr["activity"]
            true_deg = float(tr["offset_deg"])
            e = wrap_half_turn(float(row["offset_deg"]) - true_deg)
            if row["grid_deg"] != "" and row["role"] == "informative":
                by_activity.setdefault(act, []).append(
                    wrap_half_turn(float(row["grid_deg"]) - true_deg))
            if act in ("walk", "curve"):
                spline_err.append(e)
                if row["grid_deg"] != "":
                    grid_err.append(wrap_half_turn(float(row["grid_deg"]) - true_deg))
                s = float(row["sigma_deg"] or 0)
                if s > 0:
                    sigma_ratio.append(e / s)
    rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v)) if v else float("nan")
    with open(cal_path) as f:
        cal = json.load(f)
    truth_rows = list(truth.values())
    mean_bias = [sum(float(r[k]) for r in truth_rows) / len(truth_rows) for k in ("bx", "by", "bz")]
    bias_err = [a - b for a, b in zip(cal.get("bias_rad_s", [math.nan] * 3), mean_bias)]
    bias_err_deg_s = math.degrees(math.sqrt(sum(x * x for x in bias_err)))
    result = {
        "walking_windows": len(spline_err),
        "spline_rms_deg": rms(spline_err),
        "grid_rms_deg": rms(grid_err),
        "ratio": rms(spline_err) / rms(grid_err) if grid_err else float("nan"),
        "bias_error_deg_s": bias_err_deg_s,
        "error_over_sigma_rms": rms(sigma_ratio),
        "steps": cal.get("steps", []),
        "grid_median_abs_error_by_activity": {
            k: sorted(abs(x) for x in v)[len(v) // 2] for k, v in by_activity.items()},
    }
    if "--json" in argv:
        print(json.dumps(result))
    else:
        for k, v in result.items():
            print(f"{k}: {v}")


if __name__ == "__main__":
    main(sys.argv)
