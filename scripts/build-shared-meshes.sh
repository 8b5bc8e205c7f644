#!/usr/bin/env bash
# `zomefab build` + `zomefab validate` on every watertight shared model; prints a Markdown table
# of the figures docs/results.md records (pieces, largest extent, volumes, support, Hausdorff,
# time per stage, peak memory). Hausdorff: the outer surface / input points in the kerf / thin
# features moved by --min-feature.
# Usage: scripts/build-shared-meshes.sh HEIGHT OUTDIR [printer] [extra build options]
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
height="${1:-400}"; out="${2:-/tmp/zomefab-build}"; printer="${3:-ultimaker3}"; shift 3 2>/dev/null || shift $#
meshes="$here/../shared/meshes"
bin="$here/build/zomefab"
mkdir -p "$out"
echo "| model | pieces | largest piece (mm) | shell / solid (cm³) | (pieces + kerf) / shell | support (cm²) | Hausdorff outer / kerf / thin (mm) | frame / partition / cut / orient (s) | total (s) | peak (MB) | validate |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for m in armadillo.obj bunny.obj fandisk.obj homer.obj horse.ply kitten.obj max-planck.obj nefertiti.obj spot.obj teapot_closed.stl; do
  dir="$out/${m%.*}"
  if ! "$bin" build "$meshes/$m" --height "$height" --printer "$printer" -o "$dir" --force -q "$@" 2>"$out/${m%.*}.err"; then
    echo "| $m | failed: $(head -c 200 "$out/${m%.*}.err" | tr '\n' ' ') |"; continue
  fi
  v=$("$bin" validate "$dir" -q >/dev/null 2>&1 && echo ok || echo FAILED)
  python3 - "$dir/report.json" "$m" "$v" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["build"]; t = r["timing_s"]; e = r["largest_piece_extent_mm"]; vol = r["volume_mm3"]
print(f"| {sys.argv[2]} | {r['pieces']} | {e[0]:.0f} × {e[1]:.0f} × {e[2]:.0f} | {vol['shell']/1000:.0f} / {vol['model']/1000:.0f} ({100*r['shell_fraction_of_model']:.1f} %) | "
      f"{100*r['pieces_and_kerf_fraction_of_shell']:.2f} % | {r['support_area_mm2']/100:.0f} | {r['outer_hausdorff_mm']:.2f} / {r['seam_hausdorff_mm']:.2f} / {r['thin_feature_hausdorff_mm']:.2f} | "
      f"{t['frame']:.1f} / {t['partition']:.1f} / {t['cut']:.1f} / {t['orientation']:.1f} | {t['total']:.1f} | {r['peak_memory_mb']['total']:.0f} | {sys.argv[3]} |")
PY
done
