#!/usr/bin/python3
"""The frame optimizer's quality per second: `zomefab frame` with schedules of different lengths
(--cooling-every; the temperatures and everything else at their defaults), the energy and the p95
surface-to-ball distance each reaches, and the seconds its annealing took.

    bench/anneal_curve.py [--models spot.obj,nefertiti.obj,...] [--height 400] [--seeds 1,2,3] [--write FILE]

One run at a time (2 cores). The default schedule is --cooling-every 1000; the table says what
shorter and longer ones give, so the default is chosen from the curve. With --write, the table
replaces the part of FILE between `<!-- anneal-curve:begin -->` and `<!-- anneal-curve:end -->`.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import macro_build  # noqa: E402  (the model paths, machine and commit)

# 68,800 proposals per 100: about 0.25, 0.75, 2.5, 7.5 and 25 s at ~280,000 proposals/s.
SCHEDULES = [100, 300, 1000, 3000, 10000]


def run(binary, model, height, every, seed):
    out = tempfile.mkdtemp(prefix="zomefab-anneal-")
    cmd = [binary, "frame", model, "--height", str(height), "--cooling-every", str(every), "--seed", str(seed), "-o",
           os.path.join(out, "f"), "-q"]
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    row = {"exit": p.returncode}
    try:
        with open(os.path.join(out, "f", "frame-report.json")) as f:
            r = json.load(f)
        row.update({"seconds": r["annealing"]["seconds"], "proposals": r["annealing"]["proposals"],
                    "energy": r["energy"]["after"]["total"], "p95": r["coverage"]["after"]["distance_to_nearest_ball_mm"]["p95"]})
    except (OSError, KeyError, ValueError):
        row["error"] = p.stderr.strip()[-200:]
    shutil.rmtree(out, ignore_errors=True)
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--models", default="spot.obj,nefertiti.obj,max-planck.obj,armadillo.obj")
    ap.add_argument("--height", type=float, default=400)
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--binary", default=os.path.join(macro_build.ROOT, "build", "zomefab"))
    ap.add_argument("--write")
    a = ap.parse_args()
    seeds = [int(s) for s in a.seeds.split(",")]
    lines = ["| model | --cooling-every | proposals | annealing (s, median) | energy (median) | p95 to a ball (mm, median) | energy / default's |",
             "|---|---|---|---|---|---|---|"]
    for name in a.models.split(","):
        rows = {}
        for every in SCHEDULES:
            rs = [run(a.binary, macro_build.model_path(name), a.height, every, s) for s in seeds]
            ok = [r for r in rs if "energy" in r]
            rows[every] = ok
            print(f"{name} every {every}: " + ", ".join(f"{r['seconds']:.2f} s E {r['energy']:.2f} p95 {r['p95']:.1f}" for r in ok),
                  file=sys.stderr, flush=True)
        base = statistics.median(r["energy"] for r in rows[1000]) if rows.get(1000) else None
        for every in SCHEDULES:
            ok = rows[every]
            if not ok:
                lines.append(f"| {name} | {every} | | | failed | | |")
                continue
            e = statistics.median(r["energy"] for r in ok)
            lines.append(f"| {name} | {every} | {ok[0]['proposals']:,} | {statistics.median(r['seconds'] for r in ok):.2f} | {e:.2f} | "
                         f"{statistics.median(r['p95'] for r in ok):.1f} | {e / base:.2f} |" if base else "")
    text = (f"Measured {time.strftime('%Y-%m-%d')} on {macro_build.machine()} at commit {macro_build.commit()}: `bench/anneal_curve.py "
            f"--models {a.models} --height {a.height:g} --seeds {a.seeds}`; `zomefab frame MODEL --height H --cooling-every N --seed S`, "
            f"medians over the seeds.\n\n" + "\n".join(lines) + "\n")
    print(text)
    if a.write:
        macro_build.write_section(a.write, "anneal-curve", "The optimizer's quality per second (bench/anneal_curve.py)", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
