#!/usr/bin/env bash
# Benchmarks.RealDataOnAnotherDevice: realdata_benchmark.py on a recording that is not
# one of the shared kinds, as a user's own folder would hold: a simulated half hour (no
# re-seat of its own; it starts with 152 s of rest) written by a device whose axes are not
# the sensor frame's (file x = S.z, y = S.y, z = -S.x, that is --axes=-z,y,x) and whose
# clock reads 1000 s at the first sample. The benchmark must find that mapping with
# `calibrate --axes auto`, measure the row, and on this easy case meet the bias targets,
# keep the offset where it was when the rest (the start among it) is cut out, and find
# the spliced 3 deg step in its pause; with --axes given it must write the same row.
# Then realdata_false_steps.py on the same folder: no step in its 5 pauses spliced
# mid-bout into this step-free recording.
#
# usage: realdata_benchmark_test.sh SHANKCAL
set -euo pipefail
shankcal=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
python=/usr/bin/python3
[ -x "$python" ] || python=python3
"$python" -c "import numpy" 2>/dev/null || { echo "skip: no numpy"; exit 77; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/recordings"
"$shankcal" simulate --scenario "$here/../datasets/day_2h.json" --hours 0.5 --seed 2 \
  --reseat-steps 0 --out "$work/sim.csv" >/dev/null
"$python" - "$work/sim.csv" "$work/recordings/mydevice_walk.csv" <<'EOF'
import sys
import numpy as np
s = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
f = s.copy()
for first in (1, 4):  # the gyro's and the accelerometer's columns
    f[:, first], f[:, first + 1], f[:, first + 2] = s[:, first + 2], s[:, first + 1], -s[:, first]
f[:, 0] += 1000.0  # a logger's clock that does not start at 0
np.savetxt(sys.argv[2], f, fmt="%.7g", delimiter=",", header="t,gx,gy,gz,ax,ay,az", comments="")
EOF

"$python" "$here/realdata_benchmark.py" "$shankcal" --realdata "$work/recordings" \
  --out "$work/auto.md" >/dev/null 2>"$work/auto.err"
"$python" "$here/realdata_benchmark.py" "$shankcal" --realdata "$work/recordings" \
  --axes=-z,y,x --out "$work/given.md" >/dev/null 2>"$work/given.err"

fail() { echo "FAIL: $*"; cat "$work/auto.md"; exit 1; }
grep -q "mydevice_walk (--axes=-z,y,x, from --axes auto)" "$work/auto.err" \
  || fail "the mapping found is not -z,y,x: $(cat "$work/auto.err")"
grep -q "mydevice_walk (--axes=-z,y,x, given)" "$work/given.err" || fail "--axes not used"
row=$(grep "^| mydevice_walk |" "$work/auto.md") || fail "no row for the recording"
[ "$row" = "$(grep "^| mydevice_walk |" "$work/given.md")" ] \
  || fail "the row with --axes given differs from the one with the mapping found"
# The summary: target | met | of.
met() { grep -F "| $1 |" "$work/auto.md" | awk -F'|' '{gsub(/ /, "", $3); gsub(/ /, "", $4); print $3 "/" $4}'; }
for target in "1. bias with rest, largest axis <= 0.05 deg/s" \
              "2. bias without rest, norm <= 1 deg/s" \
              "2. offset shift without rest, abs(median) <= 0.1 deg" \
              "3. step found inside the pause"; do
  [ "$(met "$target")" = "1/1" ] || fail "$target: $(met "$target")"
done
"$python" "$here/realdata_false_steps.py" "$shankcal" --realdata "$work/recordings" \
  --out "$work/false.md" >/dev/null 2>&1
grep -q "^| mydevice_walk | [0-9]* | none | 0 of 5 |" "$work/false.md" \
  || { cat "$work/false.md"; echo "FAIL: false steps in the spliced pauses"; exit 1; }
echo "ok: mapping found by --axes auto, bias and shift targets met, the spliced step found, no false step in 5 spliced pauses"
