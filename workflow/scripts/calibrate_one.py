"""One recording's job: run `shankcal calibrate`, turn its exit code into the recording's
status, and write OUTDIR/row.json, what the cohort table and plot need.

    calibrate_one.py --shankcal BIN --version V --threads N --input REC.csv --outdir DIR
                     -- [calibrate options]

Exit codes (src/cli/exit_codes.h) are outcomes of the recording, not of the job, where
running again cannot change them: 2 (bad input file) is `bad_input`, 3 (no walking) is
`unobservable`, 4 (the solver found no usable solution, a deterministic function of the
file and the options) is `failed`. The job itself fails, so that snakemake stops and
says so, on anything a re-run or a fix elsewhere could change: 1 (the options are wrong,
for every recording), 5 (an output could not be written), a signal (out of memory, the
scheduler's time limit), or any other code.
"""

import argparse
import csv
import hashlib
import html
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import shankcal_options  # noqa: E402

STATUS_OF_EXIT_CODE = {0: "ok", 2: "bad_input", 3: "unobservable", 4: "failed"}
# The cohort plot needs the offset's shape over the day, not every 1 s window.
MAX_CURVE_POINTS = 600


def sha256_of(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def write_atomically(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def read_offsets(path):
    """(t_s, offset_deg or None) per window of OFF.csv."""
    with open(path, newline="", encoding="utf-8") as f:
        return [(float(r["t"]), float(r["offset_deg"]) if r["offset_deg"] else None)
                for r in csv.DictReader(f)]


def summarise(calibration_path, offsets_path):
    """The row's numbers from shankcal's JSON and OFF.csv (README, "File formats")."""
    with open(calibration_path, encoding="utf-8") as f:
        calibration = json.load(f)
    windows = read_offsets(offsets_path)
    row = {}
    if windows:
        # From the first to the last window's centre, as the tool's own summary counts it.
        row["hours"] = (windows[-1][0] - windows[0][0]) / 3600.0
    if not calibration.get("offset_observable"):
        return row
    row["offset_start_deg"] = windows[0][1]
    row["offset_end_deg"] = windows[-1][1]
    # The offset's creep, one rate for the recording (already in the spline).
    row["offset_drift_deg_per_h"] = calibration["offset"].get("drift_deg_per_h", "")
    row["steps"] = len(calibration.get("steps", []))
    for axis, bias, sigma, source in zip("xyz", calibration["bias_rad_s"],
                                         calibration["bias_sigma_rad_s"],
                                         calibration["bias_source"]):
        row[f"bias_{axis}_rad_s"] = bias
        row[f"bias_sigma_{axis}_rad_s"] = sigma
        row[f"bias_source_{axis}"] = source
    row["within_5deg_fraction"] = calibration["cross_check"]["within_5deg_fraction"]
    row["message"] = calibration["cross_check"].get("warning", "")
    stride = max(1, -(-len(windows) // MAX_CURVE_POINTS))
    row["curve"] = [[t, deg] for t, deg in windows[::stride] if deg is not None]
    return row


def write_refusal_report(path, recording, status, message):
    """A bad input or a solver failure has no shankcal report; the cohort still links one."""
    write_atomically(path, (
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>"
        f"{html.escape(recording)}: {status}</title></head><body>\n"
        f"<h1>{html.escape(recording)}: {status}</h1>\n"
        f"<p>shankcal wrote no calibration for this recording:</p>\n"
        f"<pre>{html.escape(message)}</pre>\n</body></html>\n"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--shankcal", required=True)
    parser.add_argument("--version", required=True)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--input", required=True)
    parser.add_argument("--outdir", required=True)
    parser.add_argument("options", nargs="*")
    args = parser.parse_args()

    os.makedirs(args.outdir, exist_ok=True)
    paths = {name: os.path.join(args.outdir, name)
             for name in ("calibration.json", "offsets.csv", "report.html", "row.json")}
    # A file that is now refused must not keep an earlier run's calibration beside it.
    for path in paths.values():
        if os.path.exists(path):
            os.remove(path)

    command = [args.shankcal, "calibrate", args.input, "--out", paths["calibration.json"],
               "--offset-csv", paths["offsets.csv"], "--report", paths["report.html"],
               "--threads", str(args.threads), *args.options]
    print("running:", " ".join(command), flush=True)
    run = subprocess.run(command, stderr=subprocess.PIPE, text=True)
    sys.stderr.write(run.stderr)
    status = STATUS_OF_EXIT_CODE.get(run.returncode)
    if status is None:
        sys.exit(f"calibrate_one: shankcal exited with {run.returncode} on {args.input}; "
                 "this is not an outcome of the recording, so the job fails")

    recording = os.path.splitext(os.path.basename(args.input))[0]
    message = run.stderr.strip().splitlines()[-1] if run.stderr.strip() else ""
    message = message.removeprefix("shankcal: ")
    row = {"recording": recording, "status": status, "exit_code": run.returncode,
           "message": message, "curve": []}
    if status in ("ok", "unobservable"):
        row.update(summarise(paths["calibration.json"], paths["offsets.csv"]))
    else:
        write_refusal_report(paths["report.html"], recording, status, message)
    row.update({"sha256": sha256_of(args.input), "shankcal_version": args.version,
                "options": shankcal_options.options_text(args.options)})
    write_atomically(paths["row.json"], json.dumps(row, indent=1) + "\n")
    print(f"{recording}: {status}", flush=True)


if __name__ == "__main__":
    main()
