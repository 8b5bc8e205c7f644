#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, CMake option ZOMEFAB_FUZZ) with clang-14, ASan and UBSan
# into build-fuzz/ and runs each on a copy of its seed corpus (fuzz/corpus/NAME/).
#
#   scripts/fuzz.sh [TARGET...]        all targets, or the named ones (mesh_obj, vef, ...)
#
# Environment: FUZZ_RUNS (runs per target, default 1000000), FUZZ_MAX_TIME (seconds per target,
# a safety cap, default 2400), FUZZ_BUILD_DIR (default build-fuzz), FUZZ_BUILD_JOBS (default: the
# number of cores), FUZZ_NO_BUILD=1 (run what is built). Per target it prints the runs, the
# seconds and the result; crashes, hangs (-timeout=10) and sanitizer reports are kept as
# build-fuzz/work/NAME/crash-* (leak-*, timeout-*, oom-*) with the log beside them, and make the
# script exit non-zero. The corpus grown by a run stays in build-fuzz/work/NAME/corpus.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

runs="${FUZZ_RUNS:-1000000}"
max_time="${FUZZ_MAX_TIME:-2400}"
build_dir="${FUZZ_BUILD_DIR:-build-fuzz}"
jobs="${FUZZ_BUILD_JOBS:-$(nproc)}"

# clang-14 and its fuzzer and sanitizer runtimes (Debian 12), as setup.sh installs the rest.
packages=(clang-14 libclang-rt-14-dev llvm-14)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "fuzz: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

all_targets=(mesh_obj mesh_stl_ascii mesh_stl_binary mesh_ply mesh_off vzome vef frame_json inventory printer
             pieces_json assembly_json bom)
targets=("$@")
((${#targets[@]})) || targets=("${all_targets[@]}")

if [ "${FUZZ_NO_BUILD:-0}" != 1 ]; then
  # -O1 -g and assertions on (no NDEBUG): an assertion a bad input reaches is a finding too.
  CC=clang-14 CXX=clang++-14 cmake -S . -B "$build_dir" -G Ninja -DZOMEFAB_FUZZ=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" >/dev/null
  cmake --build "$build_dir" -j "$jobs" --target "${targets[@]/#/fuzz_}"
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
failed=0
printf '%-16s %10s %9s %8s  %s\n' target runs seconds exec/s result
for t in "${targets[@]}"; do
  work="$build_dir/work/$t"
  rm -rf "$work"
  mkdir -p "$work/corpus"
  cp -r "fuzz/corpus/$t/." "$work/corpus/"
  start=$(date +%s.%N)
  rc=0
  "$build_dir/fuzz/fuzz_$t" -runs="$runs" -max_total_time="$max_time" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" >"$work/log" 2>&1 || rc=$?
  end=$(date +%s.%N)
  done_runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log" | tail -1)
  seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.0f", b - a }')
  rate=$(awk -v n="${done_runs:-0}" -v s="$seconds" 'BEGIN { printf "%.0f", (s > 0 ? n / s : 0) }')
  artifacts=$(find "$work" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \
    -o -name 'slow-unit-*' \) -printf '%f ' | sed 's/ $//')
  if [ "$rc" -ne 0 ] || [ -n "$artifacts" ]; then
    result="FAILED (exit $rc${artifacts:+: $artifacts}; log $work/log)"
    failed=1
  elif [ "${done_runs:-0}" -lt "$runs" ]; then
    result="ok, stopped by the ${max_time} s cap"
  else
    result="ok"
  fi
  printf '%-16s %10s %9s %8s  %s\n' "$t" "${done_runs:-?}" "$seconds" "$rate" "$result"
done
exit "$failed"
