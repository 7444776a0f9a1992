#!/usr/bin/env python3
"""Pen-up travel of SVGs against a plain reference order of the same paths.

For each SVG, the travel of its paths in file order (each from its first point to its last; a
closed path ends where it starts), and the travel of a reference: nearest neighbour from the
end nearest the top left, then 2-opt over every pair of positions (with the paths in the reversed
stretch turned) until none shortens it. Each layer (a pen: otvec's width classes) is ordered on
its own, and the jumps between layers (pen changes) are not counted. Prints one line per file
and exits 1 when a file's travel is more than --max-ratio times the reference's.

    pen_travel.py [--max-ratio 1.2] FILE.svg...
"""
import argparse
import re
import sys
import xml.etree.ElementTree as ET

import numpy as np

NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def layer_ends(svg):
    """For each layer (the innermost Inkscape layer, or the document), the (start, end) of its
    <path>s in document order."""
    layers = {}

    def walk(e, layer):
        tag = e.tag.rsplit("}", 1)[-1]
        if tag == "g" and e.get("{http://www.inkscape.org/namespaces/inkscape}groupmode") == "layer":
            layer = e
        if tag == "path":
            d = e.get("d", "")
            nums = [float(x) for x in re.findall(NUM, d)]
            if len(nums) >= 2:
                start = (nums[0], nums[1])
                end = start if d.rstrip().endswith(("Z", "z")) else (nums[-2], nums[-1])
                layers.setdefault(id(layer), []).append((start, end))
        for c in e:
            walk(c, layer)

    walk(ET.parse(svg).getroot(), None)
    return [np.array(v, float).reshape(-1, 2, 2) for v in layers.values()]


def travel(ends, order, rev):
    if len(order) < 2:
        return 0.0
    o = np.asarray(order)
    r = np.asarray(rev)[o]
    last = np.where(r[:, None], ends[o, 0], ends[o, 1])
    first = np.where(r[:, None], ends[o, 1], ends[o, 0])
    return float(np.hypot(*(first[1:] - last[:-1]).T).sum())


def reference(ends):
    n = len(ends)
    if n < 2:
        return 0.0
    flat = ends.reshape(-1, 2)
    done = np.zeros(n, bool)
    k = int(np.argmin(flat.sum(axis=1)))
    order, rev = [k // 2], np.zeros(n, bool)
    rev[k // 2] = k % 2 == 1
    done[k // 2] = True
    while len(order) < n:
        at = ends[order[-1], 0 if rev[order[-1]] else 1]
        d = np.hypot(*(flat - at).T).reshape(n, 2)
        d[done] = np.inf
        k = int(np.argmin(d))
        order.append(k // 2)
        rev[k // 2] = k % 2 == 1
        done[k // 2] = True
    order = np.array(order)
    # 2-opt on the open order: reversing [l, r] swaps the jumps end(l-1)->start(l) and
    # end(r)->start(r+1) for end(l-1)->end(r) and start(l)->start(r+1).
    improved = True
    while improved:
        improved = False
        r_ = rev[order]
        first = np.where(r_[:, None], ends[order, 1], ends[order, 0])
        last = np.where(r_[:, None], ends[order, 0], ends[order, 1])
        for l in range(n):
            rs = np.arange(l, n)
            before = np.zeros(len(rs))
            after = np.zeros(len(rs))
            if l > 0:
                before += np.hypot(*(first[l] - last[l - 1]))
                after += np.hypot(*(last[rs] - last[l - 1]).T)
            inner = rs + 1 < n
            nxt = rs[inner] + 1
            before[inner] += np.hypot(*(first[nxt] - last[rs[inner]]).T)
            after[inner] += np.hypot(*(first[nxt] - first[l]).T)
            gain = before - after
            j = int(np.argmax(gain))
            if gain[j] > 1e-9:
                r = rs[j]
                seg = order[l:r + 1][::-1].copy()
                order[l:r + 1] = seg
                rev[seg] = ~rev[seg]
                improved = True
                break
    return travel(ends, order, rev)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("svg", nargs="+")
    ap.add_argument("--max-ratio", type=float, default=1.2)
    a = ap.parse_args()
    bad = 0
    for f in a.svg:
        layers = layer_ends(f)
        n = sum(len(e) for e in layers)
        ours = sum(travel(e, range(len(e)), np.zeros(len(e), bool)) for e in layers)
        ref = sum(reference(e) for e in layers)
        ratio = ours / ref if ref > 0 else (1.0 if ours == 0 else float("inf"))
        print("%-40s paths %6d  layers %2d  travel %12.1f  reference %12.1f  ratio %.3f" % (f, n, len(layers), ours, ref, ratio))
        bad += ratio > a.max_ratio
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
