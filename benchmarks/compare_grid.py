#!/usr/bin/python3
"""Compares `shankcal grid` output with the numpy yardstick's argmin, window by window.

Usage: compare_grid.py GRID.csv NUMPY.csv [--tolerance-deg 1] [--show 10] [--require PCT]

Both files have the columns t,grid_deg,stl_min_rad,stl_mean_rad (numpy_grid.py --out writes
the same columns as `shankcal grid --out`). Windows are matched on their centre time t
(rounded to 1 ms). A window is active, as in `shankcal grid`'s summary (src/cli/command_grid.cc),
when its STL averaged over the sweep reaches 20 deg and its single-axis score
1 - stl_min / stl_mean reaches 0.3; activity is judged on the shankcal file. Angles are
compared modulo 180 deg (theta and theta + 180 are the same axis).

Prints the share of active windows whose minimisers agree within the tolerance, the windows
only one file has, and the first disagreements. Exits 1 if --require PCT is given and the
share is below it. Standard library only.
"""
import argparse
import csv
import math
import sys

from half_turn import wrap_half_turn

MIN_MOTION_RAD = math.radians(20.0)
MIN_SINGLE_AXIS_SCORE = 0.3


def load(path):
    rows = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row.get("grid_deg", "") == "":
                continue
            key = round(float(row["t"]) * 1000.0)
            rows[key] = (float(row["grid_deg"]), float(row["stl_min_rad"]),
                         float(row["stl_mean_rad"]))
    return rows


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("shankcal_grid")
    p.add_argument("numpy_argmin")
    p.add_argument("--tolerance-deg", type=float, default=1.0)
    p.add_argument("--show", type=int, default=10)
    p.add_argument("--require", type=float, default=None, help="fail below this %% agreement")
    a = p.parse_args(argv[1:])

    cpp = load(a.shankcal_grid)
    npy = load(a.numpy_argmin)
    common = sorted(set(cpp) & set(npy))
    only_cpp = len(set(cpp) - set(npy))
    only_npy = len(set(npy) - set(cpp))

    active = agree = exact = 0
    all_agree = 0
    disagreements = []
    max_stl_rel = 0.0
    for key in common:
        g_c, min_c, mean_c = cpp[key]
        g_n, min_n, mean_n = npy[key]
        d = abs(wrap_half_turn(g_c - g_n))
        if d <= a.tolerance_deg:
            all_agree += 1
        if mean_c > 0:
            max_stl_rel = max(max_stl_rel, abs(mean_c - mean_n) / mean_c)
        score = 1.0 - min_c / mean_c if mean_c > 0 else 0.0
        if not (mean_c >= MIN_MOTION_RAD and score >= MIN_SINGLE_AXIS_SCORE):
            continue
        active += 1
        if d <= a.tolerance_deg:
            agree += 1
            exact += d == 0
        else:
            disagreements.append((key / 1000.0, g_c, g_n, d, score, math.degrees(mean_c)))

    pct = 100.0 * agree / active if active else float("nan")
    print(f"windows: {len(cpp)} shankcal, {len(npy)} numpy, {len(common)} matched "
          f"({only_cpp} only in shankcal, {only_npy} only in numpy)")
    print(f"all matched windows within {a.tolerance_deg:g} deg: "
          f"{100.0 * all_agree / max(1, len(common)):.2f}%")
    print(f"active windows (stl_mean >= 20 deg, score >= 0.3): {active}")
    print(f"agreement within {a.tolerance_deg:g} deg (mod 180) on active windows: "
          f"{agree}/{active} = {pct:.2f}% ({exact} identical)")
    print(f"largest relative difference of stl_mean_rad: {max_stl_rel:.2e}")
    if disagreements:
        print(f"first {min(a.show, len(disagreements))} of {len(disagreements)} disagreements:")
        print("  t_s        shankcal_deg  numpy_deg  diff_deg  score  stl_mean_deg")
        for t, g_c, g_n, d, score, mean_deg in disagreements[:a.show]:
            print(f"  {t:<10.2f} {g_c:>12.0f} {g_n:>10.0f} {d:>9.0f} {score:>6.3f} {mean_deg:>13.1f}")
    if a.require is not None and not (pct >= a.require):
        print(f"FAIL: agreement {pct:.2f}% below the required {a.require:g}%")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
