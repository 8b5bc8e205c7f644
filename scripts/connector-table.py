#!/usr/bin/env python3
"""The connector figures of build folders (report.json), as a Markdown table: the table issue 9
and docs/results.md keep. Usage: scripts/connector-table.py BUILD_DIR..."""
import json
import os
import sys

print("| model | pieces | pegs | per piece min / median / max | one peg | no peg (glued) | longest peg (mm) "
      "| in order | pegs dropped for the order | subassemblies (pieces) | interlocked pairs | blocking pairs | direction changes (tried) | seam tortuosity median / max | pegs / fuse / order (s) | total (s) | peak (MB) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for d in sys.argv[1:]:
    name = os.path.basename(os.path.normpath(d))
    try:
        r = json.load(open(os.path.join(d, "report.json")))["build"]
    except (OSError, KeyError, ValueError) as e:
        print(f"| {name} | no report: {e} |")
        continue
    c, t = r["connectors"], r["timing_s"]
    print(f"| {name} | {r['pieces']} | {c['pegs']} | {c['pegs_per_piece_min']} / {c['pegs_per_piece_median']} / {c['pegs_per_piece_max']} "
          f"| {c['pieces_with_one_peg']} | {c['pieces_without_pegs']} ({c.get('glued_pieces_in_order', 0)} in order) | {c['longest_peg_mm']:.1f} "
          f"| {c['pieces_in_order']} / {r['pieces']} | {c.get('pegs_dropped_for_the_order', 0)} | {c.get('subassemblies', 0)} ({c.get('pieces_in_subassemblies', 0)}) "
          f"| {len(c.get('interlocked', []))} | {c['blocking_pairs']} | {c['direction_changes']} ({c.get('direction_trials', '-')}) "
          f"| {r['seam_tortuosity']['median']:.3f} / {r['seam_tortuosity']['max']:.3f} | {t['pegs']:.1f} / {t['fuse']:.1f} / {t['order']:.1f} | {t['total']:.0f} | {r['peak_memory_mb']['total']:.0f} |")
