"""shankcal: a shank-worn IMU's mounting offset theta(t) and gyro bias, from walking.

The same library as the ``shankcal`` command line, over numpy arrays and pandas
DataFrames (README, "Python"). Units are in the names: ``t_s`` in seconds,
``gyro_rad_s`` in rad/s, ``accel_m_s2`` in m/s^2, ``offset_deg`` in degrees. The sensor
frame S has y along the shank; theta is a rotation about y, and the flexion axis in S is
u = (sin theta, 0, cos theta).

    import shankcal
    rec = shankcal.read_csv("day.csv", axes="-z,y,x")
    cal = shankcal.calibrate(rec.t_s, rec.gyro_rad_s, knot_spacing_s=120.0)
    theta_deg = cal.offset_deg(rec.t_s)

Errors carry the command line's messages: InputError (bad data; a ValueError, exit 2 of
the CLI), UsageError (a bad option value; a ValueError, exit 1), UnobservableError (no
walking, exit 3), SolverError (exit 4), OutputError (an OSError, exit 5). An unknown
keyword is a TypeError, as for any Python function.
"""
from __future__ import annotations

import dataclasses
import os
from typing import Optional

import numpy as np
import pandas as pd

from . import _shankcal
from ._shankcal import InputError, OutputError, SolverError, UnobservableError, UsageError

__all__ = [
    "Calibration", "InputError", "OutputError", "Recording", "SolverError",
    "UnobservableError", "UsageError", "calibrate", "grid", "load_calibration", "read_csv",
    "simulate", "OPTION_KEYWORDS",
]

for _error in (InputError, OutputError, SolverError, UnobservableError, UsageError):
    _error.__module__ = __name__

#: The options calibrate() takes as keywords: the keys of the calibration JSON's
#: ``options`` (named like the C++ CalibrationOptions fields; the window's are window_s,
#: gap_factor and window_min_fraction), then threads and verbose.
OPTION_KEYWORDS = tuple(_shankcal.option_keywords())

# gaitmap's convention for its DataFrames: gyr_* in deg/s, acc_* in m/s^2.
_GAITMAP_GYRO = ["gyr_x", "gyr_y", "gyr_z"]
_GAITMAP_ACCEL = ["acc_x", "acc_y", "acc_z"]


@dataclasses.dataclass(eq=False)  # arrays have no single truth value
class Recording:
    """A gyro recording in the sensor frame.

    t_s: sample times, s, shape (n,), strictly increasing.
    gyro_rad_s: angular rate, rad/s, shape (n, 3), sensor frame.
    accel_m_s2: specific force, m/s^2, shape (n, 3), or None without an accelerometer.
    source: where the samples came from (a path or a scenario name), for messages.
    gyro_unit, axes, time_unit, columns, rate_hz, header, nonfinite: how the file was read
        (read_csv's arguments; the defaults for data not from a file), which a calibration
        of it records so that ``shankcal apply`` reads the file alike.
    """

    t_s: np.ndarray
    gyro_rad_s: np.ndarray
    accel_m_s2: Optional[np.ndarray]
    source: str = ""
    gyro_unit: str = "rad/s"
    axes: str = "x,y,z"
    time_unit: str = "s"
    columns: str = ""
    rate_hz: Optional[float] = None
    header: bool = True
    nonfinite: str = "refuse"


def read_csv(path, axes: str = "x,y,z", gyro_unit: str = "rad/s", threads: int = 2,
             keep_accel: bool = True, *, time_unit: str = "s", columns: Optional[str] = None,
             rate_hz: Optional[float] = None, header: bool = True,
             nonfinite: str = "refuse") -> Recording:
    """Reads a recording CSV (t,gx,gy,gz[,ax,ay,az]) as ``shankcal calibrate`` does.

    axes: the file's axes onto the sensor's with signs, as --axes: "-z,y,x" means
        S.x = -file.z, S.y = file.y, S.z = file.x. A mirrored mapping is a UsageError.
    gyro_unit: unit of gx,gy,gz, "rad/s" or "deg/s"; the Recording is in rad/s.
    threads: threads that parse the file (the result is the same for any count).
    keep_accel: False drops ax,ay,az after checking them (accel_m_s2 is then None).
    time_unit: unit of the t column, "s", "ms", "us" or "ns", as --time-unit: read
        exactly (epoch times included), and t_s counts from the first row.
    columns: which column feeds which field, as --columns: "t=time,gx=3,gy=4,gz=5" (by
        header name or 1-based number; fields not given: the column of their name).
    rate_hz: the sample rate, Hz, for a file without a time column, as --rate: row k is
        at k / rate_hz s.
    header: False when line 1 is data (--no-header); then give every column by number.
    nonfinite: rows with NaN or inf in a column used: "refuse" (an InputError naming the
        line) or "drop" (they leave a gap in t, like a dropout), as --nonfinite.

    Returns a Recording: t_s in s, gyro_rad_s in rad/s and accel_m_s2 in m/s^2, sensor
    frame, which records how it was read. Raises InputError naming the file, line and
    column of the first problem, UsageError for a bad argument (its message names the
    command line's flag).
    """
    path = os.fspath(path)
    columns = columns or ""
    rate = 0.0 if rate_hz is None else float(rate_hz)
    t_s, gyro_rad_s, accel_m_s2, source = _shankcal.read_csv(
        path, gyro_unit, axes, threads, keep_accel, time_unit, columns, rate, header, nonfinite)
    return Recording(t_s, gyro_rad_s, accel_m_s2, source, gyro_unit, axes, time_unit, columns,
                     rate_hz, header, nonfinite)


def _samples(caller, t_s, gyro_rad_s, accel_m_s2, sampling_rate_hz, gyro_unit, axes):
    """(name, t, gyro, accel, gyro_unit, axes, recorded run) for numpy arrays, a Recording
    or a gaitmap-style DataFrame, without copying a float64 array."""
    if isinstance(t_s, pd.DataFrame):
        data = t_s
        if gyro_rad_s is not None or accel_m_s2 is not None:
            raise UsageError(f"{caller}: a DataFrame holds the gyro and accelerometer; give "
                             "no arrays beside it")
        if sampling_rate_hz is None or not sampling_rate_hz > 0:
            raise UsageError(f"{caller}: a DataFrame needs sampling_rate_hz > 0, got "
                             f"{sampling_rate_hz!r}")
        missing = [c for c in _GAITMAP_GYRO if c not in data.columns]
        if missing:
            raise InputError(f"{caller}: the DataFrame has no column {missing[0]!r} (gaitmap "
                             "style: gyr_x, gyr_y, gyr_z [deg/s], acc_x, acc_y, acc_z [m/s^2])")
        unit = "deg/s" if gyro_unit is None else gyro_unit
        t = np.arange(len(data), dtype=np.float64) / float(sampling_rate_hz)
        gyro = data[_GAITMAP_GYRO].to_numpy(dtype=np.float64)
        accel = None
        if all(c in data.columns for c in _GAITMAP_ACCEL):
            accel = data[_GAITMAP_ACCEL].to_numpy(dtype=np.float64)
        name = f"{caller}(DataFrame)"
        return name, t, gyro, accel, unit, axes, _shankcal.RunInfo(name, unit, axes, "")
    if sampling_rate_hz is not None:
        raise UsageError(f"{caller}: sampling_rate_hz is for a DataFrame; arrays have t_s")
    if gyro_unit not in (None, "rad/s"):
        raise UsageError(f"{caller}: gyro_rad_s is in rad/s; gyro_unit is for a DataFrame")
    if isinstance(t_s, Recording):
        recording = t_s
        if gyro_rad_s is not None:
            raise UsageError(f"{caller}: a Recording holds the gyro; give no array beside it")
        run = _shankcal.RunInfo(
            recording.source, recording.gyro_unit, recording.axes, "", recording.time_unit,
            recording.columns or "", 0.0 if recording.rate_hz is None else recording.rate_hz,
            recording.header, recording.nonfinite)
        return (recording.source or caller, recording.t_s, recording.gyro_rad_s,
                recording.accel_m_s2 if accel_m_s2 is None else accel_m_s2, "rad/s", "x,y,z",
                run)
    if gyro_rad_s is None:
        raise TypeError(f"{caller}() missing required argument: 'gyro_rad_s'")
    return caller, t_s, gyro_rad_s, accel_m_s2, "rad/s", axes, _shankcal.RunInfo(
        caller, "rad/s", axes, "")


def grid(t_s, gyro_rad_s=None, window_s: float = 1.0, *, step_deg: int = 1, threads: int = 2,
         sampling_rate_hz=None, gyro_unit=None, axes: str = "x,y,z") -> pd.DataFrame:
    """The paper's estimator, as ``shankcal grid``: per window, theta swept over (-90, 90]
    in step_deg steps, and the STL minimiser.

    t_s: times, s, (n,); gyro_rad_s: rate, rad/s, (n, 3), sensor frame. Or a Recording, or
        a gaitmap-style DataFrame (gyr_x.. in gyro_unit, default deg/s) with
        sampling_rate_hz (Hz): row k is at t = k / sampling_rate_hz, s.
    window_s: window length, s (default 1, the paper's); step_deg: sweep step, deg
        (divides 180); threads: worker threads (the result is the same for any count).
    axes: the arrays' axes onto the sensor's, as read_csv's.

    Returns a DataFrame, one row per window, GRID.csv's columns: t (window centre, s),
    grid_deg (the minimiser, deg), stl_min_rad (STL there, rad), stl_mean_rad (STL
    averaged over theta, rad).
    """
    name, t, gyro, _, unit, axes, _ = _samples("grid", t_s, gyro_rad_s, None, sampling_rate_hz,
                                               gyro_unit, axes)
    return pd.DataFrame(_shankcal.grid(name, t, gyro, unit, axes, window_s, step_deg, threads))


def calibrate(t_s, gyro_rad_s=None, accel_m_s2=None, *, sampling_rate_hz=None, gyro_unit=None,
              axes: str = "x,y,z", **options) -> "Calibration":
    """The whole-recording calibration, as ``shankcal calibrate``: theta(t) as a cubic
    B-spline broken at re-seat steps, and the gyro bias b(t), from one Ceres problem.

    t_s: times, s, (n,), strictly increasing; gyro_rad_s: rate, rad/s, (n, 3), sensor
        frame; accel_m_s2: m/s^2, (n, 3), or None (checked, not used: the calibration
        reads the gyro only). Or a Recording from read_csv (its file and how it was read
        are then recorded in the JSON), or a gaitmap-style DataFrame (gyr_x, gyr_y, gyr_z
        in gyro_unit, default "deg/s"; acc_x.. in m/s^2) with sampling_rate_hz (Hz):
        row k is at t = k / sampling_rate_hz, s, whatever the index.
    axes: the arrays' axes onto the sensor's, as read_csv's.
    options: keywords named like the C++ CalibrationOptions fields, as the calibration
        JSON's ``options`` records them (OPTION_KEYWORDS), each in the unit its name says:
        knot_spacing_s (s, default 120), offset_random_walk_deg_sqrt_h (deg/sqrt(h), 2),
        offset_drift_prior_deg_per_h (deg/h, 10; 0 holds the offset's drift at zero),
        bias_model ("spline" or "constant"), bias_knot_spacing_s (s, 3600),
        bias_random_walk_deg_s_sqrt_h (deg/s per sqrt(h), 0.05), bias_prior_deg_s
        (deg/s, 1), smoothing_deg_s (deg/s, 1), outlier_threshold (4.685), detect_steps
        (True), min_step_deg (deg, 2.25), estimate_tilt (False: the band's tilt about the
        sensor's x jointly with the offset, used by apply), window_s (s, 1), ..., threads (2; the result is
        the same for any count) and verbose (False: Ceres' log on stdout).

    The GIL is released while it runs. t_s and gyro_rad_s are read in place when float64
    and C-contiguous and copied once into the library's recording; accel_m_s2 is read
    for gravity (the leg frame's up) in blocks, never copied whole.

    Returns a Calibration. Raises TypeError for an unknown keyword, UsageError for a bad
    value, InputError for bad data (times running backwards, NaN, deg/s given as rad/s,
    fewer samples than a window), UnobservableError when the recording holds no walking,
    SolverError when the solver fails.
    """
    unknown = sorted(set(options) - set(OPTION_KEYWORDS))
    if unknown:
        raise TypeError(f"calibrate() got an unexpected keyword argument {unknown[0]!r}; "
                        f"its options are {', '.join(OPTION_KEYWORDS)}")
    name, t, gyro, accel, unit, axes, run = _samples(
        "calibrate", t_s, gyro_rad_s, accel_m_s2, sampling_rate_hz, gyro_unit, axes)
    given = ", ".join(f"{k}={v!r}" for k, v in options.items() if k not in ("threads", "verbose"))
    run.command_line = f"shankcal.calibrate({given})"
    return Calibration(_shankcal.calibrate(name, t, gyro, accel, unit, axes, options, run))


def load_calibration(path) -> "Calibration":
    """Reads a calibration JSON (``shankcal calibrate --out`` or Calibration.to_json).

    Raises InputError naming the file and the JSON field for a malformed one. The file
    holds the model (knots, steps, bias) but no per-window estimates, so the result's
    ``windows`` is None and its sigma_deg is NaN (the file has each knot's sigma, not the
    knots' covariance that a time's sigma needs).
    """
    return Calibration(_shankcal.load_calibration(os.fspath(path)))


def simulate(scenario=None, *, hours=None, seed: int = 1, offset_deg=None,
             drift_deg_per_h=None, reseat_steps=None, gait_model=None):
    """Synthetic gait with known truth, as ``shankcal simulate``.

    scenario: a scenario JSON path (datasets/*.json), or None for the default one with
        hours. hours: a daily-life schedule of this many hours. seed: random seed (the
        recording is the same for the same seed). offset_deg: initial mounting offset, deg.
        drift_deg_per_h: offset drift, deg/h. reseat_steps: number of sudden re-seats.
        gait_model: "a" (default) or "b".

    Returns (Recording, truth): truth is a DataFrame every 0.1 s with TRUTH.csv's columns:
    t (s), offset_deg (deg), bx, by, bz (bias, rad/s) and activity ("walk", "rest", ...).
    """
    (t_s, gyro_rad_s, accel_m_s2, source), columns = _shankcal.simulate(
        "" if scenario is None else os.fspath(scenario), -1.0 if hours is None else hours,
        seed, np.nan if offset_deg is None else offset_deg,
        np.nan if drift_deg_per_h is None else drift_deg_per_h,
        -1 if reseat_steps is None else reseat_steps, gait_model or "")
    bias = columns.pop("bias_rad_s")
    truth = pd.DataFrame({"t": columns["t"], "offset_deg": columns["offset_deg"],
                          "bx": bias[:, 0], "by": bias[:, 1], "bz": bias[:, 2],
                          "activity": columns["activity"]})
    return Recording(t_s, gyro_rad_s, accel_m_s2, source), truth


def _float_array(t_s):
    return np.asarray(t_s, dtype=np.float64)


class Calibration:
    """A calibration: the mounting offset theta(t) and the gyro bias b(t).

    From calibrate(), or read back with load_calibration(). Times are s, as the recording's.
    """

    def __init__(self, native):
        self._native = native
        self._summary = native.summary()

    def offset_deg(self, t_s):
        """theta(t), deg, at times t_s (s; a scalar or an array of any shape, which the
        result has); continuous through +-90 deg, held at the calibrated span's ends."""
        return self._scalar_or_array(t_s, self._native.offset_deg)

    def sigma_deg(self, t_s):
        """1-sigma of theta(t), deg, at times t_s, s (as offset_deg's), from the knots'
        covariance; NaN for a calibration read from its file (which holds no covariance)."""
        return self._scalar_or_array(t_s, self._native.sigma_deg)

    def bias_rad_s(self, t_s):
        """b(t), rad/s, sensor frame, shape (n, 3) for n times t_s (s), (3,) for a scalar."""
        t = _float_array(t_s)
        out = self._native.bias_rad_s(t.reshape(-1))
        return out[0] if t.ndim == 0 else out

    @property
    def steps(self) -> pd.DataFrame:
        """Re-seat steps, one row each: t_s (where the offset jumps, the middle of its
        pause, s), size_deg (after minus before, deg), sigma_deg (its 1-sigma, deg),
        pause_begin_s and pause_end_s (the pause it sits in, s)."""
        return pd.DataFrame(self._native.steps())

    @property
    def windows(self) -> Optional[pd.DataFrame]:
        """One row per window with OFF.csv's columns: t (window centre, s), offset_deg and
        sigma_deg (the spline and its 1-sigma, deg), grid_deg (the window's own grid
        minimiser, deg; NaN where it has none), weight (robust weight, 0 = rejected), used
        (bool), role ("informative", "rest", "uninformative" or "saturated"), bx, by, bz
        (bias, rad/s). None for a calibration read from its file."""
        columns = self._native.windows()
        if columns is None:
            return None
        bias = columns.pop("bias_rad_s")
        frame = pd.DataFrame(columns)
        frame["bx"], frame["by"], frame["bz"] = bias[:, 0], bias[:, 1], bias[:, 2]
        return frame

    @property
    def bias_mean_rad_s(self) -> Optional[np.ndarray]:
        """The mean bias over the recording, rad/s, (3,); None when read from its file."""
        value = self._summary.get("bias_mean_rad_s")
        return None if value is None else np.array(value)

    @property
    def bias_sigma_rad_s(self) -> Optional[np.ndarray]:
        """1-sigma of bias_mean_rad_s per axis, rad/s, (3,); None when read from its file."""
        value = self._summary.get("bias_sigma_rad_s")
        return None if value is None else np.array(value)

    @property
    def bias_source(self) -> Optional[tuple]:
        """Per axis, what decided bias_mean_rad_s: "rest" (rest windows), "quiet" (no
        rest: quiet pauses) or "prior" (neither: the zero-mean prior, unobserved; its
        sigma says how little is known). None when read from its file."""
        value = self._summary.get("bias_source")
        return None if value is None else tuple(value)

    @property
    def offset_drift_deg_per_h(self) -> Optional[float]:
        """The offset's drift, deg/h: one rate for the recording, estimated with the spline
        (the option offset_drift_prior_deg_per_h; already in offset_deg). None when read
        from its file."""
        return self._summary.get("offset_drift_deg_per_h")

    @property
    def t_begin_s(self) -> float:
        """Start of the span the offset was estimated over, s."""
        return self._summary["t_begin_s"]

    @property
    def t_end_s(self) -> float:
        """End of the span the offset was estimated over, s."""
        return self._summary["t_end_s"]

    def to_json(self, path) -> None:
        """Writes the calibration JSON, atomically: for a computed calibration the file
        ``shankcal calibrate --out`` writes for the same data and options (``shankcal
        apply`` and ``calibrate --options-from`` read it); for one read back, the file as
        it was read. Raises OutputError when it cannot be written."""
        self._native.to_json(os.fspath(path))

    @property
    def leg_frame(self) -> dict:
        """Which way the leg frame points (README, "OUT.json" leg_frame): ``turn`` (the
        half turn after R_y(theta)^T: "none", "half turn about y", "half turn about z (the
        flexion axis)" or "half turn about x"), ``tilt_deg`` (the tilt applied, deg),
        ``forward_resolved`` and ``swing_skewness`` (the swing about the flexion axis),
        ``up_resolved``, ``gravity_from`` ("still", "walking" or "none") and
        ``gravity_alignment``; ``recorded`` False for a file from before it was written
        (applied with no turn and no tilt)."""
        return dict(self._summary["leg_frame"])

    def apply(self, t_s, gyro_rad_s) -> np.ndarray:
        """The gyro in the leg frame (x forward, y up the shank, z to the subject's right),
        rad/s, (n, 3): w_leg = turn R_y(theta(t))^T R_x(tilt) (g - b(t)), with the turn and
        tilt of ``leg_frame``, as ``shankcal apply``.
        t_s: times, s, (n,); gyro_rad_s: sensor-frame rate, rad/s, (n, 3)."""
        return self._native.apply(_float_array(t_s), gyro_rad_s)

    def _scalar_or_array(self, t_s, evaluate):
        t = _float_array(t_s)
        out = evaluate(t)
        return float(out) if t.ndim == 0 else out
