#!/usr/bin/env bash
# The synthetic days' scores: offset RMS error, RMS(error / sigma), bias error and the
# re-seat steps, against the simulator's truth (evaluate_synthetic.py).
#
# Usage: benchmarks/synthetic_days.sh [--shankcal EXE] [--scratch DIR] [--seeds "1 2 3 4"]
#                                     [--with-14h] [--out TABLE.md] [-- calibrate options...]
#
# The days: 2 h of each gait model (datasets/day_2h.json, model A, the one the estimator
# was tuned on; day_2h_gait_b.json, model B, written for testing), seeds 1-4, each with
# its re-seat step and without it (--reseat-steps 0): 16 days. --seeds picks others (a
# check on days that nothing was chosen on). --with-14h adds the 14 h
# day of each model (seed 1). The recordings are simulated once into the scratch dir
# (default /tmp/shankcal-days) and reused. Prints a Markdown table, one row per day, then
# how many days have RMS(error / sigma) within 0.6-1.4 (issue 11's target), then the
# re-seat steps against the truth (synthetic_steps.py).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/.." && pwd)"
shankcal="$repo/build/shankcal"
scratch="${SHANKCAL_DAYS_DIR:-/tmp/shankcal-days}"
with_14h=0
seeds="1 2 3 4"
out_md=""
calibrate_options=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --shankcal) shankcal="$2"; shift 2 ;;
    --scratch) scratch="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --with-14h) with_14h=1; shift ;;
    --out) out_md="$2"; shift 2 ;;
    --) shift; calibrate_options=("$@"); break ;;
    -h|--help) sed -n "2,15p" "$0"; exit 0 ;;
    *) echo "synthetic_days.sh: unknown option $1" >&2; exit 1 ;;
  esac
done
[[ -x "$shankcal" ]] || { echo "synthetic_days.sh: no executable $shankcal" >&2; exit 1; }
mkdir -p "$scratch/out"

# day NAME SCENARIO SEED [simulate options...]
days=()
day() {
  local name=$1 scenario=$2 seed=$3; shift 3
  if [[ ! -f "$scratch/$name.csv" ]]; then
    "$shankcal" simulate --scenario "$repo/datasets/$scenario" --seed "$seed" "$@" \
      --out "$scratch/$name.csv.part" --truth "$scratch/$name.truth.csv" >/dev/null
    mv "$scratch/$name.csv.part" "$scratch/$name.csv"
  fi
  "$shankcal" calibrate "$scratch/$name.csv" --out "$scratch/out/$name.json" \
    --offset-csv "$scratch/out/$name.off.csv" --quiet "${calibrate_options[@]}"
  python3 "$here/evaluate_synthetic.py" "$scratch/out/$name.off.csv" \
    "$scratch/$name.truth.csv" "$scratch/out/$name.json" --json >"$scratch/out/$name.eval.json"
  days+=("$name")
}

for model in a b; do
  scenario=day_2h.json
  [[ $model == b ]] && scenario=day_2h_gait_b.json
  for seed in $seeds; do
    day "${model}_2h_seed${seed}" "$scenario" "$seed"
    day "${model}_2h_seed${seed}_no_reseat" "$scenario" "$seed" --reseat-steps 0
  done
done
if [[ $with_14h == 1 ]]; then
  day a_14h_seed1 day_14h.json 1
  day b_14h_seed1 day_14h_gait_b.json 1
fi

table=$(python3 - "$scratch/out" "${days[@]}" <<'PY'
import json, sys
out, names = sys.argv[1], sys.argv[2:]
print("| day | spline RMS deg | RMS(error / sigma) | bout sigma deg | bias error deg/s | steps (deg +- sigma) |")
print("|---|---|---|---|---|---|")
honest = 0
for name in names:
    score = json.load(open(f"{out}/{name}.eval.json"))
    cal = json.load(open(f"{out}/{name}.json"))
    z = score["error_over_sigma_rms"]
    honest += 0.6 <= z <= 1.4
    steps = ", ".join(f"{s['size_deg']:+.2f} +- {s['sigma_deg']:.2f}" for s in cal["steps"]) or "none"
    print(f"| {name} | {score['spline_rms_deg']:.3f} | {z:.2f} | "
          f"{cal['solver']['bout_sigma_deg']:.3f} | {score['bias_error_deg_s']:.4f} | {steps} |")
print()
print(f"RMS(error / sigma) within 0.6-1.4 on {honest} of {len(names)} days.")
PY
)
steps_table=$(python3 "$here/synthetic_steps.py" "$scratch" "${days[@]}")
table="$table

$steps_table"
echo "$table"
[[ -n "$out_md" ]] && echo "$table" >"$out_md"
exit 0
