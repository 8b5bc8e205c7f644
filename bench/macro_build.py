#!/usr/bin/python3
"""The macro benchmark: whole `zomefab build` runs (intake to validated pieces with pegs, without
the slicer) on a fixed set of models and sizes, with each stage's time and the peak memory.

    bench/macro_build.py [--set NAME ...] [--write docs/benchmarks.md] [--binary build/zomefab]

Sets: `bust` (max-planck at 340 mm), `scale` (the bundled spot and max-planck at 300, 600, 1000
and 2000 mm, with the cube a user would pick at that size), `all400` (every watertight shared
model at 400 mm). Each run builds into a fresh temporary folder that is removed afterwards.
Times come from the folder's report.json (`build.timing_s`, the frame's `timing_s`); the wall
time and the peak resident memory are the process's own (wait4). "validate+rest" is the wall time
not in the build's stages or the fabrication stage: reading the model for the memory check,
staging the folder and `zomefab validate` on it.

With --write, the table replaces the part of the file between the markers
`<!-- macro-build:SETS:begin -->` and `<!-- macro-build:SETS:end -->` (SETS: the sets joined by +), headed by the machine and the commit.
Runs one build at a time: the machines have 2 cores, and a second build would halve both.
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
ROOT = os.path.dirname(HERE)
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "meshes")

# The watertight shared models (docs/results.md builds them all at 400 mm).
ALL400 = ["spot.obj", "nefertiti.obj", "homer.obj", "horse.ply", "kitten.obj", "fandisk.obj", "cow.obj",
          "cheburashka.obj", "teapot_closed.stl", "bunny.obj", "rocker-arm.obj", "max-planck.obj", "armadillo.obj"]
# The cube a user picks by size: B0 cubes (about 0.1 m) up to 600 mm, B1 at 1 m, B2 at 2 m.
SCALE = [(300, "B0"), (600, "B0"), (1000, "B1"), (2000, "B2")]
# Targets of issue 12 (2 cores): (seconds, MB), None where the issue sets none.
TARGETS = {"bust": (20, None), "all400": (30, None), 1000: (300, 4096), 2000: (None, 12288)}


def model_path(name):
    if name == "spot.obj":
        return os.path.join(ROOT, "data", "spot.obj")  # the bundled model
    return os.path.join(SHARED, name)


def runs_of(sets, sizes=None):
    runs = []
    for s in sets:
        if s == "bust":
            runs.append(("bust", "max-planck.obj", 340, "B0"))
        elif s == "scale":
            for name in ["spot.obj", "max-planck.obj"]:
                for size, cube in SCALE:
                    if sizes is None or size in sizes:
                        runs.append(("scale", name, size, cube))
        elif s == "all400":
            for name in ALL400:
                runs.append(("all400", name, 400, "B0"))
        else:
            sys.exit(f"macro_build: unknown set {s!r} (bust, scale, all400)")
    return runs


def run_one(binary, model, size, cube, extra, timeout):
    out = tempfile.mkdtemp(prefix="zomefab-macro-")
    folder = os.path.join(out, "build")
    cmd = [binary, "build", model, "--height", str(size), "--cube", cube, "-o", folder, "--no-estimate", "-q"] + extra
    t0 = time.monotonic()
    # A build that fails its own validation writes nothing; its staged folder is copied here
    # (ZOMEFAB_DEBUG_FAILED_FOLDER), so its row still has the stages' times.
    failed = os.path.join(out, "failed")
    env = dict(os.environ, ZOMEFAB_DEBUG_FAILED_FOLDER=failed)
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    try:
        _, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        err += f"\nstopped after {timeout:g} s (--timeout)"
    wall = time.monotonic() - t0
    row = {"exit": proc.returncode, "wall_s": wall, "error": err.strip().splitlines()[-1] if err.strip() else ""}
    rep = os.path.join(folder, "report.json")
    if not os.path.exists(rep) and os.path.exists(os.path.join(failed, "report.json")):
        rep = os.path.join(failed, "report.json")
    if os.path.exists(rep):
        with open(rep) as f:
            r = json.load(f)
        b = r["build"]
        t = b["timing_s"]
        row.update({
            "pieces": b["pieces"], "balls": r["frame"]["balls"], "voxel_mm": b["voxel_mm"],
            "frame_s": t["frame"], "partition_s": t["partition"], "cut_s": t["cut"],
            "connect_s": t["pegs"] + t["fuse"] + t["order"], "orientation_s": t["orientation"], "write_s": t["write"],
            "build_s": t["total"], "fab_s": r["fabrication"]["timing_s"]["total"],
            "cut_parts_s": b["cut_timing_s"], "frame_parts_s": r["timing_s"],
            # Kept in --json only: every stage apart, the peak after each of the first stages,
            # and the joinings (their cuts, the labels they took from the cut before).
            "build_parts_s": t, "peak_parts_mb": b.get("peak_memory_mb", {}),
            "joining_rounds": b.get("connectors", {}).get("joining_rounds", []),
        })
        row["rest_s"] = wall - row["build_s"] - row["fab_s"]
    shutil.rmtree(out, ignore_errors=True)
    return row


def timed(binary, model, size, cube, extra, timeout):
    """run_one with the build's peak resident memory (ru_maxrss, kB on Linux)."""
    # A forked helper runs the build as its only child, so RUSAGE_CHILDREN is that build's alone.
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(r)
        row = run_one(binary, model, size, cube, extra, timeout)
        import resource
        row["peak_mb"] = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
        os.write(w, json.dumps(row).encode())
        os._exit(0)
    os.close(w)
    data = b""
    while True:
        chunk = os.read(r, 65536)
        if not chunk:
            break
        data += chunk
    os.waitpid(pid, 0)
    return json.loads(data)


def machine():
    cpu = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return f"{os.cpu_count()} × {cpu}, {mem:.0f} GiB"


def commit():
    rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"], capture_output=True, text=True).stdout.strip()
    return rev + (" with uncommitted changes" if dirty else "")


def verdict(row, group, size):
    goal = TARGETS.get(group) or TARGETS.get(size)
    if row["exit"] != 0:
        return f"exit {row['exit']}" + (f": {row['error'][:160]}" if "build_s" in row else "")
    if not goal:
        return ""
    secs, mb = goal
    parts = []
    if secs is not None:
        parts.append(f"{'met' if row['wall_s'] <= secs else 'missed'} ≤ {secs} s" + ("" if row["wall_s"] <= secs else f" (×{row['wall_s'] / secs:.1f})"))
    if mb is not None:
        parts.append(f"{'met' if row['peak_mb'] <= mb else 'missed'} ≤ {mb / 1024:.0f} GB")
    return ", ".join(parts)


def table(rows):
    # "engraving+recuts": the build's time outside its stage columns: the engraving of the pieces'
    # numbers, the cuts of the joinings of interlocked pieces and of a second cut (their plans are
    # in pegs+order), and the few steps between stages.
    head = ("| model | height (mm) | cube | balls | pieces | voxel (mm) | frame | partition | cut | pegs+order | engraving+recuts | orientation | write | "
            "plates+report | validate+rest | wall (s) | peak (MB) | target |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for group, name, size, cube, row in rows:
        if "build_s" not in row:
            lines.append(f"| {name} | {size} | {cube} | | | | | | | | | | | | | {row['wall_s']:.1f} | {row['peak_mb']:.0f} | "
                         f"{verdict(row, group, size)}: {row['error'][:120]} |")
            continue
        recuts = row["build_s"] - sum(row[k] for k in ("frame_s", "partition_s", "cut_s", "connect_s", "orientation_s", "write_s"))
        lines.append(f"| {name} | {size} | {cube} | {row['balls']} | {row['pieces']} | {row['voxel_mm']:.2f} | {row['frame_s']:.1f} | "
                     f"{row['partition_s']:.1f} | {row['cut_s']:.1f} | {row['connect_s']:.1f} | {recuts:.1f} | {row['orientation_s']:.1f} | {row['write_s']:.1f} | "
                     f"{row['fab_s']:.1f} | {row['rest_s']:.1f} | {row['wall_s']:.1f} | {row['peak_mb']:.0f} | {verdict(row, group, size)} |")
    return "\n".join(lines)


def write_section(path, key, heading, text):
    """Replaces the part of the Markdown file `path` between `<!-- KEY:begin -->` and
    `<!-- KEY:end -->` with `text`, or appends it under `heading` when the markers are not there
    (a file not there yet is started)."""
    doc = ""
    if os.path.exists(path):
        with open(path) as f:
            doc = f.read()
    begin, end = f"<!-- {key}:begin -->", f"<!-- {key}:end -->"
    if begin in doc and end in doc:
        doc = doc[: doc.index(begin) + len(begin)] + "\n" + text + doc[doc.index(end):]
    else:
        doc += f"\n## {heading}\n\n{begin}\n{text}{end}\n"
    with open(path, "w") as f:
        f.write(doc)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--set", action="append", dest="sets", help="bust, scale, all400 (repeatable; default: bust and scale)")
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "zomefab"))
    ap.add_argument("--write", help="Markdown file whose macro-build section is replaced with the table")
    ap.add_argument("--json", help="also write every run's figures (with the cut's and frame's parts) here")
    ap.add_argument("--timeout", type=float, default=3600, help="seconds a build may take before it is stopped")
    ap.add_argument("--sizes", help="the scale set's heights to run, e.g. 300,600,1000 (default: all four)")
    ap.add_argument("--from-json", help="no builds: the table of the runs saved with --json (their --set as given here)")
    ap.add_argument("extra", nargs="*", help="further options for every build (after --)")
    a = ap.parse_args()
    rows = []
    started = time.strftime("%Y-%m-%d")
    sizes = [int(x) for x in a.sizes.split(",")] if a.sizes else None
    if a.from_json:
        try:
            with open(a.from_json) as f:
                saved = json.load(f)
            if not isinstance(saved, list) or not saved:
                raise ValueError("no runs in it")
            rows = [(r.pop("set"), r.pop("model"), r.pop("height_mm"), r.pop("cube"), r) for r in saved]
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as e:
            sys.exit(f"macro_build: {a.from_json} is not a run saved with --json: {e}")
    for group, name, size, cube in ([] if a.from_json else runs_of(a.sets or ["bust", "scale"], sizes)):
        row = timed(a.binary, model_path(name), size, cube, a.extra, a.timeout)
        rows.append((group, name, size, cube, row))
        print(f"{name} {size} mm {cube}: exit {row['exit']}, {row['wall_s']:.1f} s, {row['peak_mb']:.0f} MB"
              + (f", cut {row['cut_s']:.1f} s" if "cut_s" in row else f": {row['error']}"), file=sys.stderr, flush=True)
    text = (f"Measured {started} on {machine()}, Debian {platform.freedesktop_os_release().get('VERSION_ID', '?')}, at commit "
            f"{commit()}, one build at a time: `bench/macro_build.py {' '.join('--set ' + s for s in (a.sets or ['bust', 'scale']))}"
            f"{(' --sizes ' + a.sizes) if a.sizes else ''} --timeout {a.timeout:g}`"
            f"{(' -- ' + ' '.join(a.extra)) if a.extra else ''}. Each build is `zomefab build MODEL --height H --cube C -o DIR "
            f"--no-estimate -q`; stage times in seconds from report.json.\n\n" + table(rows) + "\n")
    print(text)
    if a.json:
        with open(a.json, "w") as f:
            json.dump([{"set": g, "model": n, "height_mm": s, "cube": c, **r} for g, n, s, c, r in rows], f, indent=1)
    if a.write:
        sets = "+".join(a.sets or ["bust", "scale"])
        write_section(a.write, f"macro-build:{sets}", f"Whole builds (bench/macro_build.py, {sets})", text)
    return 0 if all(r["exit"] == 0 for *_, r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
