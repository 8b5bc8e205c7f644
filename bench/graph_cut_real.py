#!/usr/bin/python3
"""The partition's graph cut on the real problems: one dumped per model from a real build, timed
as the build runs it and against the lowest energy a longer search finds.

    bench/graph_cut_real.py [--models a.obj,b.obj] [--height 400] [--restarts 8] [--write docs/benchmarks.md]

For each model (default: the bust, max-planck at 340 mm, and every watertight shared model at
400 mm, as bench/macro_build.py), `zomefab build` runs with ZOMEFAB_DEBUG_GRAPH_CUT naming a file
and is stopped once the file is there (the frame and the first graph cut's problem are all it
needs). Then `zomefab_bench` runs BM_RealGraphCut (the build's call, three times), the same
without label costs (BM_RealGraphCutNoLabelCost) and BM_RealGraphCutLonger (to convergence, then restarts in shuffled label orders from the build's
start and from the cheapest labels) on every dump (bench/bench_graph_cut.cpp). With --write, the
table replaces the part of the file between `<!-- graph-cut-real:begin -->` and
`<!-- graph-cut-real:end -->`.
"""
import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import macro_build  # noqa: E402  (the model list, the paths, machine(), commit(), write_section())

ROOT = macro_build.ROOT


def dump(binary, model, height, path, timeout):
    """Runs the build until the dump appears; True if it did."""
    out = tempfile.mkdtemp(prefix="zomefab-gcdump-")
    env = dict(os.environ, ZOMEFAB_DEBUG_GRAPH_CUT=path)
    proc = subprocess.Popen([binary, "build", model, "--height", str(height), "-o", os.path.join(out, "build"), "--no-estimate", "-q"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    t0 = time.monotonic()
    while not os.path.exists(path) and proc.poll() is None and time.monotonic() - t0 < timeout:
        time.sleep(0.2)
    if proc.poll() is None:
        proc.kill()
    err = proc.communicate()[1]
    shutil.rmtree(out, ignore_errors=True)
    if not os.path.exists(path):
        print(f"graph_cut_real: {os.path.basename(model)}: no problem dumped ({err.strip().splitlines()[-1] if err.strip() else 'no message'})",
              file=sys.stderr)
        return False
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--models", help="comma-separated model files (default: the bust and all400 sets)")
    ap.add_argument("--height", type=float, default=400)
    ap.add_argument("--restarts", type=int, default=8, help="shuffled-order restarts from each of the two starts")
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "zomefab"))
    ap.add_argument("--bench", default=os.path.join(ROOT, "build", "bench", "zomefab_bench"))
    ap.add_argument("--dumps", help="folder for the dumps (default: a temporary one); dumps already there are used as they are")
    ap.add_argument("--write", help="Markdown file whose graph-cut-real section is replaced with the table")
    ap.add_argument("--timeout", type=float, default=600, help="seconds a build may take to reach its graph cut")
    a = ap.parse_args()
    runs = ([(m, a.height) for m in a.models.split(",")] if a.models else
            [("max-planck.obj", 340)] + [(m, 400) for m in macro_build.ALL400])
    dumps = a.dumps or tempfile.mkdtemp(prefix="zomefab-gcdumps-")
    os.makedirs(dumps, exist_ok=True)
    for model, height in runs:
        name = f"{os.path.splitext(model)[0]}-{height:g}"
        path = os.path.join(dumps, name + ".zflabel")
        if not os.path.exists(path):
            dump(a.binary, macro_build.model_path(model), height, path, a.timeout)
    env = dict(os.environ, ZOMEFAB_GRAPH_CUT_DUMPS=dumps, ZOMEFAB_GRAPH_CUT_RESTARTS=str(a.restarts))
    res = subprocess.run([a.bench, "--benchmark_filter=BM_RealGraphCut", "--benchmark_format=json"], capture_output=True, text=True, env=env)
    if res.returncode != 0:
        sys.exit(f"graph_cut_real: zomefab_bench failed: {res.stderr.strip()}")
    by = {}
    for b in json.loads(res.stdout)["benchmarks"]:
        kind, name = b["name"].split("/", 1)
        name = name.split("/iterations:")[0]
        by.setdefault(name, {})[kind] = b
    lines = ["| model | height (mm) | triangles | labels | edges | the build's cut (ms) | without label costs (ms) | cycles | converged | labels used | energy | longer search: runs | its time (s) | best energy | labels used | best run | build's gap |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for model, height in runs:
        name = f"{os.path.splitext(model)[0]}-{height:g}"
        if name not in by or "BM_RealGraphCut" not in by[name]:
            lines.append(f"| {model} | {height:g} | (no dump) |" + " |" * 14)
            continue
        c, l = by[name]["BM_RealGraphCut"], by[name].get("BM_RealGraphCutLonger", {})
        n = by[name].get("BM_RealGraphCutNoLabelCost", {})
        best_run = int(l.get("best_run", 0))
        which = "the build's order" if best_run == 0 else (f"shuffled {best_run}, the build's start" if best_run <= a.restarts
                                                           else f"shuffled {best_run - a.restarts}, cheapest start")
        lines.append(f"| {model} | {height:g} | {c['nodes']:,.0f} | {c['labels']:.0f} | {c['edges']:,.0f} | {c['real_time']:,.0f} | {n.get('real_time', 0):,.0f} | {c['cycles']:.0f} | "
                     f"{'yes' if c['converged'] else 'no'} | {c['labels_used']:.0f} | {c['E']:,.1f} | {l.get('runs', 0):.0f} | {l.get('real_time', 0):,.1f} | "
                     f"{l.get('E_best', 0):,.1f} | {l.get('labels_used_best', 0):.0f} | {which} | {100 * l.get('gap', 0):+.3f} % |")
    text = (f"Measured {time.strftime('%Y-%m-%d')} on {macro_build.machine()}, Debian {platform.freedesktop_os_release().get('VERSION_ID', '?')}, "
            f"at commit {macro_build.commit()}: `bench/graph_cut_real.py --restarts {a.restarts}"
            f"{(' --models ' + a.models + ' --height %g' % a.height) if a.models else ''}`. The build's cut: its mean over three "
            f"runs; energy: the partition's Eq. 7 with seams and label costs; gap: the build's energy over the best one found, less 1.\n\n"
            + "\n".join(lines) + "\n")
    print(text)
    if a.write:
        macro_build.write_section(a.write, "graph-cut-real", "The graph cut on the real partition problems (bench/graph_cut_real.py)", text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
