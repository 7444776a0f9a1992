#!/usr/bin/env python3
"""Bounds on the keypoint score (shared/eval/metrics.py --keypoints) that no output reaches by
luck: how a sample's own reference scores once drawn as a polyline within a tolerance, and, for
one output, what the score would be with its corner readings raised and with a region of the
page taken as perfect.

usage: tools/kp_bounds.py [--samples ../shared/samples] [--metrics ../shared/eval/metrics.py]
                          [--only sc_sandcastle,...] [--eps 0.25,0.5,1]
       tools/kp_bounds.py --only sc_sandcastle --output sc.svg [--box X0,Y0,X1,Y1]

The first form simplifies each reference chain (between its junctions and ends) by Douglas-Peucker
within each tolerance and scores the result against the reference itself: at a tolerance where
this falls short of a target, a polyline output as faithful as that tolerance cannot meet it.
The second form scores OUTPUT with the output's corner threshold raised from the metric's 30
degrees (what any rule that turns the weakest readings into non-corners could gain at most), and
with --box, the score outside the box and with the box's output keypoints replaced by the
reference's (the whole page's score if that region were right).
"""
import argparse
import importlib.util
import os

import numpy as np
from scipy.spatial import cKDTree

from eval_samples import SAMPLES, png_size

# The samples drawn from vector references (kj01_ei's is an approximate skeleton).
NAMES = [n for n, (inp, ref) in SAMPLES.items() if inp.endswith(".png") and ref == "gt_segments.txt"]


def load_metrics(path):
    spec = importlib.util.spec_from_file_location("metrics", path)
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def douglas_peucker(p, eps):
    """Vertices of polyline p (n, 2) kept by Douglas-Peucker within eps."""
    keep = np.zeros(len(p), bool)
    keep[0] = keep[-1] = True
    stack = [(0, len(p) - 1)]
    while stack:
        i, j = stack.pop()
        if j <= i + 1:
            continue
        a, d = p[i], p[j] - p[i]
        q = p[i + 1:j] - a
        n = np.hypot(*d)
        dist = np.abs(d[0] * q[:, 1] - d[1] * q[:, 0]) / n if n > 0 else np.hypot(*q.T)
        k = int(np.argmax(dist))
        if dist[k] > eps:
            keep[i + 1 + k] = True
            stack += [(i, i + 1 + k), (i + 1 + k, j)]
    return p[keep]


def simplified(M, segs, eps):
    """The segment set (n, 4) with each chain simplified within eps."""
    # Ends closer than 1e-3 are one vertex, as in the metric's own graph (before it planarizes).
    P = np.vstack([segs[:, :2], segs[:, 2:]])
    k, lab = M._components(len(P), cKDTree(P).query_pairs(1e-3, output_type="ndarray"))
    n = len(segs)
    V, E = M._relabel(P, np.stack([np.arange(n), np.arange(n, 2 * n)], 1), lab, k)
    deg = np.bincount(E.ravel(), minlength=len(V))
    out = []
    for seq, closed in M._chains(V, E, deg):
        p = V[seq]
        if closed and len(p) > 3:  # two halves, so that the chord test has two distinct ends
            h = len(p) // 2
            q = np.vstack([douglas_peucker(p[:h + 1], eps)[:-1], douglas_peucker(p[h:], eps)])
        else:
            q = douglas_peucker(p, eps)
        out += [np.concatenate([q[k], q[k + 1]]) for k in range(len(q) - 1)]
    return np.asarray(out).reshape(-1, 4)


def corners(r):
    return f"corners {r['kp_corner_tp']}/{r['kp_corner_gt']}/{r['kp_corner_out']} (matched/reference/output)"


def inside(points, box):
    p = np.asarray(points).reshape(-1, 2)
    return (p[:, 0] >= box[0]) & (p[:, 0] < box[2]) & (p[:, 1] >= box[1]) & (p[:, 1] < box[3])


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", default=os.path.join(root, "..", "shared", "samples"))
    ap.add_argument("--metrics", default=os.path.join(root, "..", "shared", "eval", "metrics.py"))
    ap.add_argument("--only", default="")
    ap.add_argument("--eps", default="0.25,0.5,1")
    ap.add_argument("--output", default="", help="an output (SVG or segments) of the one sample named by --only")
    ap.add_argument("--box", default="", help="X0,Y0,X1,Y1: a region of the page, with --output")
    a = ap.parse_args()
    M = load_metrics(a.metrics)
    names = [n for n in NAMES if not a.only or n in a.only.split(",")]
    if a.output and len(names) != 1:
        ap.error("--output needs exactly one sample in --only")
    for name in names:
        w, h = png_size(os.path.join(a.samples, name, "input.png"))
        ref_path = os.path.join(a.samples, name, "gt_segments.txt")
        ref = M.read_segments(ref_path)
        radius, _ = M.kp_radius(ref_path, ref, (w, h))  # the metric's matching radius for the image
        kg = M.keypoints(ref)
        if not a.output:
            for eps in (float(e) for e in a.eps.split(",")):
                r = M.score_keypoints(kg, M.keypoints(simplified(M, ref, eps)), radius)
                print(f"{name:14s} reference within {eps:4.2f}: kp F1 {r['kp_f1']:.3f}  {corners(r)}")
            continue
        out = M.read_segments(a.output)
        for angle in (30, 33, 36, 40, 45):
            r = M.score_keypoints(kg, M.keypoints(out, angle=angle), radius)
            print(f"{name}: output corners from {angle} degrees: kp F1 {r['kp_f1']:.3f}  {corners(r)}")
        if a.box:
            box = [float(v) for v in a.box.split(",")]
            ko = M.keypoints(out)
            outside = {t: np.asarray(ko[t]).reshape(-1, 2)[~inside(ko[t], box)] for t in M.KP_TYPES}
            ref_out = {t: np.asarray(kg[t]).reshape(-1, 2)[~inside(kg[t], box)] for t in M.KP_TYPES}
            r = M.score_keypoints(ref_out, outside, radius)
            print(f"{name}: outside the box: kp F1 {r['kp_f1']:.3f} ({r['kp_tp']} matched, {r['kp_gt']} reference, "
                  f"{r['kp_out']} output)")
            perfect = {t: np.vstack([outside[t], np.asarray(kg[t]).reshape(-1, 2)[inside(kg[t], box)]])
                       for t in M.KP_TYPES}
            r = M.score_keypoints(kg, perfect, radius)
            print(f"{name}: with the box right: kp F1 {r['kp_f1']:.3f}")


if __name__ == "__main__":
    main()
