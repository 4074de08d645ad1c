#!/usr/bin/env bash
# Writes the workflow tests' recordings into DIR: three 5-minute walks with known offsets
# (walk_a 12, walk_b -5, walk_c 30 degrees), and with --bad also a corrupt file (a row
# with a field missing) and one with no walking (2 minutes of rest).
# Usage: make_recordings.sh SHANKCAL DIR [--bad]
set -euo pipefail
shankcal=$1 dir=$2 bad=${3:-}
scenarios="$(cd "$(dirname "$0")/../.." && pwd)/datasets"
mkdir -p "$dir"
seed=1
for walk in a:12 b:-5 c:30; do
  "$shankcal" simulate --scenario "$scenarios/straight_walk.json" --seed $seed \
    --offset-deg "${walk#*:}" --out "$dir/walk_${walk%%:*}.csv" >/dev/null
  seed=$((seed + 1))
done
if [ "$bad" = "--bad" ]; then
  # Line 100 loses its last field: shankcal refuses the file (exit 2, "too few fields").
  sed '100s/,[^,]*$//' "$dir/walk_a.csv" > "$dir/corrupt.csv"
  rest=$(mktemp --suffix=.json)
  echo '{"name": "sitting", "sample_rate_hz": 100,
         "bouts": [{"activity": "rest", "duration_s": 120}]}' > "$rest"
  "$shankcal" simulate --scenario "$rest" --seed 1 --out "$dir/sitting.csv" >/dev/null
  rm "$rest"
fi
