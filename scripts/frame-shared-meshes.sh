#!/usr/bin/env bash
# Runs `zomefab frame` then `zomefab validate` on every watertight model in ../shared/meshes and
# prints a Markdown table: parts, coverage before/after optimization, time. Extra arguments go
# to `zomefab frame` (e.g. --no-optimize, --weights 1,10,0.1,1, --seed 2).
# Usage: scripts/frame-shared-meshes.sh HEIGHT OUTDIR [frame options...]
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
height="${1:-400}"
out="${2:-$here/out/shared-$height}"
shift 2 || true
bin="$here/build/zomefab"
meshes="$here/../shared/meshes"
mkdir -p "$out"
printf '| model | triangles | balls | struts | N / N_target | p95 before → after (mm) | mean after (mm) | pegs before → after | proposals/s | time (s) | validate |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|\n'
for f in armadillo.obj bunny.obj fandisk.obj homer.obj horse.ply kitten.obj max-planck.obj nefertiti.obj spot.obj teapot_closed.stl; do
  name="${f%.*}"
  if ! "$bin" frame "$meshes/$f" --height "$height" -o "$out/$name" --force --quiet "$@" 2>"$out/$name.err"; then
    printf '| %s | refused: %s |||||||||| \n' "$f" "$(head -c 200 "$out/$name.err")"
    continue
  fi
  v=$("$bin" validate "$out/$name" --quiet >/dev/null 2>&1 && echo ok || echo FAILED)
  python3 - "$out/$name" "$f" "$v" <<'PY'
import json, sys
d, name, v = sys.argv[1:]
r = json.load(open(d + "/frame-report.json"))
rep = json.load(open(d + "/report.json"))
a, c = r["parts_after"], r["coverage"]
n = a["balls"] + a["struts"]
nt = r["energy"]["n_target"]
b4, af = c["before"], c["after"]
rate = r.get("annealing", {}).get("proposals_per_second")
print(f"| {name} | {rep['input']['mesh']['triangles']} | {a['balls']} | {a['struts']} | {n} / {nt:.0f} | "
      f"{b4['distance_to_nearest_ball_mm']['p95']:.1f} → {af['distance_to_nearest_ball_mm']['p95']:.1f} | "
      f"{af['distance_to_nearest_ball_mm']['mean']:.1f} | {100*b4['peg_fraction']:.0f}% → {100*af['peg_fraction']:.0f}% | "
      f"{'' if rate is None else f'{rate:,.0f}'} | {r['timing_s']['total']:.1f} | {v} |")
PY
done
