#!/usr/bin/env bash
# Builds the library, the tool and the whole test suite with AddressSanitizer and
# UndefinedBehaviorSanitizer (GCC) in build-asan/, and runs the suite under them: any
# memory error, leak or undefined behaviour fails the test that hit it.
# Usage: scripts/sanitize.sh [extra CMake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."

flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# Under AddressSanitizer Eigen stops trusting malloc's 16-byte alignment and stores its own
# offset before each block, while Debian's (uninstrumented) Ceres allocates the plain way:
# a matrix allocated in Ceres and freed in our code then reads 8 bytes before its block.
# Keep both sides on glibc's aligned malloc, as in the normal build.
flags="$flags -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
jobs=$(nproc 2>/dev/null || echo 2)
# -O1 keeps the instrumented suite fast enough while leaving stacks readable, and -g1
# (line tables: stacks keep file and line) compiles in 0.84x the time of -g. Not -O0 for
# the tests' own code: the inline functions they share with the library (Eigen's) were
# then linked from the -O0 copies, and the suite took 3x as long to run as it saved in
# compiling. No Python module: an instrumented extension does not load into Debian's
# uninstrumented python3.
#
# A unity build (CMAKE_UNITY_BUILD: each target's files compiled in batches of 8 as one
# translation unit) takes about half the CPU time of one file at a time (about 450 s
# against 892 s on 2 cores): the instrumented code of the headers (Eigen, Ceres,
# GoogleTest, nlohmann-json) is compiled once per batch instead of once per file. The
# checks are the same: the sanitizers instrument each function alike. The price: the files
# of one target must not give two different things one name in an anonymous namespace, or
# this build alone fails to compile; give one of them a name of its own. Ninja, where this
# build directory is new and ninja is installed (scripts/setup.sh installs it): unlike make
# it compiles a target's files while the libraries it links are still being built, which
# keeps both cores busy. Build wall time on 2 cores: make 590 s, Ninja 500 s, Ninja and
# unity 278 s.
generator=()
if [ ! -f build-asan/CMakeCache.txt ] && command -v ninja >/dev/null; then
  generator=(-G Ninja)
fi
cmake -S . -B build-asan "${generator[@]}" -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$flags" \
  -DCMAKE_UNITY_BUILD=ON \
  -DSHANKCAL_BUILD_PYTHON=OFF "$@" >/dev/null
cmake --build build-asan -j"$jobs"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j"$jobs"
