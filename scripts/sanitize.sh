#!/usr/bin/env bash
# Builds the test suite with GCC's AddressSanitizer and UndefinedBehaviorSanitizer into
# build-asan/ (RelWithDebInfo: -O2 -g; any UB report aborts the test) and runs it with CTest.
#
#   scripts/sanitize.sh [REGEX]       only the tests whose names match REGEX (ctest -R)
#
# Environment: ZOMEFAB_SANITIZE_FILTER (the same as REGEX), ZOMEFAB_SANITIZE_EXCLUDE (ctest -E, e.g.
# 'Cli\.' for the model builds, which take far longer under ASan), ZOMEFAB_SANITIZE_BUILD_DIR
# (default build-asan), ZOMEFAB_SANITIZE_JOBS (build and test jobs, default: the number of cores).
# Packages: those of scripts/setup.sh (run it first on a fresh machine).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

build_dir="${ZOMEFAB_SANITIZE_BUILD_DIR:-build-asan}"
jobs="${ZOMEFAB_SANITIZE_JOBS:-$(nproc)}"
filter="${1:-${ZOMEFAB_SANITIZE_FILTER:-}}"
exclude="${ZOMEFAB_SANITIZE_EXCLUDE:-}"

flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" >/dev/null
# The tests and the binary the CLI tests run; not the benchmarks.
cmake --build "$build_dir" -j "$jobs" --target zomefab_tests zomefab

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
args=(--test-dir "$build_dir" --output-on-failure -j "$jobs")
[ -z "$filter" ] || args+=(-R "$filter")
[ -z "$exclude" ] || args+=(-E "$exclude")
ctest "${args[@]}"
