#!/usr/bin/env python3
"""Golden outputs: the bundled samples under a handful of option sets, hashed into a manifest.

Each case runs the built `otvec` on a copy of a sample (relative names, so that no path of the
machine is in the output) and writes SVG, JSON, TXT, DXF and --stats; the stats lose their
"seconds" (timings). The SHA-256 of every file is compared with tests/golden/manifest.txt.

    golden.py OTVEC            check (exit 1 and the differing lines on a mismatch)
    golden.py OTVEC --update   write the manifest anew (a change that means to change outputs
                               does this in the same commit)
"""
import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SAMPLES = os.path.join(HERE, "..", "..", "samples")
MANIFEST = os.path.join(HERE, "manifest.txt")

INPUTS = ["la02_church.png", "hw_church.png", "kj01_ei.png", "la16_net.png", "si_horse_boundary.xy"]
OPTION_SETS = {
    "default": [],
    "tidy-off": ["--tidy", "off"],
    "width-none": ["--width-model", "none"],
    "n200": ["-n", "200"],
    "levels": ["--levels", "300,100"],
    "threads1": ["--threads", "1"],
    "threads2": ["--threads", "2"],
}
FORMATS = ["svg", "json", "txt", "dxf"]


def drop_seconds(value):
    if isinstance(value, dict):
        return {k: drop_seconds(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [drop_seconds(v) for v in value]
    return value


def run_case(otvec, work, sample, name, args):
    stem = os.path.splitext(sample)[0] + "." + name
    outputs = []
    for f in FORMATS:
        outputs += ["-o", f"{stem}.{f}"]
    cmd = [otvec, sample, *args, *outputs, "--stats", f"{stem}.stats.json", "-q"]
    proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"golden: {' '.join(cmd)} exited {proc.returncode}: {proc.stderr.strip()}")
    with open(os.path.join(work, f"{stem}.stats.json")) as f:
        stats = drop_seconds(json.load(f))
    with open(os.path.join(work, f"{stem}.stats.json"), "w") as f:
        json.dump(stats, f, indent=1, sort_keys=True)
    lines = []
    for file in sorted(os.listdir(work)):
        if file.startswith(stem + ".") or file.startswith(stem + "-"):
            with open(os.path.join(work, file), "rb") as f:
                lines.append(f"{file} {hashlib.sha256(f.read()).hexdigest()}")
            os.remove(os.path.join(work, file))
    return lines


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("otvec")
    ap.add_argument("--update", action="store_true")
    a = ap.parse_args()
    otvec = os.path.abspath(a.otvec)
    lines = []
    with tempfile.TemporaryDirectory(prefix="otvec-golden-") as work:
        for sample in INPUTS:
            shutil.copy(os.path.join(SAMPLES, sample), work)
        for sample in INPUTS:
            for name, args in OPTION_SETS.items():
                lines += run_case(otvec, work, sample, name, args)
    text = "\n".join(lines) + "\n"
    if a.update:
        with open(MANIFEST, "w") as f:
            f.write(text)
        print(f"golden: wrote {len(lines)} hashes to {MANIFEST}")
        return 0
    with open(MANIFEST) as f:
        want = f.read().splitlines()
    have = lines
    if want == have:
        print(f"golden: {len(have)} outputs match the manifest")
        return 0
    wanted, got = set(want), set(have)
    for line in want:
        if line not in got:
            print(f"- {line}")
    for line in have:
        if line not in wanted:
            print(f"+ {line}")
    print(f"golden: outputs differ from {MANIFEST} (run golden.py OTVEC --update if meant)")
    return 1


if __name__ == "__main__":
    sys.exit(main())
