#!/usr/bin/env bash
# The evidence for the calibration defaults: offset RMS error in walking windows and
# sigma calibration over simulated days, for a grid of knot spacings and offset
# random-walk priors. Usage: benchmarks/choose_defaults.sh [BUILD_DIR] [SCRATCH_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
scratch=${2:-/tmp/shankcal-defaults}
mkdir -p "$scratch"
seeds=${SEEDS:-"1 2 3"}
scenarios=${SCENARIOS:-"day_2h straight_walk"}
spacings=${SPACINGS:-"60 120 300"}
walks=${WALKS:-"0.5 1 2 3"}
for scenario in $scenarios; do
  for seed in $seeds; do
    [ -f "$scratch/$scenario-$seed.csv" ] || "$build/shankcal" simulate \
      --scenario "datasets/$scenario.json" --seed "$seed" \
      --out "$scratch/$scenario-$seed.csv" --truth "$scratch/$scenario-$seed-truth.csv" >/dev/null
  done
done
printf "| scenario | knot spacing s | random walk deg/sqrt(h) | spline RMS deg (per seed) | grid RMS deg | RMS(error/sigma) |\n|---|---|---|---|---|---|\n"
for scenario in $scenarios; do
  for spacing in $spacings; do
    for walk in $walks; do
      spline=""; grid=""; ratio=""
      for seed in $seeds; do
        base="$scratch/$scenario-$seed"
        "$build/shankcal" calibrate "$base.csv" --out "$base.json" --offset-csv "$base-off.csv" \
          --knot-spacing "$spacing" --offset-random-walk "$walk" --quiet
        read -r s g r < <(python3 benchmarks/evaluate_synthetic.py "$base-off.csv" "$base-truth.csv" \
          "$base.json" --json | python3 -c 'import json,sys; d=json.load(sys.stdin); print("%.2f %.2f %.2f" % (d["spline_rms_deg"], d["grid_rms_deg"], d["error_over_sigma_rms"]))')
        spline+="$s "; grid+="$g "; ratio+="$r "
      done
      printf "| %s | %s | %s | %s | %s | %s |\n" "$scenario" "$spacing" "$walk" "$spline" "$grid" "$ratio"
    done
  done
done
