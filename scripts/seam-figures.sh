#!/usr/bin/env bash
# Seams before (the model's own triangles, no smoothing) and after (defaults: edges over 5 mm
# bisected, teeth removed, seam vertices smoothed): `zomefab build` + `zomefab validate` per
# model; prints a Markdown table of seam tortuosity (median / max / length-weighted mean),
# pieces, seam length, partition and cut time, the partition surface's triangles and validation.
# Usage: scripts/seam-figures.sh HEIGHT OUTDIR MODEL... (file names in ../shared/meshes or paths)
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
height="${1:-400}"; out="${2:-/tmp/zomefab-seams}"; shift 2
bin="$here/build/zomefab"
mkdir -p "$out"
echo "| model | seams | tortuosity median / max / mean | pieces | seam length (m) | triangles | partition / cut (s) | peak (MB) | outer Hausdorff (mm) | validate |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for m in "$@"; do
  src="$m"; [ -f "$src" ] || src="$here/../shared/meshes/$m"
  name="$(basename "${m%.*}")"
  for mode in before after; do
    dir="$out/$name-$mode"
    opts=(); [ "$mode" = before ] && opts=(--seam-edge 0 --seam-smoothing 0)
    if ! "$bin" build "$src" --height "$height" --printer ultimaker3 -o "$dir" --force -q "${opts[@]}" 2>"$dir.err"; then
      echo "| $name $mode | failed: $(head -c 200 "$dir.err" | tr '\n' ' ') |"; continue
    fi
    v=$("$bin" validate "$dir" -q >/dev/null 2>&1 && echo ok || echo FAILED)
    python3 - "$dir/report.json" "$name $mode" "$v" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["build"]; t = r["timing_s"]; s = r["seam_tortuosity"]; f = r["seam_surface"]
print(f"| {sys.argv[2]} | {s['seams']} | {s['median']:.3f} / {s['max']:.3f} / {s['length_weighted_mean']:.3f} | {r['pieces']} | "
      f"{r['seam_length_mm']/1000:.2f} | {f['triangles']} | {t['partition']:.1f} / {t['cut']:.1f} | {r['peak_memory_mb']['total']:.0f} | "
      f"{r['outer_hausdorff_mm']:.2f} | {sys.argv[3]} |")
PY
  done
done
