"""What the Snakefile needs to know about the shankcal tool: where it is, its version, the
calibrate options from the workflow's config, and a job's memory and run time.

Standard library only: it runs in whatever python runs snakemake.
"""

import math
import os
import shlex
import shutil
import subprocess

# Config keys that belong to the workflow, not to `shankcal calibrate`.
WORKFLOW_KEYS = {"recordings", "results", "shankcal", "threads"}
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
