#!/usr/bin/env bash
# Regression outputs: runs one shankcal binary over the bundled scenarios and the shared
# real recordings, and keeps every output (GRID.csv, OFF.csv, OUT.json, the report and a
# LEG.csv) in one folder. Two such folders, from the binaries before and after a change,
# are then compared by regression_compare.py (timings aside).
#
#   bash benchmarks/regression.sh OUT_DIR [SHANKCAL] [--quick]
#   python3 benchmarks/regression_compare.py BEFORE_DIR AFTER_DIR
#
# SHANKCAL defaults to ./build/shankcal. --quick leaves out the 14 h day (5 M samples).
# The real recordings are read from ../shared/realdata when it is there.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: regression.sh OUT_DIR [SHANKCAL] [--quick]}
exe=${2:-$here/build/shankcal}
quick=${3:-}
[ -x "$exe" ] || { echo "regression: no executable $exe" >&2; exit 1; }
exe=$(cd "$(dirname "$exe")" && pwd)/$(basename "$exe")
mkdir -p "$out"
out=$(cd "$out" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Every path a run sees is relative to $work, so that the outputs (which name their
# inputs) of two runs in two folders compare byte for byte.
cd "$work"
mkdir -p in o bin
ln -s "$exe" bin/shankcal  # the JSON records the command line, argv[0] too
exe=bin/shankcal
[ -d "$here/../shared/realdata" ] && ln -s "$here/../shared/realdata" real

# run NAME ARGS...: records the exit code, so that a refusal is compared too.
run() {
  local name=$1; shift
  set +e
  "$exe" "$@" >"o/$name.stdout" 2>"o/$name.stderr"
  echo $? >"o/$name.exit"
  set -e
}

# case NAME CSV AXES [calibrate options...]: grid, calibrate with offsets CSV and report,
# and apply.
case_run() {
  local name=$1 csv=$2 axes=$3; shift 3
  run "$name.grid" grid "$csv" --axes="$axes" --out "o/$name.grid.csv"
  run "$name.calibrate" calibrate "$csv" --axes="$axes" --out "o/$name.json" \
    --offset-csv "o/$name.offsets.csv" --report "o/$name.report.html" --quiet "$@"
  if [ -f "o/$name.json" ] && grep -q '"offset_observable": true' "o/$name.json"; then
    run "$name.apply" apply "$csv" --calibration "o/$name.json" --out in/leg.csv
    # LEG.csv is as large as the input: keep its checksum.
    if [ -f in/leg.csv ]; then sha256sum <in/leg.csv | cut -d' ' -f1 >"o/$name.leg.sha256"; fi
    rm -f in/leg.csv
  fi
}

scenarios=(fig2_straight fig3_curve straight_walk day_2h)
[ "$quick" = "--quick" ] || scenarios+=(day_14h)
for s in "${scenarios[@]}"; do
  run "sim_$s.simulate" simulate --scenario "$here/datasets/$s.json" --seed 1 \
    --out "in/$s.csv" --truth "o/sim_$s.truth.csv"
  sha256sum <"in/$s.csv" | cut -d' ' -f1 >"o/sim_$s.recording.sha256"
  case_run "sim_$s" "in/$s.csv" x,y,z
  rm -f "in/$s.csv"
done
# Re-seat steps and non-default options.
run sim_steps.simulate simulate --hours 2 --seed 3 --reseat-steps 2 --out "in/steps.csv" \
  --truth "o/sim_steps.truth.csv"
case_run sim_steps "in/steps.csv" x,y,z
case_run sim_steps_options "in/steps.csv" x,y,z --bias-model constant --knot-spacing 300 \
  --offset-random-walk 3 --min-step 3 --outlier-threshold 4 --smoothing 0.5
case_run sim_steps_nosteps "in/steps.csv" x,y,z --no-steps --bias-knot-spacing 1800 \
  --bias-random-walk 0.1 --bias-prior 2
rm -f "in/steps.csv"

real=real
if [ -d "$real" ]; then
  for f in "$real"/ncsu_terrain_*_shin_40hz.csv "$real"/realworld_*.csv; do
    case "$f" in *.labels.csv) continue ;; esac
    case_run "real_$(basename "$f" .csv)" "$f" -z,y,x
  done
  for f in "$real"/hugadb_*.csv; do case_run "real_$(basename "$f" .csv)" "$f" z,-x,-y; done
  for f in "$real"/gaitmap_*.csv; do case_run "real_$(basename "$f" .csv)" "$f" x,z,-y; done
else
  echo "regression: no ../shared/realdata, real recordings left out" >&2
fi
cp o/* "$out"/
echo "regression: $(ls "$out" | wc -l) files in $out"
