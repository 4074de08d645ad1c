#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with Debian's clang in build-fuzz/ and runs each for
# SECONDS seconds, one after the other, from the seed corpus in fuzz/corpus/. What a run
# finds is added to build-fuzz/corpus/ (the repository's seeds are not touched); a crash
# leaves its input in build-fuzz/artifacts/ and makes this script fail.
# Usage: scripts/fuzz.sh SECONDS [TARGET...]   (targets: csv_reader cli_options)
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:?usage: scripts/fuzz.sh SECONDS [TARGET...]}
shift
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(csv_reader cli_options)

clangxx=$(command -v clang++ || true)
if [ -z "$clangxx" ]; then
  echo "fuzz: clang++ not found; scripts/setup.sh installs clang and libclang-rt-dev" >&2
  exit 1
fi

jobs=$(nproc 2>/dev/null || echo 2)
# Ninja where build-fuzz/ is new and ninja is installed, as in scripts/sanitize.sh.
generator=()
if [ ! -f build-fuzz/CMakeCache.txt ] && command -v ninja >/dev/null; then
  generator=(-G Ninja)
fi
cmake -S fuzz -B build-fuzz "${generator[@]}" -DCMAKE_CXX_COMPILER="$clangxx" >/dev/null
cmake --build build-fuzz -j"$jobs" --target "${targets[@]/%/_fuzzer}" >/dev/null

status=0
for target in "${targets[@]}"; do
  corpus=build-fuzz/corpus/$target
  artifacts=build-fuzz/artifacts/$target
  mkdir -p "$corpus" "$artifacts"
  dict=fuzz/csv.dict
  [ "$target" = cli_options ] && dict=fuzz/cli.dict
  log=build-fuzz/$target.log
  echo "fuzz: $target for ${seconds} s (log: $log)"
  # -timeout: one input may take at most 20 s (a real input takes well under 1 ms; the margin
  # absorbs stalls of an overloaded machine); -rss_limit_mb: and 2 GB.
  # allocator_release_to_os_interval_ms=-1: the two spurious timeouts of the long local runs
  # were ASan handing memory back to the kernel (madvise) on an overloaded machine.
  if ASAN_OPTIONS=detect_leaks=1:allocator_release_to_os_interval_ms=-1 \
      UBSAN_OPTIONS=print_stacktrace=1 \
      ./build-fuzz/"${target}_fuzzer" "$corpus" fuzz/corpus/"$target" \
      -dict="$dict" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
      -max_len=16384 -print_final_stats=1 -artifact_prefix="$artifacts/" >"$log" 2>&1; then
    grep -E '^stat::number_of_executed_units|^#[0-9]+.*DONE' "$log" | tail -2 || true
  else
    echo "fuzz: $target FAILED; the input is in $artifacts/, the report in $log:" >&2
    grep -E -A15 '^==[0-9]+==ERROR|runtime error|deadly signal|uncaught exception' "$log" \
      | head -40 >&2 || tail -40 "$log" >&2
    status=1
  fi
done
exit "$status"
