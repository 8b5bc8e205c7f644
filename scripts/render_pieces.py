#!/usr/bin/python3
"""Render the assembled pieces of a `zomefab build` folder, one colour per piece, to a PNG.

A small software renderer (point splatting with a z-buffer, Lambert shading): no GPU, no
browser. Needs Debian's python3-numpy and python3-pil (`apt-get install python3-numpy
python3-pil`; run it with /usr/bin/python3 when another Python comes first on PATH).

  render_pieces.py DIR OUT.png [--size 560] [--yaw 35] [--pitch 15] [--up y] [--pieces piece_10,piece_11]

Reads DIR/assembled.3mf (the pieces in model millimetres). Deterministic.
"""
import argparse
import math
import re
import sys
import zipfile

try:
    import numpy as np
    from PIL import Image
except ImportError:
    sys.exit("render_pieces.py needs python3-numpy and python3-pil (apt-get install python3-numpy python3-pil)")


def read_3mf(path):
    with zipfile.ZipFile(path) as z:
        name = next(n for n in z.namelist() if n.endswith(".model"))
        text = z.read(name).decode()
    pieces = []
    for obj in re.finditer(r"<object ([^>]*)>(.*?)</object>", text, re.S):
        name = re.search(r'name="([^"]*)"', obj.group(1))
        body = obj.group(2)
        v = np.array(re.findall(r'<vertex x="([^"]+)" y="([^"]+)" z="([^"]+)"', body), dtype=float)
        t = np.array(re.findall(r'<triangle v1="(\d+)" v2="(\d+)" v3="(\d+)"', body), dtype=np.int64)
        if len(v) and len(t):
            pieces.append((name.group(1) if name else "", v, t))
    return pieces


def palette(n):
    # Well separated hues, alternating lightness so that neighbours differ.
    out = []
    for i in range(n):
        h = (i * 0.618033988749895) % 1.0
        l = 0.58 if i % 2 else 0.72
        s = 0.70
        c = (1 - abs(2 * l - 1)) * s
        x = c * (1 - abs((h * 6) % 2 - 1))
        m = l - c / 2
        k = int(h * 6)
        r, g, b = [(c, x, 0), (x, c, 0), (0, c, x), (0, x, c), (x, 0, c), (c, 0, x)][k % 6]
        out.append((r + m, g + m, b + m))
    return np.array(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("out")
    ap.add_argument("--size", type=int, default=560)
    ap.add_argument("--yaw", type=float, default=35.0)
    ap.add_argument("--pitch", type=float, default=15.0)
    ap.add_argument("--up", default="y", choices="xyz")
    ap.add_argument("--pieces", default="", help="only these pieces (names, comma separated)")
    a = ap.parse_args()

    pieces = read_3mf(f"{a.dir}/assembled.3mf")
    colours = palette(len(pieces))
    if a.pieces:
        wanted = set(a.pieces.split(","))
        kept = [(p, c) for p, c in zip(pieces, colours) if p[0] in wanted]
        if not kept:
            sys.exit(f"render_pieces.py: none of {a.pieces} in {a.dir}/assembled.3mf")
        pieces, colours = [p for p, _ in kept], np.array([c for _, c in kept])
    pieces = [(v, t) for _, v, t in pieces]
    # View: the model's up axis on screen up, turned by yaw about it and tilted by pitch.
    up = {"x": 0, "y": 1, "z": 2}[a.up]
    # (screen x, screen up, depth) before turning: an even permutation, so that the view is not
    # mirrored and the faces kept below are those facing the viewer (an odd one, as this script
    # had until 2026-12-21, drew every piece inside out: the inner faces, seen through the outer).
    perm = [(up + 2) % 3, up, (up + 1) % 3]
    yaw, pitch = math.radians(a.yaw), math.radians(a.pitch)
    ry = np.array([[math.cos(yaw), 0, math.sin(yaw)], [0, 1, 0], [-math.sin(yaw), 0, math.cos(yaw)]])
    rx = np.array([[1, 0, 0], [0, math.cos(pitch), -math.sin(pitch)], [0, math.sin(pitch), math.cos(pitch)]])
    rot = rx @ ry
    allv = np.concatenate([v[:, perm] for v, _ in pieces]) @ rot.T
    lo, hi = allv.min(0), allv.max(0)
    scale = (a.size * 0.92) / max(hi[0] - lo[0], hi[1] - lo[1])
    centre = (lo + hi) / 2
    light = np.array([-0.35, 0.45, -0.82])  # from the viewer's upper left (the viewer looks along +depth)
    light /= np.linalg.norm(light)

    pix_x, pix_y, depth, rgb = [], [], [], []
    rng = np.random.default_rng(1)  # fixed seed: the same picture every time
    for (v, t), col in zip(pieces, colours):
        p = v[:, perm] @ rot.T
        a0, a1, a2 = p[t[:, 0]], p[t[:, 1]], p[t[:, 2]]
        n = np.cross(a1 - a0, a2 - a0)
        area = np.linalg.norm(n, axis=1)
        keep = (n[:, 2] < 0) & (area > 0)  # facing the viewer (who looks along +depth)
        a0, a1, a2, n, area = a0[keep], a1[keep], a2[keep], n[keep], area[keep]
        nn = n / area[:, None]
        shade = 0.35 + 0.65 * np.clip(nn @ light, 0, 1)
        # Samples per triangle: enough to cover it at the pixel size.
        px_area = (1 / scale) ** 2
        count = np.clip(np.ceil(0.5 * area / px_area * 6), 2, 2000).astype(np.int64)
        idx = np.repeat(np.arange(len(area)), count)
        u, w = rng.random(len(idx)), rng.random(len(idx))
        flip = u + w > 1
        u[flip], w[flip] = 1 - u[flip], 1 - w[flip]
        q = a0[idx] + u[:, None] * (a1 - a0)[idx] + w[:, None] * (a2 - a0)[idx]
        q = np.concatenate([q, a0, a1, a2])
        s = np.concatenate([shade[idx], shade, shade, shade])
        sx = ((q[:, 0] - centre[0]) * scale + a.size / 2).astype(np.int64)
        sy = (a.size / 2 - (q[:, 1] - centre[1]) * scale).astype(np.int64)
        ok = (sx >= 0) & (sx < a.size) & (sy >= 0) & (sy < a.size)
        pix_x.append(sx[ok]), pix_y.append(sy[ok]), depth.append(q[ok, 2]), rgb.append(s[ok, None] * col[None, :])
    pix_x, pix_y, depth, rgb = map(np.concatenate, (pix_x, pix_y, depth, rgb))
    flat = pix_y * a.size + pix_x
    order = np.lexsort((depth, flat))  # by pixel, nearest first
    flat, rgb = flat[order], rgb[order]
    first = np.ones(len(flat), bool)
    first[1:] = flat[1:] != flat[:-1]
    img = np.ones((a.size * a.size, 3))
    img[flat[first]] = rgb[first]
    Image.fromarray((img.reshape(a.size, a.size, 3) * 255).astype(np.uint8)).save(a.out, optimize=True)


if __name__ == "__main__":
    main()
