#!/usr/bin/env python3
"""The quality check of a change in one command: the training corpus (made once if missing) and
the reference samples, scored with the shared metrics.

usage: tools/evaluate.py [--corpus /tmp/corpus] [--otvec build/otvec] [--shared ../shared]
                         [--json SCORE.json] [--baseline OLD.json] [--jobs 2] [--kinds hn,ph]
                         [--no-samples] [-- OTVEC OPTIONS]

The corpus is make_corpus.py's 160 cases at seed 1 (about 10 minutes to make, outside the
repository); score_corpus.py prints a line a case, the means by kind and overall, the worst
cases, and with --baseline each mean's change. Then tools/eval_samples.py scores the nine
reference samples. Judge a change by every kind's means and the worst cases, not by one case.
"""
import argparse
import os
import shlex
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--corpus", default="/tmp/corpus")
    ap.add_argument("--otvec", default=os.path.join(ROOT, "build", "otvec"))
    ap.add_argument("--shared", default=os.path.join(ROOT, "..", "shared"))
    ap.add_argument("--json")
    ap.add_argument("--baseline")
    ap.add_argument("--jobs", default="2")
    ap.add_argument("--kinds")
    ap.add_argument("--no-samples", action="store_true")
    ap.add_argument("args", nargs="*", help="options for otvec (after --)")
    a = ap.parse_args()
    py = "/usr/bin/python3"
    if not os.path.isdir(a.corpus):
        subprocess.run(["bash", os.path.join(a.shared, "corpus", "setup.sh")], check=True)
        subprocess.run([py, os.path.join(a.shared, "corpus", "make_corpus.py"), a.corpus, "--n", "160", "--seed", "1"],
                       check=True)
    cmd = [py, os.path.join(a.shared, "eval", "score_corpus.py"), a.corpus, "--otvec", a.otvec, "--jobs", a.jobs]
    if a.args:
        cmd += ["--args", " ".join(shlex.quote(x) for x in a.args)]
    for flag, value in (("--json", a.json), ("--baseline", a.baseline), ("--kinds", a.kinds)):
        if value:
            cmd += [flag, value]
    rc = subprocess.run(cmd).returncode
    if rc == 0 and not a.no_samples:
        rc = subprocess.run([py, os.path.join(HERE, "eval_samples.py"), "--otvec", a.otvec,
                             "--samples", os.path.join(a.shared, "samples"), "--"] + a.args).returncode
    return rc


if __name__ == "__main__":
    sys.exit(main())
