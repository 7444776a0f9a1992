#!/usr/bin/env python3
"""Point sets scored with the shared metrics: the three Australia sets and eight corpus drawings
sampled along their references, each clean, noisy and with outliers (docs/quality.md).

usage: tools/point_set_eval.py [--otvec build/otvec] [--corpus /tmp/corpus] [--shared ../shared]
                               [--out /tmp/otvec-point-sets] [-- OTVEC OPTIONS]

The sets are made once, seeded, into --out: Australia from co_australia_noisy's reference (5,000
points uniformly along it; Gaussian noise of 0.5% of the frame's long side; 4,000 of them and
1,000 uniform in the frame), and the drawings clean_000, clean_016, clean_048, sc_001, sc_017,
hs_004, ph_023 and hg_030 of the corpus (a point every 2 px of reference on average, at random;
noise of 1 px; a quarter of them replaced by points uniform in the reference's box). Prints F1 at
2 px per set and the means by kind.
"""
import argparse
import glob
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DRAWINGS = ["clean_000", "clean_016", "clean_048", "sc_001", "sc_017", "hs_004", "ph_023", "hg_030"]


def segments(path):
    return np.loadtxt(path, comments="#", ndmin=2)[:, :4]


def along(S, n, rng):
    L = np.hypot(S[:, 2] - S[:, 0], S[:, 3] - S[:, 1])
    c = np.cumsum(L)
    u = rng.random(n) * c[-1]
    k = np.searchsorted(c, u)
    t = (u - (c[k] - L[k])) / np.maximum(L[k], 1e-9)
    return np.c_[S[k, 0] + t * (S[k, 2] - S[k, 0]), S[k, 1] + t * (S[k, 3] - S[k, 1])]


def make(out, corpus, shared):
    os.makedirs(out, exist_ok=True)
    rng = np.random.default_rng(7)
    sets = []
    aus = os.path.join(shared, "samples", "co_australia_noisy", "gt_segments.txt")
    S = segments(aus)
    P = along(S, 5000, rng)
    box = np.r_[S[:, [0, 2]].max() - S[:, [0, 2]].min(), S[:, [1, 3]].max() - S[:, [1, 3]].min()]
    lo = np.r_[S[:, [0, 2]].min(), S[:, [1, 3]].min()]
    variants = {"clean": P, "noisy": P + rng.normal(0, 0.005 * box.max(), P.shape),
                "outliers": np.r_[P[:4000], lo + rng.random((1000, 2)) * box]}
    for kind, Q in variants.items():
        sets.append(("australia", kind, Q, aus))
    for name in DRAWINGS:
        found = glob.glob(os.path.join(corpus, name + "*"))
        if not found:
            continue
        gt = os.path.join(found[0], "gt_segments.txt")
        S = segments(gt)
        L = np.hypot(S[:, 2] - S[:, 0], S[:, 3] - S[:, 1]).sum()
        P = along(S, int(L / 2), rng)
        box = np.r_[S[:, [0, 2]].max() - S[:, [0, 2]].min(), S[:, [1, 3]].max() - S[:, [1, 3]].min()]
        lo = np.r_[S[:, [0, 2]].min(), S[:, [1, 3]].min()]
        m = len(P) // 4
        variants = {"clean": P, "noisy": P + rng.normal(0, 1.0, P.shape),
                    "outliers": np.r_[P[: len(P) - m], lo + rng.random((m, 2)) * box]}
        for kind, Q in variants.items():
            sets.append((name, kind, Q, gt))
    out_sets = []
    for name, kind, Q, gt in sets:
        path = os.path.join(out, "%s_%s.xy" % (name, kind))
        if not os.path.exists(path):
            np.savetxt(path, Q, fmt="%.3f")
        out_sets.append((name, kind, path, gt))
    return out_sets


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--otvec", default=os.path.join(ROOT, "build", "otvec"))
    ap.add_argument("--corpus", default="/tmp/corpus")
    ap.add_argument("--shared", default=os.path.join(ROOT, "..", "shared"))
    ap.add_argument("--out", default="/tmp/otvec-point-sets")
    ap.add_argument("args", nargs="*", help="options for otvec (after --)")
    a = ap.parse_args()
    metrics = os.path.join(a.shared, "eval", "metrics.py")
    by_kind = {}
    for name, kind, path, gt in make(a.out, a.corpus, a.shared):
        result = path[:-3] + ".out.txt"
        subprocess.run([a.otvec, path, "-o", result, "-q"] + a.args, check=True, stderr=subprocess.DEVNULL)
        text = subprocess.run([sys.executable, metrics, gt, result], capture_output=True, text=True, check=True).stdout
        f1 = float(next(l.split()[1] for l in text.splitlines() if l.startswith("f1")))
        print("%-12s %-9s F1 %.3f" % (name, kind, f1))
        if name != "australia":
            by_kind.setdefault(kind, []).append(f1)
    for kind, v in by_kind.items():
        print("drawings  %-9s mean F1 %.3f (%d sets)" % (kind, sum(v) / len(v), len(v)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
