#!/usr/bin/env bash
# Runs `zomefab frame` then `zomefab validate` on every watertight model in ../shared/meshes at
# one height and prints a table (balls, struts, parts, time). Used for the figures in docs/.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
height="${1:-400}"
out="${2:-$here/out/shared-$height}"
bin="$here/build/zomefab"
meshes="$here/../shared/meshes"
mkdir -p "$out"
printf '| model | triangles | balls | struts | parts | frame time (s) | validate |\n|---|---|---|---|---|---|---|\n'
for f in armadillo.obj bunny.obj fandisk.obj homer.obj horse.ply kitten.obj max-planck.obj nefertiti.obj spot.obj teapot_closed.stl; do
  name="${f%.*}"
  if ! "$bin" frame "$meshes/$f" --height "$height" -o "$out/$name" --force --quiet 2>"$out/$name.err"; then
    printf '| %s | | | | refused: %s | | |\n' "$f" "$(head -c 200 "$out/$name.err")"
    continue
  fi
  v=$("$bin" validate "$out/$name" --quiet >/dev/null 2>&1 && echo ok || echo FAILED)
  python3 - "$out/$name/report.json" "$f" "$v" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
fr = r["frame"]
parts = " ".join(f"{n}×{k}" for k, n in fr["parts"].items())
print(f"| {sys.argv[2]} | {r['input']['mesh']['triangles']} | {fr['balls']} | {fr['struts']} | {parts} | {r['timing_s']['total']:.2f} | {sys.argv[3]} |")
PY
done
