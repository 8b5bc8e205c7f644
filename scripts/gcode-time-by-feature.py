#!/usr/bin/env python3
"""Where a print's time goes: PrusaSlicer G-code's moves summed by feature (the ;TYPE: comments),
as distance over feed rate (no accelerations, so the sum is below PrusaSlicer's own estimate,
which the first line also prints). Extruding moves count under their feature, the others as travel.

Usage: scripts/gcode-time-by-feature.py FILE.gcode"""
import collections
import math
import sys

seconds = collections.Counter()
pos, feed, feature, estimate = (0.0, 0.0, 0.0), 1000.0, "start", None
for line in open(sys.argv[1]):
    if line.startswith(";TYPE:"):
        feature = line[6:].strip()
    elif line.startswith("; estimated printing time (normal mode)"):
        estimate = line.split("=", 1)[1].strip()
    elif line.startswith("G1"):
        words = {w[0]: float(w[1:]) for w in line.split(";")[0].split()[1:]}
        feed = words.get("F", feed)
        new = (words.get("X", pos[0]), words.get("Y", pos[1]), words.get("Z", pos[2]))
        seconds[feature if words.get("E", 0) > 0 else "travel"] += math.dist(pos, new) / (feed / 60)
        pos = new
total = sum(seconds.values())
print(f"{sys.argv[1]}: PrusaSlicer's estimate {estimate}; moves at their feed rates {total / 3600:.2f} h")
for name, s in seconds.most_common():
    print(f"  {name:28s} {100 * s / total:5.1f} %  {s / 3600:6.2f} h")
