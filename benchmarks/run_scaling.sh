#!/usr/bin/env bash
# Whole-process scaling benchmark of `shankcal grid` and `shankcal calibrate` against the
# numpy 1-degree grid yardstick (numpy_grid.py), on simulated daily-life recordings.
#
# Usage: benchmarks/run_scaling.sh [--build-dir DIR] [--scratch DIR] [--hours "1 2 7 14"]
#                                  [--repeats N] [--with-week] [--week-repeats N]
#                                  [--python PY] [--out TABLE.md] [--report-only]
#
# For each length H it makes rec_Hh.csv with `shankcal simulate --hours H --seed 1` (kept
# and reused in the scratch dir), then runs, N times and interleaved (grid, calibrate,
# numpy, parse, grid, calibrate, ...) so that the noise of a shared machine hits all alike:
#   shankcal grid rec.csv --out grid.csv
#   shankcal calibrate rec.csv --out cal.json --offset-csv off.csv
#   numpy_grid.py rec.csv --out np.csv
#   shankcal_parse_only rec.csv
# each under /usr/bin/time -f '%e %M %U %S' (wall s, peak RSS KiB, user and sys s). It prints a Markdown
# table of medians, the ratios calibrate/numpy and grid/numpy (from the same run), peak
# RSS, parse MB/s and the grid-vs-numpy agreement (compare_grid.py), then the targets.
# --with-week adds a 7-day (168 h) file, about 4 GB of CSV, if `df` shows room for it; the
# simulator stops at 72 h, so the week is 7 simulated days (seeds 1..7) end to end.
# --report-only prints the table again from the scratch dir's measurements.tsv.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/.." && pwd)"
build_dir="$repo/build-bench"
scratch="${SHANKCAL_BENCH_DIR:-/tmp/shankcal-bench}"
hours_list="1 2 7 14"
repeats=3
with_week=0
week_repeats=1
python=""
out_md=""
report_only=0

while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --scratch) scratch="$2"; shift 2 ;;
    --hours) hours_list="$2"; shift 2 ;;
    --repeats) repeats="$2"; shift 2 ;;
    --with-week) with_week=1; shift ;;
    --week-repeats) week_repeats="$2"; shift 2 ;;
    --python) python="$2"; shift 2 ;;
    --out) out_md="$2"; shift 2 ;;
    --report-only) report_only=1; shift ;;
    -h|--help) sed -n "2,24p" "$0"; exit 0 ;;
    *) echo "run_scaling.sh: unknown option $1" >&2; exit 1 ;;
  esac
done

shankcal="$build_dir/shankcal"
parse_only="$build_dir/benchmarks/shankcal_parse_only"
for exe in "$shankcal" "$parse_only"; do
  if [[ ! -x "$exe" ]]; then
    echo "run_scaling.sh: $exe missing; build with" >&2
    echo "  cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release -DSHANKCAL_BUILD_BENCHMARKS=ON && cmake --build build-bench -j2" >&2
    exit 1
  fi
done

# A python with numpy: prefer Debian's /usr/bin/python3 + python3-numpy.
if [[ -z "$python" ]]; then
  for candidate in /usr/bin/python3 python3; do
    if "$candidate" -c 'import numpy' 2>/dev/null; then python="$candidate"; break; fi
  done
fi
if [[ -z "$python" ]]; then
  echo "run_scaling.sh: no python3 with numpy; run: apt-get install -y python3-numpy" >&2
  exit 1
fi

if [[ ! -x /usr/bin/time ]]; then
  if [[ $(id -u) -eq 0 ]] && command -v apt-get >/dev/null; then
    apt-get install -y -qq time >/dev/null
  else
    echo "run_scaling.sh: /usr/bin/time missing; run: apt-get install -y time" >&2
    exit 1
  fi
fi

mkdir -p "$scratch"
raw="$scratch/measurements.tsv"
if [[ $report_only -eq 0 ]]; then
  : > "$raw"
fi

# Estimated CSV bytes per simulated hour (100 Hz, t + gyro + accel): measured 24-25 MB.
bytes_per_hour=25000000

# The simulator accepts at most 72 h (src/simulator.cc), so a longer recording is made of
# whole 24 h days with seeds 1, 2, ..., their times shifted to follow each other (one
# 100 Hz stream, no gap at midnight); a remainder shorter than a day comes last.
max_simulate_hours=72

simulate_to() {  # H SEED PATH
  "$shankcal" simulate --hours "$1" --seed "$2" --out "$3" >/dev/null
}

make_recording() {  # H -> prints the path; fails without leaving a .ok marker
  local h="$1" path="$scratch/rec_${1}h.csv"
  if [[ -s "$path" && -f "$path.ok" ]]; then
    echo "$path"
    return 0
  fi
  rm -f "$path" "$path.ok"
  if awk -v h="$h" 'BEGIN { exit !(h <= '"$max_simulate_hours"') }'; then
    echo "simulating $h h -> $path" >&2
    simulate_to "$h" 1 "$path" || { echo "run_scaling.sh: simulate --hours $h failed" >&2; return 1; }
    echo "shankcal simulate --hours $h --seed 1" > "$path.ok"
  else
    local days remainder day part offset_s
    days=$(awk -v h="$h" 'BEGIN { printf "%d", h / 24 }')
    remainder=$(awk -v h="$h" -v d="$days" 'BEGIN { printf "%g", h - 24 * d }')
    local extra_text=""
    [[ "$remainder" != 0 ]] && extra_text=" + $remainder h"
    echo "simulating $h h as $days days of 24 h$extra_text -> $path" >&2
    part="$scratch/.day.csv"
    for ((day = 0; day < days + 1; ++day)); do
      local hours_now=24
      if (( day == days )); then
        [[ "$remainder" == 0 ]] && break
        hours_now="$remainder"
      fi
      simulate_to "$hours_now" $((day + 1)) "$part" ||
        { echo "run_scaling.sh: simulate failed for day $((day + 1))" >&2; rm -f "$part" "$path"; return 1; }
      offset_s=$((day * 86400))
      if (( day == 0 )); then
        cat "$part" > "$path"
      else
        # Shift t (5 decimals, as the writer prints it); the other columns pass unchanged.
        awk -F, -v off="$offset_s" 'NR > 1 { $1 = sprintf("%.5f", $1 + off); print }' OFS=, \
          "$part" >> "$path"
      fi
      rm -f "$part"
    done
    echo "days of shankcal simulate --hours 24 --seed 1..$days, concatenated" > "$path.ok"
  fi
  echo "$path"
}

# timed TOOL H REPEAT -- CMD...: appends "tool h repeat wall_s rss_kib user_s sys_s rc extra"
# to $raw.
timed() {
  local tool="$1" h="$2" r="$3"; shift 4
  local tfile="$scratch/.time" ofile="$scratch/.stdout.$tool" rc=0
  /usr/bin/time -f '%e %M %U %S' -o "$tfile" "$@" >"$ofile" 2>"$scratch/.stderr.$tool" || rc=$?
  local extra="-"
  if [[ "$tool" == parse ]]; then
    extra="$(sed -n 's/.*mb_per_s=\([0-9.]*\).*/\1/p' "$ofile")"
  fi
  if [[ $rc -ne 0 ]]; then
    echo "run_scaling.sh: $tool on ${h} h exited $rc: $(tail -1 "$scratch/.stderr.$tool")" >&2
  fi
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$tool" "$h" "$r" $(tail -1 "$tfile") "$rc" "$extra" >> "$raw"
}

run_length() {  # H N
  local h="$1" n="$2" rec
  rec="$(make_recording "$h")" || return 1
  cat "$rec" > /dev/null  # warm the page cache once, for every tool alike
  local rows
  rows=$(( $(wc -l < "$rec") - 1 ))
  printf 'meta\t%s\t0\t%s\t%s\t0\t0\t0\t-\n' "$h" "$rows" "$(stat -c %s "$rec")" >> "$raw"
  for ((r = 1; r <= n; ++r)); do
    echo "  ${h} h, repeat $r/$n" >&2
    timed grid "$h" "$r" -- "$shankcal" grid "$rec" --out "$scratch/grid_${h}h.csv"
    timed calibrate "$h" "$r" -- "$shankcal" calibrate "$rec" --out "$scratch/cal_${h}h.json" \
      --offset-csv "$scratch/off_${h}h.csv" --quiet
    timed numpy "$h" "$r" -- "$python" "$here/numpy_grid.py" "$rec" --out "$scratch/np_${h}h.csv"
    timed parse "$h" "$r" -- "$parse_only" "$rec" --repeat 3
  done
  local agreement
  agreement="$("$python" "$here/compare_grid.py" "$scratch/grid_${h}h.csv" "$scratch/np_${h}h.csv" \
    | tee "$scratch/compare_${h}h.txt" | sed -n 's/.*active windows: [0-9]*\/[0-9]* = \([0-9.]*\)%.*/\1/p')"
  printf 'agree\t%s\t0\t%s\t0\t0\t0\t0\t-\n' "$h" "${agreement:-nan}" >> "$raw"
}

echo "scratch: $scratch; python: $python ($("$python" -c 'import numpy; print("numpy", numpy.__version__)'))" >&2
if [[ $report_only -eq 0 ]]; then
  for h in $hours_list; do run_length "$h" "$repeats" || echo "run_scaling.sh: ${h} h skipped" >&2; done
fi

if [[ $with_week -eq 1 && $report_only -eq 0 ]]; then
  need=$(( 168 * bytes_per_hour * 13 / 10 ))  # CSV plus outputs and margin
  avail=$(( $(df --output=avail -B1 "$scratch" | tail -1) ))
  if [[ -f "$scratch/rec_168h.csv.ok" ]] || (( avail > need )); then
    run_length 168 "$week_repeats" || echo "run_scaling.sh: the 7-day file skipped" >&2
  else
    echo "run_scaling.sh: skipping the 7-day file: $((avail / 1000000)) MB free in $scratch, need $((need / 1000000)) MB" >&2
  fi
fi

machine="$(nproc) cores ($(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1)), $(free -g | awk '/Mem:/ {print $2}') GiB RAM, load $(cut -d' ' -f1-3 /proc/loadavg)"
"$python" - "$raw" "$machine" "$repeats" <<'PY' | tee ${out_md:+"$out_md"}
import statistics, sys
raw, machine, repeats = sys.argv[1], sys.argv[2], sys.argv[3]
runs, meta, agree, failed = {}, {}, {}, set()
for line in open(raw):
    tool, h, r, a, b, user, system, rc, extra = line.rstrip("\n").split("\t")
    h = float(h)
    if tool == "meta":
        meta[h] = (int(a), int(b))
    elif tool == "agree":
        agree[h] = a
    else:
        runs.setdefault((tool, h), []).append((float(a), int(b) / 1024.0,
                                               float(extra) if extra not in ("-", "") else None,
                                               float(user) + float(system)))
        if rc != "0":
            failed.add((tool, h))
med = lambda xs: statistics.median(xs) if xs else float("nan")
def wall(tool, h): return med([x[0] for x in runs.get((tool, h), [])])
def cpu(tool, h): return med([x[3] for x in runs.get((tool, h), [])])
def rss(tool, h): return max([x[1] for x in runs.get((tool, h), [])], default=float("nan"))
def ratio(tool, h):
    # ratio per repeat (same interleaved round), then the median
    a, b = runs.get((tool, h), []), runs.get(("numpy", h), [])
    return med([x[0] / y[0] for x, y in zip(a, b)])
hours = sorted(meta)
print(f"Machine: {machine}. Medians of {repeats} interleaved repeats (7-day: see row).")
print("grid/calibrate: 2 threads (the CLI default); numpy: 1 thread (elementwise numpy).")
print("Wall-time ratios are per interleaved round, then the median. CPU s = user + sys (less")
print("disturbed by other load than wall time). parse MB/s: shankcal_parse_only, 2 threads, page cache warm.")
print()
print("| hours | samples | CSV MB | grid s | calibrate s | numpy s | grid/numpy | calibrate/numpy | CPU s grid / calibrate / numpy | peak RSS MiB grid / calibrate / numpy | parse MB/s | agree % |")
print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for h in hours:
    rows, size = meta[h]
    n = len(runs.get(("grid", h), []))
    flag = lambda t: "!" if (t, h) in failed else ""
    print(f"| {h:g}{'' if n == int(repeats) else f' (n={n})'} | {rows} | {size / 1e6:.0f} | "
          f"{wall('grid', h):.2f}{flag('grid')} | {wall('calibrate', h):.2f}{flag('calibrate')} | "
          f"{wall('numpy', h):.2f}{flag('numpy')} | {ratio('grid', h):.3f} | {ratio('calibrate', h):.3f} | "
          f"{cpu('grid', h):.2f} / {cpu('calibrate', h):.2f} / {cpu('numpy', h):.2f} | "
          f"{rss('grid', h):.0f} / {rss('calibrate', h):.0f} / {rss('numpy', h):.0f} | "
          f"{med([x[2] for x in runs.get(('parse', h), []) if x[2]]):.0f} | {agree.get(h, 'nan')} |")
if failed:
    print("\n'!': a run exited non-zero (see stderr above).")

# Targets, judged on the 14 h file (the issue's day) and on the growth over lengths.
day = 14.0 if 14.0 in meta else (hours[-1] if hours else None)
if day is None:
    sys.exit(0)
def ok(x): return "yes" if x else "**no**"
g, c, npy = wall("grid", day), wall("calibrate", day), wall("numpy", day)
peak = max(rss("grid", day), rss("calibrate", day))
parse = med([x[2] for x in runs.get(("parse", day), []) if x[2]])
print()
print(f"Targets on the {day:g} h file:")
print()
print("| what | must | aim | measured | must met | aim met |")
print("|---|---|---|---:|---|---|")
cr = lambda t: cpu(t, day) / cpu("numpy", day)
print(f"| calibrate end to end | <= 0.5x numpy | <= 1 s | {ratio('calibrate', day):.3f}x wall ({cr('calibrate'):.3f}x CPU), {c:.2f} s | {ok(ratio('calibrate', day) <= 0.5)} | {ok(c <= 1.0)} |")
print(f"| grid | <= 0.1x numpy | <= 0.3 s | {ratio('grid', day):.3f}x wall ({cr('grid'):.3f}x CPU), {g:.2f} s | {ok(ratio('grid', day) <= 0.1)} | {ok(g <= 0.3)} |")
print(f"| peak RSS of either | <= 1024 MiB | <= 300 MB | {peak:.0f} MiB | {ok(peak <= 1024)} | {ok(peak * 1.048576 <= 300)} |")
print(f"| CSV parse | >= 200 MB/s | >= 1000 MB/s | {parse:.0f} MB/s | {ok(parse >= 200)} | {ok(parse >= 1000)} |")
if len(hours) >= 2:
    # Linear growth: CPU seconds per hour (less disturbed by other load than wall time)
    # should stay flat from the shortest to the longest file.
    short, long_ = hours[0], hours[-1]
    growth = {t: (cpu(t, long_) / long_) / (cpu(t, short) / short) for t in ("grid", "calibrate", "numpy")}
    detail = "; ".join(f"{t} " + " / ".join(f"{cpu(t, h) / h:.2f}" for h in hours) for t in ("grid", "calibrate", "numpy"))
    worst = max(growth["grid"], growth["calibrate"])
    week = (f"{ok(wall('calibrate', 168.0) <= 10)} (calibrate {wall('calibrate', 168.0):.1f} s, "
            f"grid {wall('grid', 168.0):.1f} s, peak RSS {max(rss('grid', 168.0), rss('calibrate', 168.0)):.0f} MiB)"
            if 168.0 in meta else "not run")
    print(f"| growth with length | linear; 7 days runs | 7 days <= 10 s | CPU s per hour at {' / '.join(f'{h:g}' for h in hours)} h: {detail} | "
          f"{ok(worst <= 1.3)} ({long_:g} h / {short:g} h CPU per hour: grid {growth['grid']:.2f}x, calibrate {growth['calibrate']:.2f}x) | {week} |")
PY
