"""What the Snakefile needs to know about the shankcal tool: where it is, its version, the
calibrate options from the workflow's config, and a job's memory and run time.

Standard library only: it runs in whatever python runs snakemake.
"""

import csv
import math
import os
import shlex
import shutil
import subprocess

# Config keys that belong to the workflow, not to `shankcal calibrate`.
WORKFLOW_KEYS = {"recordings", "results", "shankcal", "threads", "manifest"}
# Options the workflow sets itself for every recording.
OWNED_OPTIONS = {"out", "offset_csv", "report", "quiet", "verbose"}


def find_shankcal(configured, workflow_dir):
    """The shankcal tool: config key `shankcal`, else this checkout's build/, else PATH."""
    candidates = [str(configured)] if configured else [
        os.path.normpath(os.path.join(workflow_dir, "..", "build", "shankcal")),
        shutil.which("shankcal") or "shankcal on PATH"]
    for path in candidates:
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return os.path.abspath(path)
    raise ValueError(f"shankcal not found (tried {', '.join(candidates)}): build it "
                     "(scripts/setup.sh) or give --config shankcal=PATH")


def shankcal_version(shankcal):
    """'0.1.0' from `shankcal --version` ('shankcal 0.1.0')."""
    out = subprocess.run([shankcal, "--version"], check=True, capture_output=True,
                         text=True).stdout.split()
    return out[-1] if out else "unknown"


def calibrate_options(config):
    """The config's calibrate options as arguments, sorted by key so that the same options
    give the same params: {'knot_spacing': 60, 'no_steps': True} -> ['--knot-spacing=60',
    '--no-steps'] (a bool comes from a YAML configfile; --config no_steps=true is the
    string 'true', passed as --no-steps=true). `--key=value` keeps a value that starts with '-' (axes=-z,y,x) a value."""
    args = []
    for key in sorted(k for k in config if k not in WORKFLOW_KEYS):
        value = config[key]
        if key.replace("-", "_") in OWNED_OPTIONS:
            raise ValueError(f"config key '{key}': the workflow sets --{key} itself")
        flag = "--" + key.replace("_", "-")
        if isinstance(value, bool):
            if value:
                args.append(flag)
        elif isinstance(value, (str, int, float)):
            args.append(f"{flag}={value}")
        else:
            raise ValueError(f"config key '{key}': want one value, got {value!r}")
    return args


def read_manifest(path, recordings):
    """The cohort listed in a manifest CSV: {name: {option key: value}}.

    Its header names a `recording` column (the file's name in the folder `recordings`,
    with or without `.csv`) and any calibrate options, spelt as config keys (`axes`,
    `gyro_unit`, `knot_spacing`, ...). A cell gives that recording's value, overriding the
    config's; an empty cell leaves the config's. Only the listed recordings are calibrated.
    Raises ValueError naming the manifest's line and column for a row that cannot be
    right: a recording not in the folder or listed twice, a column the workflow owns.
    """
    def fail(line, column, what):
        where = f"{path}, line {line}" + (f", column {column}" if column else "")
        raise ValueError(f"manifest: {where}: {what}")

    try:
        f = open(path, newline="", encoding="utf-8-sig")
    except OSError as e:
        raise ValueError(f"manifest={path}: {e.strerror}") from None
    with f:
        reader = csv.reader(f)
        header = [name.strip() for name in next(reader, [])]
        if "recording" not in header:
            fail(1, None, f"no 'recording' column (the header is {','.join(header)!r})")
        keys = [name.replace("-", "_") for name in header]  # gyro-unit is gyro_unit
        for name, key in zip(header, keys):
            if not name:
                fail(1, None, "a column without a name")
            if keys.count(key) > 1:
                fail(1, name, "named twice")
            if key in WORKFLOW_KEYS or key in OWNED_OPTIONS:
                fail(1, name, "the workflow's own setting, not a calibrate option")
        cohort, first_line = {}, {}
        for row in reader:
            line = reader.line_num
            if not any(cell.strip() for cell in row):
                continue  # a blank line
            if len(row) != len(header):
                fail(line, None, f"{len(row)} fields, the header has {len(header)}")
            cells = dict(zip(header, (cell.strip() for cell in row)))
            name = cells.pop("recording")
            if name.endswith(".csv"):
                name = name[:-len(".csv")]
            if not name or "/" in name or name.startswith("."):
                fail(line, "recording", f"{name!r} is not a file name in {recordings}")
            if not os.path.isfile(os.path.join(recordings, name + ".csv")):
                fail(line, "recording", f"{os.path.join(recordings, name + '.csv')} does not exist")
            if name in cohort:
                fail(line, "recording", f"{name} is listed on line {first_line[name]} too")
            first_line[name] = line
            cohort[name] = {key.replace("-", "_"): value for key, value in cells.items() if value}
    if not cohort:
        raise ValueError(f"manifest: {path}: lists no recording")
    return cohort


def recording_options(config, overrides):
    """calibrate_options of the config with one recording's manifest cells in place of
    the config's values for the same options (`gyro-unit` and `gyro_unit` are one)."""
    merged = {k.replace("-", "_"): v for k, v in config.items() if k not in WORKFLOW_KEYS}
    merged.update(overrides)
    return calibrate_options(merged)


def options_text(args):
    """The options as one shell-quoted string, as cohort.csv shows them."""
    return shlex.join(args)


# Peak RSS of `calibrate --offset-csv --report` against the CSV's size, measured with
# /usr/bin/time -v on simulated days (README, "Many recordings"): 5.7 / 23 / 93 / 330 /
# 1140 MiB of CSV (0.25 / 1 / 4 / 14 / 48 h) peaked at 15.5 / 27.2 / 69.2 / 200.6 / 660.8
# MiB, within 3 MiB of this line.
RSS_BASE_MIB = 14.0
RSS_MIB_PER_CSV_MIB = 0.57


def mem_mb(csv_mib):
    """The job's memory request: 1.5x the measured peak, at least 200 MB."""
    return max(200, math.ceil(1.5 * (RSS_BASE_MIB + RSS_MIB_PER_CSV_MIB * csv_mib)))


def runtime_min(csv_mib):
    """The job's wall-time request, minutes. The 48 h day (1140 MiB) took 43 s on 2 threads
    of a loaded 2-core machine; 10 minutes plus 1 per 100 MiB leaves room for a slow or
    shared node, since Slurm kills a job at its limit."""
    return 10 + math.ceil(csv_mib / 100.0)
