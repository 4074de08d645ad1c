#!/usr/bin/env bash
# Two shankcal builds side by side on one recording, interleaved with the numpy yardstick,
# for a before/after measurement on a shared machine.
#
# Usage: benchmarks/compare_builds.sh BEFORE_SHANKCAL AFTER_SHANKCAL REC.csv [ROUNDS] [SCRATCH]
#
# Each round runs, under /usr/bin/time: grid before, grid after, calibrate before,
# calibrate after, numpy_grid.py, then calibrate after, calibrate before, grid after,
# grid before (the mirrored order evens out a drift in load within the round). It prints
# per round the median wall time of each (with its CPU s = user + sys) and its ratio to
# that round's numpy run, then the median of the per-round ratios and the medians over
# all runs. Outputs go to SCRATCH (default a temporary folder) and are not compared: use
# regression.sh for that.
set -euo pipefail
before=${1:?usage: compare_builds.sh BEFORE AFTER REC.csv [ROUNDS] [SCRATCH]}
after=${2:?usage: compare_builds.sh BEFORE AFTER REC.csv [ROUNDS] [SCRATCH]}
rec=${3:?usage: compare_builds.sh BEFORE AFTER REC.csv [ROUNDS] [SCRATCH]}
rounds=${4:-3}
here="$(cd "$(dirname "$0")" && pwd)"
scratch=${5:-$(mktemp -d)}
mkdir -p "$scratch"
tsv="$scratch/compare_builds.tsv"
: >"$tsv"

timed() {  # TAG ROUND CMD...
  local tag=$1 round=$2
  shift 2
  /usr/bin/time -f '%e %U %S %M' -o "$scratch/.time" "$@" >/dev/null 2>"$scratch/.stderr"
  echo "$round $tag $(cat "$scratch/.time")" >>"$tsv"
}

for round in $(seq "$rounds"); do
  timed grid_before "$round" "$before" grid "$rec" --out "$scratch/grid_before.csv"
  timed grid_after "$round" "$after" grid "$rec" --out "$scratch/grid_after.csv"
  timed calibrate_before "$round" "$before" calibrate "$rec" --out "$scratch/cal_before.json" \
    --offset-csv "$scratch/off_before.csv"
  timed calibrate_after "$round" "$after" calibrate "$rec" --out "$scratch/cal_after.json" \
    --offset-csv "$scratch/off_after.csv"
  timed numpy "$round" /usr/bin/python3 "$here/numpy_grid.py" "$rec" --out "$scratch/np.csv"
  timed calibrate_after "$round" "$after" calibrate "$rec" --out "$scratch/cal_after.json" \
    --offset-csv "$scratch/off_after.csv"
  timed calibrate_before "$round" "$before" calibrate "$rec" --out "$scratch/cal_before.json" \
    --offset-csv "$scratch/off_before.csv"
  timed grid_after "$round" "$after" grid "$rec" --out "$scratch/grid_after.csv"
  timed grid_before "$round" "$before" grid "$rec" --out "$scratch/grid_before.csv"
done

/usr/bin/python3 - "$tsv" <<'PY'
import collections, statistics as st, sys
runs = collections.defaultdict(lambda: collections.defaultdict(list))
for line in open(sys.argv[1]):
    r, tag, wall, user, system, rss = line.split()
    runs[int(r)][tag].append((float(wall), float(user) + float(system), int(rss)))
tags = ["grid_before", "grid_after", "calibrate_before", "calibrate_after"]
ratios = collections.defaultdict(list)
for r in sorted(runs):
    numpy_s = runs[r]["numpy"][0][0]
    cells = [f"round {r}: numpy {numpy_s:.2f} s"]
    for tag in tags:
        wall = st.median(x[0] for x in runs[r][tag])
        cpu = st.median(x[1] for x in runs[r][tag])
        ratios[tag].append(wall / numpy_s)
        cells.append(f"{tag} {wall:.2f} s (CPU {cpu:.2f} s) = {wall / numpy_s:.3f}x")
    print("; ".join(cells))
for tag in tags:
    print(f"{tag}: median ratio to numpy {st.median(ratios[tag]):.3f}x "
          f"(rounds {', '.join('%.3f' % x for x in ratios[tag])})")
for tag in tags + ["numpy"]:
    every = [x for r in runs for x in runs[r][tag]]
    print(f"{tag}: wall {st.median(x[0] for x in every):.2f} s, CPU {st.median(x[1] for x in every):.2f} s, "
          f"peak RSS {max(x[2] for x in every) / 1024:.0f} MiB, {len(every)} runs")
PY
echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
