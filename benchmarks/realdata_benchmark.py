#!/usr/bin/python3
"""Real-data benchmark of `shankcal calibrate`: bias, re-seat steps, sigma and stairs.

usage: realdata_benchmark.py SHANKCAL [--realdata DIR] [--out TABLE.md] [--only NAME ...]
                             [--keep DIR] [--with-variants] [--axes MAP] [--labels SCHEME]

SHANKCAL is the shankcal binary to measure. DIR (default: ../shared/realdata next to the
repository) holds the shared recordings described in its SOURCES.md. Every recording there
that has activity labels or still windows is measured; the others are listed as skipped.
Each recording is read once, mapped onto the sensor frame S (its documented `--axes`), and
every variant below is written in S, so `calibrate` runs without `--axes` and all biases
and rotations are in S.

Per recording (one Markdown table row):
 1. Bias with rest. Reference: the recording's still windows (1 s cells from the first
    sample, every gyro axis std < 1.5 deg/s and mean rate norm < 5 deg/s), the mean of
    their samples. The JSON `bias_rad_s` error, largest axis (target <= 0.05 deg/s).
 2. Bias with the rest cut out (the still windows and 1 s on either side): the bias error
    norm (target <= 1 deg/s), the largest |error / bias_sigma_rad_s| (target <= 3; n/a
    when the JSON has no sigma), the offset shift, median over the cut run's informative
    windows of (offset without rest - offset with rest) (target |shift| <= 0.1 deg).
 3. A +3 deg re-seat in a >= 12 s still pause near the middle (or, if there is none, 12 s
    of the recording's own still samples spliced into the longest pause between walking
    bouts, later times shifted), plus a +2 deg ramp over the recording and a constant bias
    (0.5, -0.3, 0.4) deg/s. Gyro and accel are rotated about S.y: w_new = R_y(d) w_old,
    which moves u(theta) = (sin theta, 0, cos theta) to u(theta + d); `shankcal grid` on
    both copies checks that sign (column "grid moves": median of grid difference - d over
    walking windows, about 0). Reported: a step (JSON `steps`) inside the pause (target
    yes), its size error vs 3 deg (target <= 0.75), the RMS over the original's informative
    windows of (injected - original - d(t)), all and within 5 min of the step (targets
    <= 0.3 deg), and the bias error norm vs the original's bias (rotated) + the injected one.
    Also, not targets: the base's own jump across the pause (3b: the medians of the base's
    grid minimisers over up to 60 walking windows on either side), and the step's size
    error against 3 deg plus that jump (3c), since the step comes on top of it.
 4. Stairs (labelled recordings): the median spline offset over stairs windows minus the
    median over level-walking windows within +-60 s of them, the same for the raw grid,
    and the shift of the level offset when the stairs samples are cut out of the file.
Then a summary: per target, how many recordings meet it, and the diagnostic 3c.
A recording whose name is not one of the shared kinds (RECORDING_KINDS) is measured with
the --axes mapping given, else the one `calibrate --axes auto` finds in it (skipped, with
the reason, when auto finds none), and with --labels' ids if any.
--with-variants measures each recording's time-reversed and mirrored copies too
(realdata_variants.py): other recordings of the same kinds, three times as many.

A calibrate that exits non-zero gives `fail (exit N)` in its cells. Needs numpy
(Debian: /usr/bin/python3 with python3-numpy).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

# File-name prefix -> (--axes mapping onto S, label scheme). From realdata/SOURCES.md.
RECORDING_KINDS = [
    ("ncsu_terrain_", "-z,y,x", "ncsu"),
    ("hugadb_", "z,-x,-y", "hugadb"),
    ("realworld_", "-z,y,x", None),
    ("gaitmap_", "x,z,-y", None),
]
# Label ids: NCSU 0 level/standing, 1 stairs down, 2 stairs up, 3 grass;
# HuGaDB 1 walk, 2 run, 3 stairs up, 4 stairs down, 5-8 sitting/standing.
STAIRS_LABELS = {"ncsu": (1, 2), "hugadb": (3, 4)}
LEVEL_LABELS = {"ncsu": (0,), "hugadb": (1,)}

STILL_STD_DEG_S = 1.5
STILL_MEAN_DEG_S = 5.0
PAUSE_S = 12.0
STEP_DEG = 3.0
# The windows a side the step detector looks at (StepDetectionOptions::side_windows).
SIDE_WINDOWS = 60
RAMP_DEG = 2.0
INJECTED_BIAS_DEG_S = np.array([0.5, -0.3, 0.4])
NEAR_STEP_S = 300.0
STAIRS_CONTEXT_S = 60.0
CALIBRATE_TIMEOUT_S = 600

TARGETS = [  # key, description, test on the measured value
    ("bias_rest", "1. bias with rest, largest axis <= 0.05 deg/s", lambda v: v <= 0.05),
    ("bias_norest", "2. bias without rest, norm <= 1 deg/s", lambda v: v <= 1.0),
    ("z_norest", "2. bias without rest, max abs(error / sigma) <= 3", lambda v: v <= 3.0),
    ("shift_norest", "2. offset shift without rest, abs(median) <= 0.1 deg", lambda v: abs(v) <= 0.1),
    ("step_found", "3. step found inside the pause", lambda v: v),
    ("step_size", "3. step size error <= 0.75 deg", lambda v: v <= 0.75),
    ("rms_all", "3. injection RMS, all walking <= 0.3 deg", lambda v: v <= 0.3),
    ("rms_near", "3. injection RMS, within 5 min of the step <= 0.3 deg", lambda v: v <= 0.3),
]
TARGET_TEST = {key: test for key, _, test in TARGETS}
# Not the targets: what explains their misses.
DIAGNOSTICS = [
    ("step_size_own", "3c. step size within 0.75 deg of 3 deg plus the base's own jump (3b), "
     "of the steps found", lambda v: v <= 0.75),
]
DIAGNOSTIC_TEST = {key: test for key, _, test in DIAGNOSTICS}


# ----------------------------------------------------------------------------- helpers

def wrap_half_turn(d):
    """Degrees wrapped into [-90, 90): theta and theta + 180 are the same axis."""
    return (np.asarray(d, dtype=float) + 90.0) % 180.0 - 90.0


def map_axes(v, axes):
    """File-frame (n, 3) columns onto S: '-z,y,x' means S.x = -file.z, S.y = file.y, ..."""
    out = np.empty_like(v)
    for i, spec in enumerate(axes.split(",")):
        sign = -1.0 if spec.startswith("-") else 1.0
        out[:, i] = sign * v[:, "xyz".index(spec[-1])]
    return out


def rotate_y(v, d_rad):
    """R_y(d) v per row, R_y(d) = [[cos d, 0, sin d], [0, 1, 0], [-sin d, 0, cos d]]."""
    c, s = np.cos(d_rad), np.sin(d_rad)
    out = v.copy()
    out[:, 0] = c * v[:, 0] + s * v[:, 2]
    out[:, 2] = -s * v[:, 0] + c * v[:, 2]
    return out


class Failure(Exception):
    """A shankcal run that did not succeed; str() is the table cell, code the exit code."""

    def __init__(self, text, code=None):
        super().__init__(text)
        self.code = code


class Recording:
    """One recording in the sensor frame S: t (n,), g (n, 3) rad/s, a (n, 3) or None,
    labels (n,) int or None."""

    def __init__(self, name, kind, axes, t, g, a, labels):
        self.name, self.kind, self.axes = name, kind, axes
        self.t, self.g, self.a, self.labels = t, g, a, labels

    def subset(self, keep):
        return Recording(self.name, self.kind, self.axes, self.t[keep], self.g[keep],
                         None if self.a is None else self.a[keep],
                         None if self.labels is None else self.labels[keep])

    def write(self, path):
        cols = [self.t[:, None], self.g] + ([] if self.a is None else [self.a])
        header = "t,gx,gy,gz" + ("" if self.a is None else ",ax,ay,az")
        fmt = ["%.6f"] + ["%.9g"] * (sum(c.shape[1] for c in cols) - 1)
        np.savetxt(path, np.hstack(cols), fmt=fmt, delimiter=",", header=header, comments="")


def load_recording(path, kind, axes):
    with open(path) as f:
        header = f.readline().strip().split(",")
    col = {n: i for i, n in enumerate(header)}
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    g = map_axes(data[:, [col["gx"], col["gy"], col["gz"]]], axes)
    a = None
    if all(k in col for k in ("ax", "ay", "az")):
        a = map_axes(data[:, [col["ax"], col["ay"], col["az"]]], axes)
    t = data[:, col["t"]]
    labels = None
    if "label" in col:
        labels = data[:, col["label"]].astype(int)
    else:
        label_path = path[:-len(".csv")] + ".labels.csv"
        if os.path.exists(label_path):
            lab = np.loadtxt(label_path, delimiter=",", skiprows=1, ndmin=2)
            # Nearest label sample (10 Hz) for each IMU sample.
            j = np.clip(np.searchsorted(lab[:, 0], t), 1, len(lab) - 1)
            j -= (t - lab[j - 1, 0]) < (lab[j, 0] - t)
            labels = lab[j, 1].astype(int)
    name = os.path.basename(path)[:-len(".csv")]
    return Recording(name, kind, axes, t, g, a, labels)


def recording_kind(exe, path, axes=None, labels=None):
    """(--axes mapping onto S, label scheme, how the mapping was chosen) for the recording at
    path. A shared kind (RECORDING_KINDS, by file-name prefix) has its documented mapping and
    labels. Any other recording takes `axes` when given, else the mapping that
    `calibrate --axes auto` finds in it, and the label scheme `labels` (None: its labels, if
    any, are not read). Raises Failure, its text the reason, when auto finds none."""
    name = os.path.basename(path)
    for prefix, kind_axes, kind in RECORDING_KINDS:
        if name.startswith(prefix):
            return kind_axes, kind, ""
    if axes:
        return axes, labels, ", given"
    with tempfile.TemporaryDirectory(prefix="shankcal-axes-") as d:
        out = os.path.join(d, "auto.json")
        r = subprocess.run([exe, "calibrate", path, "--axes", "auto", "--out", out, "--quiet"],
                           capture_output=True, text=True, timeout=CALIBRATE_TIMEOUT_S)
        if r.returncode != 0 or not os.path.exists(out):
            why = (r.stderr.strip().splitlines() or [f"exit {r.returncode}"])[-1]
            raise Failure(f"not a shared kind, and `--axes auto` found no mapping: {why}")
        with open(out) as f:
            found = json.load(f)["input"]["axes"]
    return found, labels, ", from --axes auto"


def cell_index(t, t0):
    """1 s cells on a fixed grid from t0 (the windows of shankcal)."""
    return np.floor(t - t0 + 1e-9).astype(int)


def still_cells(rec, std_deg_s=STILL_STD_DEG_S):
    """Still 1 s cells: every gyro axis std < std_deg_s (1.5 deg/s), mean rate norm < 5
    deg/s, and enough samples (>= 5 and half a window). Returns (sorted cell ids, cell of
    each sample, reference bias in rad/s or None)."""
    cells = cell_index(rec.t, rec.t[0])
    n_cells = cells[-1] + 1
    count = np.bincount(cells, minlength=n_cells).astype(float)
    mean = np.stack([np.bincount(cells, rec.g[:, i], n_cells) for i in range(3)], 1)
    sq = np.stack([np.bincount(cells, rec.g[:, i] ** 2, n_cells) for i in range(3)], 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean /= count[:, None]
        std = np.sqrt(np.maximum(sq / count[:, None] - mean ** 2, 0.0))
    dt_med = float(np.median(np.diff(rec.t)))
    enough = count >= max(5.0, 0.5 / dt_med)
    still = (enough & (std.max(1) < math.radians(std_deg_s))
             & (np.linalg.norm(mean, axis=1) < math.radians(STILL_MEAN_DEG_S)))
    ids = np.flatnonzero(still)
    if len(ids) == 0:
        return ids, cells, None
    in_still = still[cells]
    return ids, cells, rec.g[in_still].mean(0)


def quiet_reference(rec, still_ids, cells):
    """The mean rate of the quietest quarter of the still cells (at least 3, or all of
    them), by their largest per-axis std, in rad/s. Still cells that sway carry real
    rotation in their means (on NCSU s002_04 they scatter by 0.5 deg/s around a mean
    0.2 deg/s away from the quiet cells'), so this is a second reference for the bias,
    closer to what a sensor at rest reads; it is not the issue's target."""
    if len(still_ids) == 0:
        return None
    std = np.array([rec.g[cells == c].std(0).max() for c in still_ids])
    keep = max(3, len(still_ids) // 4)
    quiet = still_ids[np.argsort(std, kind="stable")[:keep]]
    return rec.g[np.isin(cells, quiet)].mean(0)


def cell_labels(rec, t0):
    """Majority label per 1 s cell from t0 (dict cell -> label)."""
    cells = cell_index(rec.t, t0)
    lab = rec.labels - rec.labels.min()
    k = lab.max() + 1
    counts = np.bincount(cells * k + lab, minlength=(cells[-1] + 1) * k).reshape(-1, k)
    return counts.argmax(1) + rec.labels.min()


# ----------------------------------------------------------------------------- shankcal

def first_time_s(csv_path):
    """The t of the first data row of a recording CSV with a header."""
    with open(csv_path) as f:
        f.readline()
        return float(f.readline().split(",")[0])


class Calibration:
    """A calibration's JSON and OFF.csv, its times (the windows' t and the steps' t_s,
    pause_begin_s, pause_end_s) in the recording's own clock: shankcal writes them from the
    first sample (the JSON's input.t_origin_ns), which is not 0 where a cut removed the
    recording's start (part 2's rest) or a file counts from elsewhere."""

    def __init__(self, csv_path, cal_json, off_path):
        self.csv_path = csv_path  # the input that was calibrated
        self.json = cal_json
        origin_s = cal_json["input"]["t_origin_ns"] / 1e9
        self.steps = [dict(s, **{k: s[k] + origin_s for k in ("t_s", "pause_begin_s",
                                                             "pause_end_s") if k in s})
                      for s in cal_json.get("steps", [])]
        with open(off_path, newline="") as f:
            rows = list(csv.DictReader(f))
        num = lambda key: np.array([float(r[key]) if r[key] != "" else np.nan for r in rows])
        self.t = num("t") + origin_s
        self.offset = num("offset_deg")
        self.grid = num("grid_deg")
        self.role = np.array([r["role"] for r in rows])
        self.informative = self.role == "informative"

    @property
    def bias_deg_s(self):
        return np.degrees(np.array(self.json["bias_rad_s"], dtype=float))

    @property
    def bias_sigma_deg_s(self):
        s = self.json.get("bias_sigma_rad_s")
        return None if s is None else np.degrees(np.array(s, dtype=float))

    def offset_at(self, t):
        ok = np.isfinite(self.offset)
        return np.interp(t, self.t[ok], self.offset[ok])


class Shankcal:
    def __init__(self, exe, workdir):
        self.exe, self.workdir, self.runs, self.seconds = exe, workdir, 0, 0.0

    def _run(self, args):
        start = time.monotonic()
        try:
            r = subprocess.run([self.exe] + args, capture_output=True, text=True,
                               timeout=CALIBRATE_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            raise Failure(f"fail (timeout {CALIBRATE_TIMEOUT_S} s)")
        finally:
            self.runs += 1
            self.seconds += time.monotonic() - start
        if r.returncode != 0:
            raise Failure(f"fail (exit {r.returncode})", r.returncode)

    def calibrate(self, rec, tag):
        """Writes rec as TAG.csv and calibrates it."""
        base = os.path.join(self.workdir, tag)
        rec.write(base + ".csv")
        self._run(["calibrate", base + ".csv", "--out", base + ".json",
                   "--offset-csv", base + ".off.csv", "--quiet"])
        with open(base + ".json") as f:
            return Calibration(base + ".csv", json.load(f), base + ".off.csv")

    def grid(self, csv_path, tag):
        out = os.path.join(self.workdir, tag + ".grid.csv")
        self._run(["grid", csv_path, "--out", out])
        data = np.genfromtxt(out, delimiter=",", names=True)
        # The grid's t counts from the first sample, as the calibration's does.
        return data["t"] + first_time_s(csv_path), data["grid_deg"]


# ----------------------------------------------------------------------------- cells

def mark(passed, text):
    """Cell text with a tick or a cross."""
    return f"{text} {'✓' if passed else '✗'}"


class Row:
    def __init__(self, name):
        self.name = name
        self.cells = {}
        self.met = {}      # target key -> True / False (measured); absent = does not apply
        self.diagnosed = {}  # diagnostic key -> True / False, where measured
        self.notes = []

    def put(self, column, text):
        self.cells[column] = text

    def measure(self, key, column, value, text):
        self.met[key] = bool(TARGET_TEST[key](value))
        self.cells[column] = mark(self.met[key], text)

    def diagnose(self, key, column, value, text):
        self.diagnosed[key] = bool(DIAGNOSTIC_TEST[key](value))
        self.cells[column] = mark(self.diagnosed[key], text)

    def fail(self, keys, columns, text):
        for k in keys:
            self.met[k] = False
        for c in columns:
            self.cells[c] = text


COLUMNS = [
    ("name", "recording"),
    ("still", "still win"),
    ("b_rest", "1. bias err, rest (deg/s, max axis)"),
    ("b_quiet", "1b. bias err vs the quietest still quarter (deg/s, max axis; the two refs apart)"),
    ("b_norest", "2. bias err, no rest (deg/s, norm)"),
    ("z_norest", "2. max abs z"),
    ("shift_norest", "2. offset shift (deg)"),
    ("pause", "3. pause"),
    ("grid_check", "3. grid moves (deg)"),
    ("step", "3. step found (t s, size deg)"),
    ("step_err", "3. step size err (deg)"),
    ("own_jump", "3b. the base's own jump across the pause (grid medians, deg)"),
    ("step_err_own", "3c. step size err vs 3 deg + 3b (deg)"),
    ("rms_all", "3. RMS all (deg)"),
    ("rms_near", "3. RMS +-5 min (deg)"),
    ("b_inj", "3. bias err (deg/s)"),
    ("stairs_pull", "4. stairs - level, spline (deg)"),
    ("stairs_grid", "4. stairs - level, grid (deg)"),
    ("stairs_cut", "4. level shift, stairs cut (deg)"),
    ("notes", "notes"),
]


# ----------------------------------------------------------------------------- parts

def part_rest(row, full, ref_bias_deg, quiet_bias_deg):
    if isinstance(full, Failure):
        row.fail(["bias_rest"], ["b_rest", "b_quiet"], str(full))
        return
    err = np.abs(full.bias_deg_s - ref_bias_deg).max()
    row.measure("bias_rest", "b_rest", err, f"{err:.3f}")
    quiet_err = np.abs(full.bias_deg_s - quiet_bias_deg).max()
    row.put("b_quiet", f"{quiet_err:.3f} (ref. {np.abs(ref_bias_deg - quiet_bias_deg).max():.3f})")


def near_still(cells, still_ids):
    """Per sample, whether its cell is a still cell or next to one: part 2's cut (the rest
    and a second either side, so that no rest window is left half)."""
    return np.isin(cells, np.concatenate([still_ids - 1, still_ids, still_ids + 1]))


def part_no_rest(row, sc, rec, full, still_ids, cells, ref_bias_deg):
    cols = ["b_norest", "z_norest", "shift_norest"]
    keys = ["bias_norest", "z_norest", "shift_norest"]
    near = near_still(cells, still_ids)
    try:
        if isinstance(full, Failure):
            raise full
        cut = sc.calibrate(rec.subset(~near), "norest")
    except Failure as e:
        row.fail(keys, cols, str(e))
        return
    err = cut.bias_deg_s - ref_bias_deg
    row.measure("bias_norest", "b_norest", float(np.linalg.norm(err)),
                f"{np.linalg.norm(err):.2f}")
    sigma = cut.bias_sigma_deg_s
    if sigma is None:
        row.put("z_norest", "n/a (no sigma)")
        row.met["z_norest"] = None
    else:
        z = float(np.abs(err / sigma).max())
        row.measure("z_norest", "z_norest", z, f"{z:.1f}")
    inf = cut.informative
    if not inf.any():
        row.fail(["shift_norest"], ["shift_norest"], "no informative windows")
        return
    shift = float(np.median(wrap_half_turn(cut.offset[inf] - full.offset_at(cut.t[inf]))))
    row.measure("shift_norest", "shift_norest", shift, f"{shift:+.2f}")


def still_runs(still_ids):
    """The runs of consecutive still cells: (first cells, ends), the ends exclusive."""
    breaks = np.flatnonzero(np.diff(still_ids) != 1)
    starts = np.concatenate([[still_ids[0]], still_ids[breaks + 1]])
    ends = np.concatenate([still_ids[breaks], [still_ids[-1]]]) + 1
    return starts, ends


def find_pause(rec, still_ids):
    """A >= 12 s run of still cells whose middle lies in the middle half of the recording
    (the one nearest the middle), or None."""
    if len(still_ids) == 0:
        return None
    starts, ends = still_runs(still_ids)
    t0, t1 = rec.t[0], rec.t[-1]
    mid = 0.5 * (t0 + t1)
    best = None
    for s, e in zip(starts, ends):
        if e - s < PAUSE_S:
            continue
        centre = t0 + 0.5 * (s + e)
        if abs(centre - mid) > 0.25 * (t1 - t0):
            continue
        if best is None or abs(centre - mid) < abs(best[2] - mid):
            best = (t0 + s, t0 + e, centre)
    return best


def splice_pause(rec, full, still_ids, cells):
    """Splice 12 s of the recording's own still samples (its still cell nearest the
    insertion point, repeated) into the longest pause between walking bouts (informative
    windows of `full`) that has a quarter of the walking on either side (else the longest).
    Returns (recording, pause begin, pause end, length of the walking gap spliced into)."""
    walk_t = full.t[full.informative]
    if len(walk_t) < 2:
        raise Failure("no walking bouts")
    gaps = np.diff(walk_t)
    rank = np.arange(len(gaps)) + 1
    balanced = (rank >= 0.25 * len(walk_t)) & (rank <= 0.75 * len(walk_t))
    pick = np.argmax(np.where(balanced, gaps, -1.0)) if balanced.any() else np.argmax(gaps)
    t_insert = 0.5 * (walk_t[pick] + walk_t[pick + 1])
    spliced, begin, end = splice_still_at(rec, still_ids, cells, t_insert)
    return spliced, begin, end, float(gaps[pick])


def splice_still_at(rec, still_ids, cells, t_insert):
    """12 s of the recording's own still samples (its still cell nearest t_insert,
    repeated) inserted at t_insert, later times shifted. Returns (recording, pause begin,
    pause end)."""
    i = int(np.searchsorted(rec.t, t_insert))
    dt = float(np.median(np.diff(rec.t)))
    t0 = rec.t[0]
    source = still_ids[np.argmin(np.abs(t0 + still_ids + 0.5 - t_insert))]
    src = np.flatnonzero(cells == source)
    n = int(round(PAUSE_S / dt))
    take = src[np.arange(n) % len(src)]
    # The block follows sample i - 1 at the median rate; later samples move by its length,
    # so that a dropout after sample i - 1 stays a dropout.
    t_block = rec.t[i - 1] + dt * np.arange(1, n + 1)
    t = np.concatenate([rec.t[:i], t_block, rec.t[i:] + n * dt])
    cat = lambda v: None if v is None else np.concatenate([v[:i], v[take], v[i:]])
    spliced = Recording(rec.name, rec.kind, rec.axes, t, cat(rec.g), cat(rec.a),
                        cat(rec.labels))
    return spliced, t_block[0], t_block[-1]


def part_step(row, sc, rec, full, still_ids, cells):
    cols = ["pause", "grid_check", "step", "step_err", "own_jump", "step_err_own", "rms_all",
            "rms_near", "b_inj"]
    keys = ["step_found", "step_size", "rms_all", "rms_near"]
    try:
        if isinstance(full, Failure):
            raise full
        pause = find_pause(rec, still_ids)
        if pause is not None:
            base, base_cal = rec, full
            p0, p1 = pause[0], pause[1]
            row.put("pause", f"own, {p0:.0f}-{p1:.0f} s")
        else:
            base, p0, p1, gap = splice_pause(rec, full, still_ids, cells)
            row.put("pause", f"spliced at {p0:.0f} s (into a {gap:.0f} s gap)")
            base_cal = sc.calibrate(base, "spliced")
        t_step = 0.5 * (p0 + p1)
        span = base.t[-1] - base.t[0]
        d_of = lambda t: RAMP_DEG * (t - base.t[0]) / span + STEP_DEG * (t >= t_step)
        d = np.radians(d_of(base.t))
        injected = Recording(base.name, base.kind, base.axes, base.t,
                             rotate_y(base.g, d) + np.radians(INJECTED_BIAS_DEG_S),
                             None if base.a is None else rotate_y(base.a, d), base.labels)
        inj_cal = sc.calibrate(injected, "injected")
        tg0, g0 = sc.grid(base_cal.csv_path, "base")
        tg1, g1 = sc.grid(inj_cal.csv_path, "injected")
    except Failure as e:
        row.fail(keys, [c for c in cols if c not in row.cells], str(e))
        return

    walk = base_cal.informative
    tw = base_cal.t[walk]
    # Sign check: the raw grid minimiser should move by +d on walking windows.
    both = np.isin(tg0, tw) & np.isfinite(g0) & np.isfinite(g1)
    if both.any():
        moved = float(np.median(wrap_half_turn(g1[both] - g0[both] - d_of(tg0[both]))))
        row.put("grid_check", f"{moved:+.1f}")
        if abs(moved) > 1.0:
            row.notes.append("grid does not move by +d: injection sign?")
    else:
        row.put("grid_check", "n/a")

    # The pause as the calibration sees it: between the walking windows around the step.
    before, after = tw[tw < t_step], tw[tw > t_step]
    lo = before[-1] if len(before) else base.t[0]
    hi = after[0] if len(after) else base.t[-1]
    # What the recording itself does across the pause (no target): the medians of the
    # base's grid minimisers over up to SIDE_WINDOWS walking windows on either side. The
    # injected step comes on top of it, and a spline without a step there smooths it away.
    base_walk = np.isin(tg0, tw) & np.isfinite(g0)
    g_before = g0[base_walk & (tg0 < t_step)][-SIDE_WINDOWS:]
    g_after = g0[base_walk & (tg0 > t_step)][:SIDE_WINDOWS]
    own_jump = None
    if len(g_before) and len(g_after):
        own_jump = float(np.median(g_after) - np.median(g_before))
        row.put("own_jump", f"{own_jump:+.1f}")
    else:
        row.put("own_jump", "n/a")
    steps = inj_cal.steps
    if steps:
        nearest = min(steps, key=lambda s: abs(s["t_s"] - t_step))
        inside = lo <= nearest["t_s"] <= hi
        extra = f", {len(steps)} steps" if len(steps) > 1 else ""
        row.measure("step_found", "step", inside,
                    f"{'yes' if inside else 'outside'} ({nearest['t_s']:.0f}, "
                    f"{nearest['size_deg']:+.2f}{extra})")
        size_err = abs(nearest["size_deg"] - STEP_DEG)
        row.measure("step_size", "step_err", size_err, f"{size_err:.2f}")
        if own_jump is None:
            row.put("step_err_own", "n/a")
        else:
            err_own = abs(nearest["size_deg"] - STEP_DEG - own_jump)
            row.diagnose("step_size_own", "step_err_own", err_own, f"{err_own:.2f}")
    else:
        row.measure("step_found", "step", False, "no")
        row.fail(["step_size"], ["step_err"], "n/a (no step)")
        row.put("step_err_own", "n/a (no step)")

    resid = wrap_half_turn(inj_cal.offset_at(tw) - base_cal.offset[walk] - d_of(tw))
    rms = float(np.sqrt(np.mean(resid ** 2)))
    row.measure("rms_all", "rms_all", rms, f"{rms:.2f}")
    near = np.abs(tw - t_step) <= NEAR_STEP_S
    if near.any():
        rms_near = float(np.sqrt(np.mean(resid[near] ** 2)))
        row.measure("rms_near", "rms_near", rms_near, f"{rms_near:.2f}")
    else:
        row.fail(["rms_near"], ["rms_near"], "no walking")

    # Expected bias: the original's, rotated with the sensor (mean over samples), plus
    # the injected constant.
    c, s = np.cos(d).mean(), np.sin(d).mean()
    b0 = base_cal.bias_deg_s
    expected = np.array([c * b0[0] + s * b0[2], b0[1], -s * b0[0] + c * b0[2]])
    expected += INJECTED_BIAS_DEG_S
    row.put("b_inj", f"{np.linalg.norm(inj_cal.bias_deg_s - expected):.3f}")


def part_stairs(row, sc, rec, full):
    cols = ["stairs_pull", "stairs_grid", "stairs_cut"]
    stairs_ids, level_ids = STAIRS_LABELS[rec.kind], LEVEL_LABELS[rec.kind]
    sample_stairs = np.isin(rec.labels, stairs_ids)
    if not sample_stairs.any():
        for c in cols:
            row.put(c, "n/a (no stairs)")
        return
    try:
        if isinstance(full, Failure):
            raise full
        t0 = rec.t[0]
        lab = cell_labels(rec, t0)
        label_at = lambda t: lab[np.clip(cell_index(t, t0), 0, len(lab) - 1)]
        win_lab = label_at(full.t)
        stairs = full.informative & np.isin(win_lab, stairs_ids)
        level = full.informative & np.isin(win_lab, level_ids)
        if not stairs.any():
            raise Failure("n/a (no stairs walking)")
        ts = full.t[stairs]
        j = np.clip(np.searchsorted(ts, full.t), 1, len(ts) - 1)
        dist = np.minimum(np.abs(full.t - ts[j - 1]), np.abs(full.t - ts[j]))
        context = level & (dist <= STAIRS_CONTEXT_S)
        if not context.any():
            raise Failure("n/a (no level walking near)")
        ref = np.median(full.offset[context])
        pull = np.median(wrap_half_turn(full.offset[stairs] - ref))
        row.put("stairs_pull", f"{pull:+.2f} ({stairs.sum()} win)")
        gs, gl = stairs & np.isfinite(full.grid), context & np.isfinite(full.grid)
        grid_pull = (np.median(wrap_half_turn(full.grid[gs] - ref))
                     - np.median(wrap_half_turn(full.grid[gl] - ref)))
        row.put("stairs_grid", f"{grid_pull:+.1f}")
        cut = sc.calibrate(rec.subset(~sample_stairs), "nostairs")
        cut_level = cut.informative & np.isin(label_at(cut.t), level_ids)
        shift = np.median(wrap_half_turn(cut.offset[cut_level]
                                         - full.offset_at(cut.t[cut_level])))
        row.put("stairs_cut", f"{shift:+.2f}")
    except Failure as e:
        for c in cols:
            row.cells.setdefault(c, str(e))


# ----------------------------------------------------------------------------- main

def measure(sc, rec):
    row = Row(rec.name)
    still_ids, cells, ref_bias = still_cells(rec)
    row.put("still", str(len(still_ids)))
    try:
        full = sc.calibrate(rec, "full")
    except Failure as e:
        if e.code != 3:
            full = e
            row.notes.append(f"calibrate {e}")
        else:  # offset unobservable: nothing here applies
            for key, _ in COLUMNS[2:-1]:
                row.put(key, "skip")
            row.put("notes", "skipped: no walking (calibrate exit 3, offset unobservable)")
            return row
    if ref_bias is None:
        for key, _ in COLUMNS[2:-4]:
            row.put(key, "n/a")
        row.notes.append("no still windows: parts 1-3 do not apply")
    else:
        part_rest(row, full, np.degrees(ref_bias),
                  np.degrees(quiet_reference(rec, still_ids, cells)))
        part_no_rest(row, sc, rec, full, still_ids, cells, np.degrees(ref_bias))
        part_step(row, sc, rec, full, still_ids, cells)
    if rec.labels is not None and rec.kind in STAIRS_LABELS:
        part_stairs(row, sc, rec, full)
    else:
        for c in ["stairs_pull", "stairs_grid", "stairs_cut"]:
            row.put(c, "n/a (no labels)")
    row.put("notes", "; ".join(row.notes))
    return row


def table(rows):
    lines = ["| " + " | ".join(h for _, h in COLUMNS) + " |",
             "|" + "|".join("---" for _ in COLUMNS) + "|"]
    for r in rows:
        r.cells["name"] = r.name
        lines.append("| " + " | ".join(r.cells.get(k, "") for k, _ in COLUMNS) + " |")
    return "\n".join(lines)


def summary(rows):
    """Per target: recordings that meet it, of those measured (a failed run counts as not
    met); the rest did not apply (no walking, no rest) or lacked the JSON field."""
    lines = ["| target | met | of | not measured |", "|---|---|---|---|"]
    for key, text, _ in TARGETS:
        measured = [r.met[key] for r in rows if r.met.get(key) is not None]
        no_field = sum(key in r.met and r.met[key] is None for r in rows)
        no_apply = sum(key not in r.met for r in rows)
        why = [f"{no_field} without bias_sigma_rad_s"] if no_field else []
        why += [f"{no_apply} not applicable"] if no_apply else []
        lines.append(f"| {text} | {sum(measured)} | {len(measured)} | {', '.join(why) or '-'} |")
    lines += ["", "| diagnostic (not a target) | yes | of |", "|---|---|---|"]
    for key, text, _ in DIAGNOSTICS:
        measured = [r.diagnosed[key] for r in rows if key in r.diagnosed]
        lines.append(f"| {text} | {sum(measured)} | {len(measured)} |")
    return "\n".join(lines)


def emit(text, out_path):
    """Prints the tables, and writes them to out_path too when it is given."""
    sys.stdout.write(text)
    if out_path:
        with open(out_path, "w") as f:
            f.write(text)


def main(argv):
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("shankcal", help="the shankcal binary to measure")
    p.add_argument("--realdata", default=os.path.join(repo, "..", "shared", "realdata"),
                   help="folder of the shared recordings (default: %(default)s)")
    p.add_argument("--out", help="also write the Markdown tables here")
    p.add_argument("--keep", metavar="DIR",
                   help="keep each recording's inputs and outputs in DIR/<name>/")
    p.add_argument("--only", nargs="+", metavar="NAME",
                   help="only the recordings whose file name contains one of these")
    p.add_argument("--with-variants", action="store_true",
                   help="also each recording reversed in time and mirrored "
                        "(realdata_variants.py): other recordings of the same kinds")
    p.add_argument("--axes", metavar="MAP",
                   help="the --axes of every recording whose name is not one of the shared "
                        "kinds (default: what `calibrate --axes auto` finds in each)")
    p.add_argument("--labels", choices=sorted(STAIRS_LABELS),
                   help="the label ids of such recordings (a `label` column or a "
                        ".labels.csv beside them): NCSU's or HuGaDB's (default: unlabelled)")
    args = p.parse_args(argv)

    exe = os.path.abspath(args.shankcal)
    if not os.access(exe, os.X_OK):
        p.error(f"{exe} is not an executable")
    if not os.path.isdir(args.realdata):
        p.error(f"{args.realdata}: no such folder")
    version = subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.strip()

    variants_dir, source = None, os.path.abspath(args.realdata)
    if args.with_variants:
        variants_dir = tempfile.TemporaryDirectory(prefix="shankcal-variants-")
        subprocess.run([sys.executable, os.path.join(repo, "benchmarks", "realdata_variants.py"),
                        variants_dir.name, "--realdata", args.realdata, "--keep-originals"],
                       check=True, capture_output=True)
        args.realdata = variants_dir.name
    files = sorted(f for f in os.listdir(args.realdata)
                   if f.endswith(".csv") and not f.endswith(".labels.csv"))
    if args.only:
        files = [f for f in files if any(n in f for n in args.only)]
    rows, skipped = [], []
    start = time.monotonic()
    runs, run_s = 0, 0.0
    for f in files:
        path = os.path.join(args.realdata, f)
        try:
            axes, kind, how = recording_kind(exe, path, args.axes, args.labels)
        except Failure as e:
            skipped.append((f, str(e)))
            continue
        rec = load_recording(path, kind, axes)
        has_labels = rec.labels is not None and kind in STAIRS_LABELS
        if not has_labels and len(still_cells(rec)[0]) == 0:
            skipped.append((f, "no labels and no still windows"))
            continue
        print(f"[{time.monotonic() - start:6.1f} s] {rec.name} (--axes={axes}{how})",
              file=sys.stderr, flush=True)
        if args.keep:  # the spliced inputs and every output, to look into a row
            d = os.path.join(args.keep, rec.name)
            os.makedirs(d, exist_ok=True)
            sc = Shankcal(exe, d)
            rows.append(measure(sc, rec))
        else:
            with tempfile.TemporaryDirectory(prefix="shankcal-realdata-") as d:
                sc = Shankcal(exe, d)
                rows.append(measure(sc, rec))
        runs, run_s = runs + sc.runs, run_s + sc.seconds

    described = f"`{source}`" + (", each also reversed in time and mirrored (`_rev`, `_mir`)"
                                 if args.with_variants else "")
    out = [f"shankcal: `{exe}` ({version}); recordings: {described}", "",
           table(rows), "", summary(rows)]
    if skipped:
        out += ["", "Skipped: " + "; ".join(f"`{f}` ({why})" for f, why in skipped) + "."]
    out += ["", f"{len(rows)} recordings, {runs} shankcal runs ({run_s:.0f} s), "
            f"{time.monotonic() - start:.0f} s in all."]
    emit("\n".join(out) + "\n", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
