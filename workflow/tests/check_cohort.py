"""Checks a workflow run's OUT against what the test recordings must give.

    check_cohort.py OUT RECORDINGS STATUS_OF_NAME...   (e.g. walk_a=ok corrupt=bad_input)

A walk's offset must be within 2 degrees of the offset it was simulated with
(make_recordings.sh); every row's sha256 must be its file's; each report link must exist.
"""

import csv
import hashlib
import os
import re
import sys

# walk_a_turned: walk_a as a device with other axes writes it (test_local.sh).
SIMULATED_OFFSET_DEG = {"walk_a": 12.0, "walk_b": -5.0, "walk_c": 30.0, "walk_a_turned": 12.0}


def main():
    out, recordings, expected = sys.argv[1], sys.argv[2], dict(
        a.split("=") for a in sys.argv[3:])
    errors = []
    with open(os.path.join(out, "cohort.csv"), newline="") as f:
        rows = {r["recording"]: r for r in csv.DictReader(f)}
    if set(rows) != set(expected):
        errors.append(f"cohort.csv has {sorted(rows)}, want {sorted(expected)}")
    for name, status in expected.items():
        row = rows.get(name)
        if row is None:
            continue
        if row["status"] != status:
            errors.append(f"{name}: status {row['status']}, want {status} ({row['message']})")
        with open(os.path.join(recordings, name + ".csv"), "rb") as f:
            if row["sha256"] != hashlib.sha256(f.read()).hexdigest():
                errors.append(f"{name}: sha256 is not the file's")
        has_calibration = os.path.exists(os.path.join(out, name, "calibration.json"))
        if has_calibration != (status in ("ok", "unobservable")):
            errors.append(f"{name}: calibration.json {'present' if has_calibration else 'absent'}"
                          f" for status {status}")
        if status == "ok":
            truth = SIMULATED_OFFSET_DEG.get(name, float("nan"))
            for column in ("offset_start_deg", "offset_end_deg"):
                if not abs(float(row[column] or "nan") - truth) <= 2.0:
                    errors.append(f"{name}: {column} {row[column]}, simulated {truth}")
            # Simulated without drift: five minutes under the 10 deg/h prior keep it small.
            if not abs(float(row["offset_drift_deg_per_h"] or "nan")) <= 5.0:
                errors.append(f"{name}: offset_drift_deg_per_h {row['offset_drift_deg_per_h']}")
            # Five minutes of walking and nothing else: no rest, no quiet pause.
            sources = [row[f"bias_source_{a}"] for a in "xyz"]
            if sources != ["prior"] * 3:
                errors.append(f"{name}: bias_source {sources}, want the prior on every axis")
            if not float(row["within_5deg_fraction"] or "nan") >= 0.8:
                errors.append(f"{name}: within_5deg_fraction {row['within_5deg_fraction']}")
        elif row["offset_start_deg"] or not row["message"]:
            errors.append(f"{name}: {status} must have no offset and a message: {row}")
    with open(os.path.join(out, "cohort.html")) as f:
        page = f.read()
    links = re.findall(r'href="([^"]+)"', page)
    if len(links) != len(expected):
        errors.append(f"cohort.html links {len(links)} reports, want {len(expected)}")
    for link in links:
        if not os.path.exists(os.path.join(out, link)):
            errors.append(f"cohort.html links {link}, which does not exist")
    curves = len(set(re.findall(r"<polyline[^>]*><title>([^<]+)</title>", page)))
    ok = sum(s == "ok" for s in expected.values())
    if curves != ok:
        errors.append(f"cohort.html plots {curves} recordings, want the {ok} ok ones")
    for e in errors:
        print("check_cohort:", e, file=sys.stderr)
    sys.exit(1 if errors else 0)


if __name__ == "__main__":
    main()
