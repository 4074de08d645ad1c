#!/usr/bin/env bash
# Reproduces the paper's experiments on the bundled scenarios (datasets/README.md).
# Usage: datasets/reproduce_paper.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
out=${2:-out/paper}
mkdir -p "$out"
shankcal="$build/shankcal"

echo "== Fig. 2: straight walking, STL against theta in 5-degree steps (truth 5 deg)"
"$shankcal" simulate --scenario datasets/fig2_straight.json --seed 1 \
  --out "$out/fig2.csv" --truth "$out/fig2_truth.csv"
"$shankcal" grid "$out/fig2.csv" --step 5 --out "$out/fig2_grid5.csv" --sweep-csv "$out/fig2_sweep.csv"

echo "== Fig. 3: gentle curve (65 m radius) at slow, mid and fast speed (truth 12 deg)"
"$shankcal" simulate --scenario datasets/fig3_curve.json --seed 1 \
  --out "$out/fig3.csv" --truth "$out/fig3_truth.csv"
"$shankcal" grid "$out/fig3.csv" --out "$out/fig3_grid.csv"
python3 - "$out/fig3_grid.csv" "$out/fig3_truth.csv" <<'PY'
import csv, sys
truth = {round(float(r["t"]) * 10): r for r in csv.DictReader(open(sys.argv[2]))}
speeds = {}
for r in csv.DictReader(open(sys.argv[1])):
    tr = truth.get(round(float(r["t"]) * 10))
    if tr is None or tr["activity"] != "curve":
        continue
    t = float(r["t"])
    speed = "slow" if t < 115 else ("mid" if t < 205 else "fast")
    speeds.setdefault(speed, []).append(int(r["grid_deg"]))
for speed in ("slow", "mid", "fast"):
    g = sorted(speeds[speed])
    inside = sum(1 for x in g if 10 <= x <= 15) / len(g)
    print(f"  {speed}: {len(g)} windows, median {g[len(g) // 2]} deg, "
          f"10-90% range {g[len(g) // 10]}..{g[9 * len(g) // 10]} deg, {100 * inside:.0f}% within 10-15 deg")
PY

echo "== 14 h day: grid and calibration (truth drifts 12 -> 22 deg)"
"$shankcal" simulate --scenario datasets/day_14h.json --seed 1 \
  --out "$out/day14.csv" --truth "$out/day14_truth.csv"
"$shankcal" calibrate "$out/day14.csv" --out "$out/day14.json" --offset-csv "$out/day14_offsets.csv"
python3 benchmarks/evaluate_synthetic.py "$out/day14_offsets.csv" "$out/day14_truth.csv" "$out/day14.json"
