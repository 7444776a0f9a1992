#!/usr/bin/env python3
"""Scores otvec on the reference samples: runs the built `otvec` on each sample with default
settings (or the extra options given) and measures the output against the sample's reference
centerlines with shared/eval/metrics.py (F1 at 2 px, symmetric Chamfer, length ratio, keypoint F1).

usage: tools/eval_samples.py [--otvec build/otvec] [--samples ../shared/samples]
                             [--metrics ../shared/eval/metrics.py] [--only la02_church,...] [-- OTVEC OPTIONS]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

# sample -> (input file, reference file, image size or None)
SAMPLES = {
    "la02_church": ("input.png", "gt_segments.txt"),
    "la16_net": ("input.png", "gt_segments.txt"),
    "sc_sandcastle": ("input.png", "gt_segments.txt"),
    "kj01_ei": ("input.png", "skeleton_segments.txt"),
    "hn_church": ("input.png", "gt_segments.txt"),
    "ho_antenna": ("input.png", "gt_segments.txt"),
    "hs_church": ("input.png", "gt_segments.txt"),
    "hw_church": ("input.png", "gt_segments.txt"),
    "hg_net": ("input.png", "gt_segments.txt"),
    "co_australia_noisy": ("points.txt", "gt_segments.txt"),
}


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser()
    ap.add_argument("--otvec", default=os.path.join(root, "build", "otvec"))
    ap.add_argument("--samples", default=os.path.join(root, "..", "shared", "samples"))
    ap.add_argument("--metrics", default=os.path.join(root, "..", "shared", "eval", "metrics.py"))
    ap.add_argument("--only", default="")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("rest", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    extra = [x for x in a.rest if x != "--"]
    names = [n for n in SAMPLES if not a.only or n in a.only.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            inp, ref = SAMPLES[name]
            src = os.path.join(a.samples, name, inp)
            if not os.path.exists(src):
                print(f"{name}: missing, skipped", file=sys.stderr)
                continue
            out = os.path.join(tmp, name + ".txt")
            stats = os.path.join(tmp, name + ".json")
            t0 = time.time()
            r = subprocess.run([a.otvec, src, "-o", out, "--stats", stats, "-q"] + extra, capture_output=True, text=True)
            secs = time.time() - t0
            if r.returncode != 0:
                print(f"{name}: otvec failed: {r.stderr.strip()}", file=sys.stderr)
                continue
            cmd = [sys.executable, a.metrics, os.path.join(a.samples, name, ref), out, "--json"]
            if inp.endswith(".png"):
                w, h = png_size(src)
                cmd += ["--keypoints", "--size", str(w), str(h)]
            m = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
            st = json.load(open(stats))
            rows.append({
                "sample": name, "f1": m.get("f1"), "chamfer": m.get("chamfer_mean"),
                "length_ratio": m["out_length"] / m["gt_length"] if m.get("gt_length") else None,
                "kp_f1": m.get("kp_f1"), "edges": st["edges"], "vertices": st["vertices"], "seconds": secs,
            })
    if a.json:
        print(json.dumps(rows, indent=1))
        return
    print(f"{'sample':20s} {'F1@2px':>7s} {'Chamfer':>8s} {'length':>7s} {'kp F1':>6s} {'edges':>6s} {'seconds':>8s}")
    for r in rows:
        kp = f"{r['kp_f1']:.2f}" if r["kp_f1"] is not None else "-"
        print(f"{r['sample']:20s} {r['f1']:7.3f} {r['chamfer']:8.2f} {r['length_ratio']:7.2f} {kp:>6s} {r['edges']:6d} {r['seconds']:8.1f}")


if __name__ == "__main__":
    main()
