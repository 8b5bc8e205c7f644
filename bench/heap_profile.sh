#!/usr/bin/env bash
# What a zomefab command holds live at its largest, by the code that allocated it: runs the
# command with tcmalloc's heap sampling (bench/heap_sampler.cpp writes a sample each time the
# resident size grows by 200 MB), then prints the largest sample's top allocators, by themselves
# and with what they call. Needs google-pprof (Debian package google-perftools).
#   bench/heap_profile.sh OUT_PREFIX build/zomefab build data/spot.obj --height 600 -o /tmp/x --no-estimate -q
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
(($# >= 2)) || { echo "usage: bench/heap_profile.sh OUT_PREFIX PROGRAM [ARGS...]" >&2; exit 2; }
prefix="$1"; shift
sampler="$here/build/bench/libzomefab_heap_sampler.so"
[[ -f "$sampler" ]] || { echo "heap_profile: $sampler is not built (ninja -C build)" >&2; exit 2; }
command -v google-pprof >/dev/null || { echo "heap_profile: google-pprof is missing (apt-get install google-perftools)" >&2; exit 2; }
rm -f "$prefix".*.heap
TCMALLOC_SAMPLE_PARAMETER=524288 ZOMEFAB_HEAP_PREFIX="$prefix" \
  LD_PRELOAD="/usr/lib/x86_64-linux-gnu/libtcmalloc.so.4 $sampler" "$@"
largest="" best=-1
for f in "$prefix".*.heap; do
  [[ -e "$f" ]] || continue
  mb=$(google-pprof --text "$1" "$f" 2>/dev/null | awk '/^Total:/ {print int($2)}')
  if (( mb > best )); then best=$mb; largest=$f; fi
done
[[ -n "$largest" ]] || { echo "heap_profile: no sample written (the command stayed under 200 MB)" >&2; exit 0; }
echo "largest live heap: $largest ($best MB)"
google-pprof --text "$1" "$largest" 2>/dev/null | head -20
echo "--- with what they call:"
google-pprof --text --cum "$1" "$largest" 2>/dev/null | grep "zomefab::" | head -20
