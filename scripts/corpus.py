#!/usr/bin/env python3
"""The robustness corpus (issue 10): `zomefab build` then `zomefab validate` on every shared model
(watertight and broken) at several heights on several printers; prints the Markdown table that
docs/results.md keeps ("Robustness corpus") and writes it, with one JSON line per run, to OUT.

Usage: scripts/corpus.py OUT [--heights 300,400,600] [--printers ultimaker3,prusa-mk4]
                             [--models a.obj,b.ply] [--generated] [--jobs 1] [--bin build/zomefab]
                             [--keep] [build options...]

--generated runs the models bench/corpus_shapes.cpp makes (a squirrel with its arms and tail 2 mm
off the body, a genus-2 pretzel on a base, a fish with thin fins, a hare with long ears, an
L-bracket and a hollow housing: the cases the shared set lacks; and a cube, a cylinder, a UV sphere and
a torus of few long triangles, as CAD programs export primitives; and eight creatures drawn
from seeds 1-8, a body, head and limbs at random, which nobody chose; and models of separate
parts: two creatures side by side, a creature standing on a separate plinth) instead of the shared ones:
`build/bench/zomefab_shapes OUT/shapes` writes them first (--shapes-bin to use another).
Models are looked up in ../shared/meshes unless the name holds a "/"; records name the file.

A run is "ok" when build and validate both exit 0; otherwise the exit code and the first line of
the message are recorded (exit 2 = refused as bad input, with its reason; 3 = internal: a bug).
Each record names the checkout's commit (`git describe --always --dirty`): build the binary
from it. Build folders are
deleted after validation (a 600 mm build holds ~100 MB) but for report.json, kept as
OUT/NAME.report.json; --keep keeps them whole. Runs already in OUT/runs.jsonl with the same model, height, printer and options are not redone
(delete the file to start again).

`scripts/corpus.py --update-docs` rewrites the two tables in docs/results.md from the records kept
in docs/corpus/runs.jsonl (shared models) and docs/corpus/generated.jsonl (generated ones)."""
import argparse
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESHES = os.path.join(HERE, "..", "shared", "meshes")
WATERTIGHT = ["armadillo.obj", "bunny.obj", "cheburashka.obj", "fandisk.obj", "homer.obj", "horse.ply", "kitten.obj",
              "max-planck.obj", "nefertiti.obj", "rocker-arm.obj", "spot.obj", "teapot_closed.stl"]
BROKEN = ["beast.obj", "cow.obj", "ogre.obj", "stanford-bunny_original.obj", "suzanne.obj", "teapot_newell.obj"]


def checkout_commit():
    try:
        return subprocess.run(["git", "-C", HERE, "describe", "--always", "--dirty"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


COMMIT = checkout_commit()


GENERATED = ["squirrel.obj", "pretzel.obj", "fish.obj", "hare.obj", "bracket.obj", "housing.obj", "cube.obj", "cylinder.obj", "sphere.obj",
             "ring.obj", "creature1.obj", "creature2.obj", "creature3.obj", "creature4.obj", "creature5.obj", "creature6.obj", "creature7.obj",
             "creature8.obj", "pair.obj", "plinth.obj"]


def run_one(binary, path, height, printer, extra, out, keep):
    model = os.path.basename(path)
    name = f"{os.path.splitext(model)[0]}-{height}-{printer}"
    folder = os.path.join(out, name)
    cmd = [binary, "build", path if os.sep in path else os.path.join(MESHES, path), "--height", str(height), "--printer", printer, "-o", folder,
           "--force", "-q"] + extra
    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    stdout, stderr = p.communicate()
    seconds = time.time() - t0
    rec = {"model": model, "height": height, "printer": printer, "options": extra, "build_exit": p.returncode,
           "seconds": round(seconds, 1), "commit": COMMIT}
    if p.returncode != 0:
        lines = [l for l in stderr.splitlines() if l.strip()]
        rec["message"] = lines[-1] if lines else ""
        return rec
    v = subprocess.run([binary, "validate", folder, "-q"], capture_output=True, text=True)
    rec["validate_exit"] = v.returncode
    if v.returncode != 0:
        rec["message"] = (v.stderr.strip().splitlines() or [""])[0]
    try:
        rep = json.load(open(os.path.join(folder, "report.json")))
        b = rep["build"]
        c = b["connectors"]
        if "pieces_in_blocking_cycles" in c:  # since the steps after the order (assembly.json unplaced_steps)
            rec["in_cycles"] = c["pieces_in_blocking_cycles"]
        rec.update({"pieces": b["pieces"], "in_order": c["pieces_in_order"], "peak_mb": round(b["peak_memory_mb"]["total"]),
                    "total_s": round(b["timing_s"]["total"], 1), "outer_hausdorff_mm": round(b["outer_hausdorff_mm"], 2),
                    "self_intersecting_pairs": b.get("self_intersecting_pairs", 0)})
        r = rep["input"].get("repair", {})
        if r.get("changed"):
            rec["repair"] = "; ".join(r.get("steps", []))
            rec["repair_max_mm"] = round(r.get("max_deviation_mm", 0), 2)
    except (OSError, KeyError, ValueError) as e:
        rec["message"] = f"no report: {e}"
    if not keep and os.path.isdir(folder):
        if os.path.exists(os.path.join(folder, "report.json")):
            shutil.copyfile(os.path.join(folder, "report.json"), folder + ".report.json")
        shutil.rmtree(folder)
    return rec


def status(r):
    if r["build_exit"] != 0:
        m = r.get("message", "").replace("zomefab: ", "").strip()
        if m.startswith("model too small") and "; " in m:
            m = "model too small: " + m.rsplit("; ", 1)[1]  # the height it needs
        return f"exit {r['build_exit']}: {m[:200]}"
    if r.get("validate_exit", 0) != 0:
        return f"validate exit {r['validate_exit']}: {r.get('message', '')[:160]}"
    return "ok"


def in_order(r):
    """'in order / pieces', and, where the record has it, how many of the rest block each other in
    cycles (every other piece left over still has a checked step after the order)."""
    text = f"{r.get('in_order', '-')} / {r.get('pieces')}"
    if "in_cycles" in r and r.get("in_order") != r.get("pieces"):
        text += f" ({r['in_cycles']} in cycles)"
    return text


def table(records):
    lines = ["| model | height (mm) | printer | result | pieces | in order | outer Hausdorff (mm) | repair (max deviation) | total (s) | peak (MB) | commit |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(records, key=lambda r: (r["model"], r["printer"], r["height"])):
        ok = status(r) == "ok"
        rep = f"{r['repair']} ({r['repair_max_mm']} mm)" if r.get("repair") else "-"
        lines.append(f"| {r['model']} | {r['height']} | {r['printer']} | {status(r)} | {r.get('pieces', '-') if ok else '-'} | "
                     f"{in_order(r) if ok else '-'} | {r.get('outer_hausdorff_mm', '-') if ok else '-'} | "
                     f"{rep} | {r.get('total_s', r['seconds'])} | {r.get('peak_mb', '-')} | {r.get('commit', '-')} |")
    return "\n".join(lines)


DOCS = os.path.join(HERE, "docs")
# The records kept in the repo and the section of docs/results.md whose table each one fills.
KEPT = [(os.path.join(DOCS, "corpus", "runs.jsonl"), "## Robustness corpus (issue 10)"),
        (os.path.join(DOCS, "corpus", "generated.jsonl"), "## Generated models (issue 10)")]
TABLE_HEAD = "| model | height (mm) | printer | result |"


def update_docs(results=os.path.join(DOCS, "results.md")):
    """Rewrites the corpus tables of docs/results.md from docs/corpus/*.jsonl: in each section,
    the table that starts with TABLE_HEAD (the rest of the section is prose, kept as it is)."""
    text = open(results).read()
    for log, anchor in KEPT:
        records = [json.loads(l) for l in open(log) if l.strip()]
        at = text.index(anchor)
        start = text.index(TABLE_HEAD, at)
        end = start
        while end < len(text) and text.startswith("|", end):
            end = text.find("\n", end) + 1 or len(text)
        text = text[:start] + table(records) + "\n" + text[end:]
    open(results, "w").write(text)


def main():
    if sys.argv[1:] == ["--update-docs"]:
        update_docs()
        return
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--heights", default="300,400,600")
    ap.add_argument("--printers", default="ultimaker3,prusa-mk4")
    ap.add_argument("--models", default=None, help="comma-separated; with --generated, a choice among the generated ones")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--bin", default=os.path.join(HERE, "build", "zomefab"))
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--generated", action="store_true")
    ap.add_argument("--shapes-bin", default=os.path.join(HERE, "build", "bench", "zomefab_shapes"))
    args, extra = ap.parse_known_args()
    os.makedirs(args.out, exist_ok=True)
    if args.generated:
        shapes = os.path.join(args.out, "shapes")
        subprocess.run([args.shapes_bin, shapes], check=True)
        chosen = args.models.split(",") if args.models else GENERATED
        args.models = ",".join(os.path.join(shapes, m) for m in GENERATED if m in chosen)
    elif not args.models:
        args.models = ",".join(WATERTIGHT + BROKEN)
    log = os.path.join(args.out, "runs.jsonl")
    done = []
    if os.path.exists(log):
        done = [json.loads(l) for l in open(log) if l.strip()]
    key = lambda m, h, p: (os.path.basename(m), int(h), p, tuple(extra))
    have = {key(r["model"], r["height"], r["printer"]) for r in done if tuple(r.get("options", [])) == tuple(extra)}
    todo = [(m, int(h), p) for p in args.printers.split(",") for h in args.heights.split(",") for m in args.models.split(",")
            if key(m, h, p) not in have]
    records = [r for r in done if tuple(r.get("options", [])) == tuple(extra)]
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = {pool.submit(run_one, args.bin, m, h, p, extra, args.out, args.keep): (m, h, p) for m, h, p in todo}
        for f in concurrent.futures.as_completed(futures):
            r = f.result()
            records.append(r)
            with open(log, "a") as out:
                out.write(json.dumps(r) + "\n")
            print(f"{r['model']} {r['height']} {r['printer']}: {status(r)} ({r['seconds']} s)", file=sys.stderr, flush=True)
    text = table(records)
    open(os.path.join(args.out, "table.md"), "w").write(text + "\n")
    print(text)
    bad = [r for r in records if r["build_exit"] == 3 or r.get("validate_exit", 0) != 0 or r["build_exit"] not in (0, 2)]
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
