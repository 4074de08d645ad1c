#!/usr/bin/env bash
# Set-up, then the main job on the bundled default: simulate the 2 h day of
# datasets/day_2h.json, calibrate it, and score the result against the simulator's truth.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p out
./build/shankcal simulate --scenario datasets/day_2h.json --seed 1 \
  --out out/day_2h.csv --truth out/day_2h_truth.csv
./build/shankcal calibrate out/day_2h.csv --out out/day_2h.json --offset-csv out/day_2h_offsets.csv
python3 benchmarks/evaluate_synthetic.py out/day_2h_offsets.csv out/day_2h_truth.csv out/day_2h.json \
  | grep -E "walking_windows|spline_rms_deg|grid_rms_deg|bias_error_deg_s"
