#!/usr/bin/env python3
"""A mixed page and its score: la02_church's strokes with three filled shapes drawn beside them
(a disc, a five-pointed star, a ring with its hole), vectorized with default settings; the strokes
are scored against the drawing's centerlines and the filled outlines against the shapes' edges
(shared/eval/metrics.py: F1 at 2 px, Chamfer, keypoint F1 of the strokes).

usage: tools/mixed_page.py [--otvec build/otvec] [--samples ../shared/samples] [--out DIR] [-- OTVEC OPTIONS]
Writes DIR/mixed_page.png (the page), gt_fills.txt (the shapes' edges as segments), the output
(mixed_page.json, .svg) and prints one line for the strokes and one for the fills.
"""
import argparse
import json
import math
import os
import subprocess
import sys

from PIL import Image, ImageDraw

SS = 4  # supersampling of the shapes' edges (antialiased like the drawing's)
DISC = ((1030, 110), 65)
STAR = ((730, 105), 60, 24)  # centre, outer and inner radius
RING = ((180, 130), 75, 22)  # centre, outer and inner radius (a disc with a hole: a band 8 widths long is a stroke)


def star_points(c, ro, ri):
    return [(c[0] + (ro if k % 2 == 0 else ri) * math.sin(k * math.pi / 5),
             c[1] - (ro if k % 2 == 0 else ri) * math.cos(k * math.pi / 5)) for k in range(10)]


def circle_points(c, r, n=720):
    return [(c[0] + r * math.cos(2 * math.pi * k / n), c[1] + r * math.sin(2 * math.pi * k / n)) for k in range(n)]


def make_page(drawing, out_png, out_gt):
    page = Image.open(drawing).convert("L")
    big = Image.new("L", (page.width * SS, page.height * SS), 255)
    d = ImageDraw.Draw(big)
    s = lambda pts: [(x * SS, y * SS) for x, y in pts]
    d.polygon(s(circle_points(*DISC)), fill=0)
    d.polygon(s(star_points(*STAR)), fill=0)
    d.polygon(s(circle_points(RING[0], RING[1])), fill=0)
    d.polygon(s(circle_points(RING[0], RING[2])), fill=255)
    shapes = big.resize(page.size, Image.BOX)
    Image.fromarray(__import__("numpy").minimum(__import__("numpy").asarray(page), __import__("numpy").asarray(shapes))).save(out_png)
    with open(out_gt, "w") as f:
        for ring in (circle_points(*DISC), star_points(*STAR), circle_points(RING[0], RING[1]), circle_points(RING[0], RING[2])):
            for a, b in zip(ring, ring[1:] + ring[:1]):
                f.write("%.4f %.4f %.4f %.4f\n" % (a[0], a[1], b[0], b[1]))


def score(metrics, ref, out, size=None):
    cmd = [sys.executable, metrics, ref, out, "--json"]
    if size:
        cmd += ["--keypoints", "--size", str(size[0]), str(size[1])]
    return json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser()
    ap.add_argument("--otvec", default=os.path.join(root, "build", "otvec"))
    ap.add_argument("--samples", default=os.path.join(root, "..", "shared", "samples"))
    ap.add_argument("--metrics", default=os.path.join(root, "..", "shared", "eval", "metrics.py"))
    ap.add_argument("--out", default="mixed_page")
    ap.add_argument("rest", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    extra = [x for x in a.rest if x != "--"]
    os.makedirs(a.out, exist_ok=True)
    png, gt = os.path.join(a.out, "mixed_page.png"), os.path.join(a.out, "gt_fills.txt")
    make_page(os.path.join(root, "samples", "la02_church.png"), png, gt)
    js, svg = os.path.join(a.out, "mixed_page.json"), os.path.join(a.out, "mixed_page.svg")
    subprocess.run([a.otvec, png, "-o", js, "-o", svg, "--quiet", *extra], check=True)
    j = json.load(open(js))
    strokes, fills = os.path.join(a.out, "out_strokes.txt"), os.path.join(a.out, "out_fills.txt")
    with open(strokes, "w") as f:
        for e in j["edges"]:
            p, q = j["vertices"][e["a"]], j["vertices"][e["b"]]
            f.write("%r %r %r %r\n" % (p["x"], p["y"], q["x"], q["y"]))
    with open(fills, "w") as f:
        for ring in j.get("fills", {}).get("outlines", []):
            pts = ring["points"]
            for p, q in zip(pts, pts[1:] + pts[:1]):
                f.write("%r %r %r %r\n" % (p[0], p[1], q[0], q[1]))
    size = Image.open(png).size
    s = score(a.metrics, os.path.join(a.samples, "la02_church", "gt_segments.txt"), strokes, size)
    f = score(a.metrics, gt, fills)
    print("strokes: F1 %.3f  Chamfer %.2f px  kp F1 %.3f  (%d edges)" % (s["f1"], s["chamfer_mean"], s.get("kp_f1", float("nan")), len(j["edges"])))
    print("fills:   F1 %.3f  Chamfer %.2f px  (%d outlines, %d nodes)" % (f["f1"], f["chamfer_mean"], len(j.get("fills", {}).get("outlines", [])),
                                                                       sum(len(r["points"]) for r in j.get("fills", {}).get("outlines", []))))


if __name__ == "__main__":
    main()
