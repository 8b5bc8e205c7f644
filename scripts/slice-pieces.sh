#!/usr/bin/env bash
# Slices every piece of a build folder with PrusaSlicer as written (with pegs, supports on,
# 20 % infill, 0.2 mm layers, PLA 1.24 g/cm³, the Ultimaker 3's bed), and prints one Markdown
# row: pieces sliced without an error, error lines, filament and time in all, and the pegs'
# support area from pieces.json. Usage: scripts/slice-pieces.sh BUILD_DIR [WORK_DIR]
set -uo pipefail
dir="$1"; work="${2:-$(mktemp -d)}"
mkdir -p "$work"
ok=0; total=0; errors=0; grams=0; seconds=0
for stl in "$dir"/pieces/piece_*.stl; do
  total=$((total + 1))
  name=$(basename "$stl" .stl)
  if prusa-slicer --export-gcode --bed-shape 0x0,215x0,215x215,0x215 --max-print-height 200 --layer-height 0.2 \
      --fill-density 20% --filament-density 1.24 --support-material -o "$work/$name.gcode" "$stl" >"$work/$name.log" 2>&1 \
      && [ -s "$work/$name.gcode" ]; then
    ok=$((ok + 1))
  fi
  e=$(grep -c "\[error\]" "$work/$name.log" || true); errors=$((errors + e))
  g=$(grep -m1 "^; filament used \[g\]" "$work/$name.gcode" 2>/dev/null | sed 's/.*= //')
  t=$(grep -m1 "^; estimated printing time (normal mode)" "$work/$name.gcode" 2>/dev/null | sed 's/.*= //')
  grams=$(python3 -c "print(${grams} + float('${g:-0}'))")
  seconds=$(python3 - "$seconds" "${t:-0s}" <<'PY'
import re, sys
total = float(sys.argv[1]); f = {'d': 86400, 'h': 3600, 'm': 60, 's': 1}
total += sum(int(n) * f[u] for n, u in re.findall(r'(\d+)([dhms])', sys.argv[2]))
print(total)
PY
)
done
support=$(python3 -c "import json; print(round(sum(p.get('pegs_support_area_mm2', 0) for p in json.load(open('$dir/pieces.json'))['pieces']) / 100, 1))")
printf '| %s | %d / %d | %d | %.1f | %.1f | %s |\n' "$(basename "$dir")" "$ok" "$total" "$errors" "$grams" "$(python3 -c "print($seconds / 3600)")" "$support"
