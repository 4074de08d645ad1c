"""The shankcal Python package against the CLI built beside it (README, "Python").

Run by CTest (Python.pytest) with PYTHONPATH at the build's package and SHANKCAL_CLI at its
tool; by hand: PYTHONPATH=build/python /usr/bin/python3 -m pytest python/tests.
One simulated hour (seed 3, a re-seat step) serves every test that needs walking.
"""
import json
import os
import pathlib
import subprocess
import threading
import time
import tracemalloc

import numpy as np
import pandas as pd
import pytest

import shankcal

SOURCE_DIR = pathlib.Path(os.environ.get("SHANKCAL_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("SHANKCAL_CLI", str(SOURCE_DIR / "build" / "shankcal"))
OFF_CSV_COLUMNS = ["t", "offset_deg", "sigma_deg", "grid_deg", "weight", "used", "role", "bx",
                   "by", "bz"]


def run_cli(*arguments, expect=0):
    done = subprocess.run([CLI, *map(str, arguments)], capture_output=True, text=True)
    assert done.returncode == expect, done.stderr
    return done


def read_numbers(path):
    """A CSV's columns as numpy arrays, parsed by numpy's own (correctly rounded) reader."""
    return pd.read_csv(path, float_precision="round_trip")


@pytest.fixture(scope="module")
def day(tmp_path_factory):
    """An hour of daily life simulated by the CLI, read with pandas (not shankcal), and the
    CLI's calibration of it."""
    folder = tmp_path_factory.mktemp("day")
    csv = folder / "rec.csv"
    run_cli("simulate", "--hours", 1, "--seed", 3, "--reseat-steps", 1, "--out", csv)
    run_cli("calibrate", csv, "--out", folder / "cli.json", "--offset-csv", folder / "off.csv",
            "--quiet")
    table = read_numbers(csv)
    return {
        "folder": folder, "csv": csv,
        "t_s": table["t"].to_numpy(),
        "gyro_rad_s": table[["gx", "gy", "gz"]].to_numpy(),
        "accel_m_s2": table[["ax", "ay", "az"]].to_numpy(),
        "cli": shankcal.load_calibration(folder / "cli.json"),
        "cli_json": json.loads((folder / "cli.json").read_text()),
        "off": read_numbers(folder / "off.csv"),
    }


@pytest.fixture(scope="module")
def cal(day):
    return shankcal.calibrate(day["t_s"], day["gyro_rad_s"], day["accel_m_s2"])


# ---- numpy against the CLI -------------------------------------------------------------

def test_numpy_arrays_give_the_cli_offsets_within_1e_6_deg(day, cal):
    t = cal.windows["t"].to_numpy()
    difference = np.abs(cal.offset_deg(t) - day["cli"].offset_deg(t))
    assert difference.max() <= 1e-6, difference.max()
    bias_difference = np.abs(cal.bias_rad_s(t) - day["cli"].bias_rad_s(t))
    assert bias_difference.max() <= 1e-9
    # The recording has walking all through and a re-seat step: the comparison means
    # something only if the offset moves and the step is found by both.
    assert np.ptp(cal.offset_deg(t)) > 1.0
    assert len(cal.steps) == len(day["cli"].steps) >= 1
    np.testing.assert_allclose(cal.steps["t_s"], day["cli"].steps["t_s"], rtol=0, atol=1e-9)


def test_windows_is_a_dataframe_of_the_offsets_csv(day, cal):
    windows = cal.windows
    assert isinstance(windows, pd.DataFrame)
    assert list(windows.columns) == OFF_CSV_COLUMNS == list(day["off"].columns)
    off = day["off"]
    assert len(windows) == len(off)
    # OFF.csv rounds to 4 decimals (bias to 8): agreement to half its last digit.
    for column, half_digit in [("t", 5e-5), ("offset_deg", 5e-5), ("sigma_deg", 5e-5),
                               ("weight", 5e-5), ("bx", 5e-9), ("by", 5e-9), ("bz", 5e-9)]:
        np.testing.assert_allclose(windows[column], off[column], rtol=0, atol=half_digit * 1.001,
                                   err_msg=column)
    np.testing.assert_array_equal(windows["grid_deg"].isna(), off["grid_deg"].isna())
    np.testing.assert_array_equal(windows["used"], off["used"] == 1)
    np.testing.assert_array_equal(windows["role"], off["role"])


def test_the_json_records_the_cli_options(tmp_path, day, cal):
    cal.to_json(tmp_path / "py.json")
    written = json.loads((tmp_path / "py.json").read_text())
    assert written["options"] == day["cli_json"]["options"]
    assert written["offset"] == day["cli_json"]["offset"]
    assert written["steps"] == day["cli_json"]["steps"]


def test_a_recording_read_with_shankcal_is_the_one_pandas_reads(day):
    recording = shankcal.read_csv(day["csv"])
    np.testing.assert_array_equal(recording.t_s, day["t_s"])
    np.testing.assert_array_equal(recording.gyro_rad_s, day["gyro_rad_s"])
    np.testing.assert_array_equal(recording.accel_m_s2, day["accel_m_s2"])
    without = shankcal.read_csv(day["csv"], keep_accel=False)
    assert without.accel_m_s2 is None


def test_axes_and_gyro_unit_read_as_the_cli_reads(tmp_path, day):
    # --axes=-z,y,x: S.x = -file.z, S.z = file.x; the file is in deg/s.
    deg = tmp_path / "deg.csv"
    table = pd.DataFrame({"t": day["t_s"][:3000]})
    gyro_deg_s = np.rad2deg(day["gyro_rad_s"][:3000])
    table["gx"], table["gy"], table["gz"] = gyro_deg_s[:, 2], gyro_deg_s[:, 1], -gyro_deg_s[:, 0]
    table.to_csv(deg, index=False, float_format="%.10g")
    mapped = shankcal.read_csv(deg, axes="-z,y,x", gyro_unit="deg/s")
    np.testing.assert_allclose(mapped.gyro_rad_s, day["gyro_rad_s"][:3000], rtol=1e-9,
                               atol=1e-12)


def test_time_unit_columns_rate_and_nonfinite_read_as_the_cli_reads(tmp_path, day):
    n = 3000
    t_s, gyro = day["t_s"][:n], day["gyro_rad_s"][:n]
    # t in ms since 1970 and the columns under other names.
    logged = tmp_path / "logged.csv"
    with open(logged, "w") as f:
        f.write("wz,time_ms,wx,wy\n")
        for k in range(n):
            f.write(f"{gyro[k, 2]!r},{1.7e12 + round(t_s[k] * 1e5) / 100:.2f},"
                    f"{gyro[k, 0]!r},{gyro[k, 1]!r}\n")
    read = shankcal.read_csv(logged, time_unit="ms", columns="t=time_ms,gx=wx,gy=wy,gz=wz")
    np.testing.assert_allclose(read.t_s, t_s - t_s[0], rtol=0, atol=1e-9)
    np.testing.assert_array_equal(read.gyro_rad_s, gyro)
    assert (read.time_unit, read.columns) == ("ms", "t=time_ms,gx=wx,gy=wy,gz=wz")
    # No header and no time column: row k is at k / rate_hz.
    bare = tmp_path / "bare.csv"
    np.savetxt(bare, gyro, delimiter=",", fmt="%.17g")
    rated = shankcal.read_csv(bare, header=False, columns="gx=1,gy=2,gz=3", rate_hz=100.0)
    np.testing.assert_allclose(rated.t_s, np.arange(n) / 100.0, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(rated.gyro_rad_s, gyro)
    # A NaN row is refused, naming its line, or dropped.
    lines = day["csv"].read_text().splitlines()[:n + 1]
    fields = lines[10].split(",")
    fields[2] = "nan"
    lines[10] = ",".join(fields)
    holed = tmp_path / "holed.csv"
    holed.write_text("\n".join(lines) + "\n")
    with pytest.raises(shankcal.InputError, match=r"holed\.csv:11: column .gy."):
        shankcal.read_csv(holed)
    assert len(shankcal.read_csv(holed, nonfinite="drop").t_s) == n - 1
    with pytest.raises(shankcal.UsageError, match="time-unit"):
        shankcal.read_csv(logged, time_unit="hours")


def test_a_calibration_records_how_its_file_was_read_for_apply(tmp_path, day):
    # The day with t in ms since 1970: calibrated from read_csv, the JSON says so, and the
    # CLI's apply reads the same file with it unprompted.
    table = pd.read_csv(day["csv"], dtype=str)
    table["t"] = [f"{1.7e12 + round(float(t) * 1e5) / 100:.2f}" for t in table["t"]]
    logged = tmp_path / "ms.csv"
    table.to_csv(logged, index=False)
    recording = shankcal.read_csv(logged, time_unit="ms")
    calibration = shankcal.calibrate(recording)
    calibration.to_json(tmp_path / "ms.json")
    written = json.loads((tmp_path / "ms.json").read_text())
    assert written["input"]["time_unit"] == "ms"
    run_cli("apply", logged, "--calibration", tmp_path / "ms.json", "--out",
            tmp_path / "leg.csv", "--quiet")
    applied = read_numbers(tmp_path / "leg.csv")
    assert len(applied) == len(recording.t_s)
    np.testing.assert_allclose(applied["t"], recording.t_s, rtol=0, atol=5e-6)


def test_python_simulate_is_the_cli_simulate(day):
    recording, truth = shankcal.simulate(hours=1, seed=3, reseat_steps=1)
    # REC.csv holds t to 5 decimals and the gyro to 7.
    np.testing.assert_allclose(recording.t_s, day["t_s"], rtol=0, atol=5e-6)
    np.testing.assert_allclose(recording.gyro_rad_s, day["gyro_rad_s"], rtol=0, atol=5e-8)
    assert list(truth.columns) == ["t", "offset_deg", "bx", "by", "bz", "activity"]
    assert set(truth["activity"]) >= {"walk", "rest"}
    assert truth["t"].iloc[1] - truth["t"].iloc[0] == pytest.approx(0.1)


def test_simulate_takes_a_scenario_file_and_its_overrides():
    recording, truth = shankcal.simulate(SOURCE_DIR / "datasets" / "fig2_straight.json",
                                         offset_deg=-7.0)
    assert recording.source == "fig2_straight"
    assert recording.t_s[-1] == pytest.approx(70.0, abs=0.05)  # 5 + 60 + 5 s of bouts
    assert truth["offset_deg"].iloc[0] == pytest.approx(-7.0)
    with pytest.raises(shankcal.UsageError, match="nothing to simulate"):
        shankcal.simulate()


def test_grid_is_the_cli_grid(tmp_path, day):
    run_cli("grid", day["csv"], "--out", tmp_path / "grid.csv")
    cli = read_numbers(tmp_path / "grid.csv")
    mine = shankcal.grid(day["t_s"], day["gyro_rad_s"], window_s=1.0)
    assert list(mine.columns) == ["t", "grid_deg", "stl_min_rad", "stl_mean_rad"]
    np.testing.assert_array_equal(mine["grid_deg"], cli["grid_deg"])
    np.testing.assert_allclose(mine["stl_min_rad"], cli["stl_min_rad"], rtol=0, atol=5.001e-8)


# ---- keywords --------------------------------------------------------------------------

def test_a_keyword_option_changes_the_result(day, cal):
    stiff = shankcal.calibrate(day["t_s"], day["gyro_rad_s"], offset_random_walk_deg_sqrt_h=0.05,
                               knot_spacing_s=600.0)
    t = cal.windows["t"].to_numpy()
    assert np.abs(stiff.offset_deg(t) - cal.offset_deg(t)).max() > 0.1
    assert json.loads(_json_text(stiff))["options"]["knot_spacing_s"] == 600.0


def test_the_offset_drift_is_the_jsons_and_its_prior_a_keyword(day, cal):
    # The hour is simulated with the default creep, 10 degrees over 14 hours (0.71 deg/h),
    # and one re-seat.
    recorded = json.loads(_json_text(cal))
    assert cal.offset_drift_deg_per_h == recorded["offset"]["drift_deg_per_h"]
    assert 0.2 <= cal.offset_drift_deg_per_h <= 1.5
    held = shankcal.calibrate(day["t_s"], day["gyro_rad_s"], offset_drift_prior_deg_per_h=0.0)
    assert held.offset_drift_deg_per_h == 0.0
    assert json.loads(_json_text(held))["options"]["offset_drift_prior_deg_per_h"] == 0.0


def test_the_bias_source_is_the_jsons(day, cal):
    # The simulated hour of daily life has rest: rest decides every axis.
    assert cal.bias_source == tuple(json.loads(_json_text(cal))["bias_source"])
    assert cal.bias_source == ("rest", "rest", "rest")
    # Five minutes of walking alone (no rest, no quiet pause) leave the prior's zero.
    walk, _ = shankcal.simulate(SOURCE_DIR / "datasets" / "straight_walk.json", seed=1)
    assert shankcal.calibrate(walk).bias_source == ("prior",) * 3
    assert day["cli"].bias_source is None  # read from its file


def test_threads_do_not_change_the_result(day, cal):
    one = shankcal.calibrate(day["t_s"], day["gyro_rad_s"], threads=1)
    t = cal.windows["t"].to_numpy()
    np.testing.assert_array_equal(one.offset_deg(t), cal.offset_deg(t))


def test_the_calibration_keeps_the_callers_time_axis(day, cal):
    # A file's times are counted from its first row (the CLI's outputs are); arrays'
    # times are the caller's own, so an epoch-like axis evaluates where it was given.
    later = shankcal.calibrate(day["t_s"] + 1000.0, day["gyro_rad_s"])
    t = cal.windows["t"].to_numpy()
    np.testing.assert_allclose(later.offset_deg(t + 1000.0), cal.offset_deg(t), rtol=0, atol=1e-6)


def test_an_unknown_keyword_is_a_type_error(day):
    with pytest.raises(TypeError, match="knot_spacing"):
        shankcal.calibrate(day["t_s"], day["gyro_rad_s"], knot_spacing=60.0)


@pytest.mark.parametrize("keyword, value, message", [
    ("knot_spacing_s", -5.0, "knot_spacing_s must be a positive number"),
    ("knot_spacing_s", "60", "knot_spacing_s must be a number, not string"),
    ("knot_spacing_s", float("nan"), "knot_spacing_s must be finite"),
    ("step_window_count", 60.5, "step_window_count must be an integer"),
    ("bias_model", "linear", "bias_model must be 'constant' or 'spline', got 'linear'"),
    ("threads", 0, "threads must be at least 1"),
])
def test_a_bad_keyword_value_is_a_usage_error_naming_it(day, keyword, value, message):
    with pytest.raises(shankcal.UsageError) as raised:
        shankcal.calibrate(day["t_s"][:500], day["gyro_rad_s"][:500], **{keyword: value})
    assert message in str(raised.value)


def test_numpy_scalars_are_taken_as_keywords(day):
    # Options are often computed with numpy: np.float64 and np.int64 are accepted.
    with pytest.raises(shankcal.UsageError, match="knot_spacing_s must be a positive"):
        shankcal.calibrate(day["t_s"][:500], day["gyro_rad_s"][:500],
                           knot_spacing_s=np.float64(-1.0), step_window_count=np.int64(60))


# ---- errors ----------------------------------------------------------------------------

def test_errors_are_python_exceptions_of_the_right_kind():
    assert issubclass(shankcal.InputError, ValueError)
    assert issubclass(shankcal.UsageError, ValueError)
    assert issubclass(shankcal.UnobservableError, RuntimeError)
    assert issubclass(shankcal.SolverError, RuntimeError)
    assert issubclass(shankcal.OutputError, OSError)
    assert shankcal.InputError.__module__ == "shankcal"


def test_times_running_backwards_raise_input_error(day):
    t = day["t_s"][:1000].copy()
    t[500] = t[498]
    with pytest.raises(shankcal.InputError) as raised:
        shankcal.calibrate(t, day["gyro_rad_s"][:1000])
    assert "t_s[500]" in str(raised.value) and "goes back from t_s[499]" in str(raised.value)
    with pytest.raises(shankcal.InputError, match=r"t_s\[500\] .* repeats t_s\[499\]"):
        t[500] = t[499]
        shankcal.grid(t, day["gyro_rad_s"][:1000])


def test_a_bad_file_gives_the_cli_message(tmp_path, day):
    lines = day["csv"].read_text().splitlines()[:200]
    lines[57] = lines[55]  # line 58 of the file: t goes back
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(lines) + "\n")
    failed = run_cli("calibrate", bad, "--out", tmp_path / "out.json", expect=2)
    with pytest.raises(shankcal.InputError) as raised:
        shankcal.read_csv(bad)
    assert "shankcal: " + str(raised.value) == failed.stderr.strip()
    assert ":58: column 't'" in str(raised.value)


def test_bad_arrays_raise_input_error(day):
    t, gyro = day["t_s"][:1000], day["gyro_rad_s"][:1000].copy()
    with pytest.raises(shankcal.InputError, match=r"gyro_rad_s has shape \(1000, 2\)"):
        shankcal.calibrate(t, gyro[:, :2])
    with pytest.raises(shankcal.InputError, match=r"accel_m_s2 has shape \(999, 3\)"):
        shankcal.calibrate(t, gyro, day["accel_m_s2"][:999])
    with pytest.raises(shankcal.InputError, match="look like deg/s"):
        shankcal.calibrate(day["t_s"], np.rad2deg(day["gyro_rad_s"]))
    gyro[10, 1] = np.nan
    with pytest.raises(shankcal.InputError, match=r"gyro_rad_s\[10, 1\] = nan is not a finite"):
        shankcal.calibrate(t, gyro)
    with pytest.raises(shankcal.InputError, match="too short: 50 samples"):
        shankcal.calibrate(t[:50] * 0.01, day["gyro_rad_s"][:50])


def test_a_recording_without_walking_is_unobservable_with_the_cli_message(tmp_path):
    still = tmp_path / "still.csv"
    rng = np.random.default_rng(7)
    n = 6000
    table = pd.DataFrame({"t": np.arange(n) * 0.01})
    for axis in ("gx", "gy", "gz"):
        table[axis] = rng.normal(0.0, 1e-3, n)
    table.to_csv(still, index=False, float_format="%.9g")
    failed = run_cli("calibrate", still, "--out", tmp_path / "out.json", expect=3)
    with pytest.raises(shankcal.UnobservableError) as raised:
        shankcal.calibrate(shankcal.read_csv(still))
    assert "shankcal: " + str(raised.value) == failed.stderr.strip()


def test_bad_reader_options_are_usage_errors(day):
    with pytest.raises(shankcal.UsageError, match="mirror"):
        shankcal.read_csv(day["csv"], axes="-x,y,z")
    with pytest.raises(shankcal.UsageError, match="--gyro-unit"):
        shankcal.read_csv(day["csv"], gyro_unit="rpm")


def test_an_unwritable_output_is_an_output_error(cal):
    with pytest.raises(shankcal.OutputError):
        cal.to_json("/nonexistent-folder/cal.json")


# ---- JSON round trip and apply ---------------------------------------------------------

def _json_text(calibration):
    path = pathlib.Path(os.environ.get("TMPDIR", "/tmp")) / f"shankcal_test_{os.getpid()}.json"
    try:
        calibration.to_json(path)
        return path.read_text()
    finally:
        path.unlink(missing_ok=True)


def test_json_round_trip(tmp_path, day, cal):
    cal.to_json(tmp_path / "cal.json")
    back = shankcal.load_calibration(tmp_path / "cal.json")
    t = np.linspace(day["t_s"][0] - 10.0, day["t_s"][-1] + 10.0, 5001)
    # The file holds the knots in degrees, the model in radians: a knot read back may
    # differ in its last bits (measured: 5e-15 deg), nothing more.
    np.testing.assert_allclose(back.offset_deg(t), cal.offset_deg(t), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(back.bias_rad_s(t), cal.bias_rad_s(t))
    pd.testing.assert_frame_equal(back.steps, cal.steps)
    assert back.windows is None
    assert np.isnan(back.sigma_deg(t)).all() and (cal.sigma_deg(t) > 0).all()
    # Read back and written again, it is the same file.
    back.to_json(tmp_path / "again.json")
    assert (tmp_path / "again.json").read_bytes() == (tmp_path / "cal.json").read_bytes()


def test_apply_is_the_cli_apply(tmp_path, day, cal):
    cal.to_json(tmp_path / "cal.json")
    run_cli("apply", day["csv"], "--calibration", tmp_path / "cal.json", "--out",
            tmp_path / "leg.csv", "--quiet")
    cli_leg = read_numbers(tmp_path / "leg.csv")[["gx", "gy", "gz"]].to_numpy()
    leg = cal.apply(day["t_s"], day["gyro_rad_s"])
    assert leg.shape == day["gyro_rad_s"].shape
    np.testing.assert_allclose(leg, cli_leg, rtol=0, atol=5.001e-11)  # LEG.csv: 10 decimals


def test_a_left_leg_gets_the_cli_leg_frame_and_apply_uses_it(tmp_path, day, cal):
    # The right leg's lateral sensor mirrored into the left leg's (face to the left, y up):
    # gyro (gx, -gy, -gz), accelerometer (-ax, ay, az); its z points to the subject's left.
    gyro = day["gyro_rad_s"] * np.array([1.0, -1.0, -1.0])
    accel = day["accel_m_s2"] * np.array([-1.0, 1.0, 1.0])
    csv = tmp_path / "left.csv"
    pd.DataFrame({"t": day["t_s"], "gx": gyro[:, 0], "gy": gyro[:, 1], "gz": gyro[:, 2],
                  "ax": accel[:, 0], "ay": accel[:, 1], "az": accel[:, 2]}).to_csv(
        csv, index=False, float_format="%.17g")
    run_cli("calibrate", csv, "--out", tmp_path / "cli.json", "--quiet")
    cli_frame = json.loads((tmp_path / "cli.json").read_text())["leg_frame"]
    left = shankcal.calibrate(day["t_s"], gyro, accel)
    assert cal.leg_frame["turn"] == "none"
    assert left.leg_frame["turn"] == cli_frame["turn_name"] == "half turn about y"
    assert left.leg_frame["forward_resolved"] and left.leg_frame["up_resolved"]
    assert left.leg_frame["gravity_from"] == cli_frame["up"]["from"]
    assert abs(left.leg_frame["swing_skewness"] - cli_frame["forward"]["swing_skewness"]) < 1e-9
    # The leg frame of the left leg is the right one's mirror image: the flexion rate the
    # same, axial rotation and ab/adduction reversed.
    leg = left.apply(day["t_s"], gyro)
    right = cal.apply(day["t_s"], day["gyro_rad_s"])
    difference = leg - right * np.array([-1.0, -1.0, 1.0])
    assert np.sqrt(np.mean(difference ** 2)) < 0.01 * np.sqrt(np.mean(right ** 2))
    # The CLI's apply of the same file gives the same leg frame.
    left.to_json(tmp_path / "left.json")
    assert shankcal.load_calibration(tmp_path / "left.json").leg_frame["turn"] == "half turn about y"
    run_cli("apply", csv, "--calibration", tmp_path / "left.json", "--out", tmp_path / "leg.csv",
            "--quiet", "--force")
    cli_leg = read_numbers(tmp_path / "leg.csv")[["gx", "gy", "gz"]].to_numpy()
    np.testing.assert_allclose(leg, cli_leg, rtol=0, atol=1e-9)


def test_vectorised_evaluation_keeps_the_shape(cal):
    t = np.array([[100.0, 200.0], [300.0, 400.0]])
    assert cal.offset_deg(t).shape == (2, 2)
    assert isinstance(cal.offset_deg(200.0), float)
    assert cal.offset_deg(200.0) == cal.offset_deg(t)[0, 1]
    assert cal.bias_rad_s(200.0).shape == (3,)
    assert cal.bias_rad_s(t.ravel()).shape == (4, 3)


# ---- gaitmap-style DataFrames ----------------------------------------------------------

def test_a_gaitmap_dataframe_gives_the_arrays_result(day, cal):
    # gaitmap: gyr_* in deg/s, acc_* in m/s^2, one row per sample at a known rate. The
    # simulated hour is sampled at exactly 100 Hz from t = 0.
    np.testing.assert_allclose(day["t_s"], np.arange(len(day["t_s"])) / 100.0, rtol=0,
                               atol=1e-9)
    gyr_deg_s = np.rad2deg(day["gyro_rad_s"])
    frame = pd.DataFrame({"gyr_x": gyr_deg_s[:, 0], "gyr_y": gyr_deg_s[:, 1],
                          "gyr_z": gyr_deg_s[:, 2], "acc_x": day["accel_m_s2"][:, 0],
                          "acc_y": day["accel_m_s2"][:, 1], "acc_z": day["accel_m_s2"][:, 2]})
    from_frame = shankcal.calibrate(frame, sampling_rate_hz=100.0)
    t = cal.windows["t"].to_numpy()
    assert np.abs(from_frame.offset_deg(t) - cal.offset_deg(t)).max() <= 1e-6
    with pytest.raises(shankcal.UsageError, match="sampling_rate_hz"):
        shankcal.calibrate(frame)
    with pytest.raises(shankcal.InputError, match="gyr_z"):
        shankcal.calibrate(frame.drop(columns="gyr_z"), sampling_rate_hz=100.0)


# ---- the GIL and copies ----------------------------------------------------------------

def test_calibrate_releases_the_gil(day):
    # While calibrate runs in a thread, this one keeps running Python: the longest pause
    # between its iterations stays far below the calibration's own time.
    timing = {}

    def work():
        start = time.perf_counter()
        shankcal.calibrate(day["t_s"], day["gyro_rad_s"])
        timing["calibrate_s"] = time.perf_counter() - start

    worker = threading.Thread(target=work)
    last = time.perf_counter()
    longest_pause_s = 0.0
    worker.start()
    while worker.is_alive():
        now = time.perf_counter()
        longest_pause_s = max(longest_pause_s, now - last)
        last = now
    worker.join()
    assert longest_pause_s < 0.5 * timing["calibrate_s"], (longest_pause_s, timing)


def test_calibrate_copies_no_numpy_array_it_need_not(day):
    # numpy reports its allocations to tracemalloc; the library's own do not show. A
    # float64 C-order gyro is read in place, the accelerometer is only checked; a
    # Fortran-order one must be converted, and that copy shows.
    t, gyro, accel = day["t_s"][:60000], day["gyro_rad_s"][:60000], day["accel_m_s2"][:60000]
    gyro = np.ascontiguousarray(gyro)
    accel = np.ascontiguousarray(accel)

    def traced_peak(*arguments):
        tracemalloc.start()
        try:
            shankcal.calibrate(*arguments)
            return tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()

    assert traced_peak(t, gyro, accel) < 0.1 * gyro.nbytes
    assert traced_peak(t, np.asfortranarray(gyro), accel) >= gyro.nbytes


# ---- docstrings ------------------------------------------------------------------------

@pytest.mark.parametrize("member, units", [
    (shankcal.read_csv, ["rad/s", "m/s^2", " s"]),
    (shankcal.grid, ["rad/s", "deg", "rad)", " s"]),
    (shankcal.calibrate, ["rad/s", "m/s^2", "deg/sqrt(h)", "deg/s", " s,", "Hz"]),
    (shankcal.simulate, ["deg", "deg/h", "rad/s", " s"]),
    (shankcal.load_calibration, ["sigma"]),
    (shankcal.Recording, ["rad/s", "m/s^2", " s"]),
    (shankcal.Calibration.offset_deg, ["deg", " s"]),
    (shankcal.Calibration.sigma_deg, ["deg", " s"]),
    (shankcal.Calibration.bias_rad_s, ["rad/s", " s"]),
    (shankcal.Calibration.apply, ["rad/s", " s"]),
    (shankcal.Calibration.steps, ["deg", " s"]),
    (shankcal.Calibration.windows, ["deg", "rad/s", " s"]),
    (shankcal.Calibration.bias_mean_rad_s, ["rad/s"]),
    (shankcal.Calibration.offset_drift_deg_per_h, ["deg/h"]),
])
def test_docstrings_give_the_units(member, units):
    doc = member.__doc__ or ""
    for unit in units:
        assert unit in doc, f"{getattr(member, '__name__', member)}: no {unit!r} in its docstring"


def test_every_option_keyword_is_documented_by_name_or_listed():
    assert "knot_spacing_s" in shankcal.OPTION_KEYWORDS
    assert "threads" in shankcal.OPTION_KEYWORDS
    assert "OPTION_KEYWORDS" in shankcal.calibrate.__doc__
