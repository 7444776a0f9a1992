#!/usr/bin/python3
"""The Python module's and the Dask batch's speed against the command line's, in one run.

    PYTHONPATH=build/python /usr/bin/python3 tools/python_bench.py [--otvec build/otvec] [--reps 5] [--pages 40]

1. The module's call overhead on samples/la02_church.png: otvec.vectorize(path).to_svg() against
   `otvec la02_church.png -o x.svg`, best of --reps each; the overhead is the module's time outside
   the pipeline's stages (its stats) as a share of the command line's time.
2. A batch of --pages pages (the bundled samples, copied under distinct names) on a LocalCluster
   of 2 worker processes against `otvec PAGES -O DIR -j 2`, and the throughput per core.
"""

import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def best(fn, reps):
    times = []
    for _ in range(reps):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--otvec", default=os.path.join(ROOT, "build", "otvec"))
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--pages", type=int, default=40)
    a = ap.parse_args()
    import otvec
    from dask.distributed import Client, LocalCluster

    work = tempfile.mkdtemp(prefix="otvec-pybench-")
    try:
        church = os.path.join(ROOT, "samples", "la02_church.png")
        out = os.path.join(work, "church.svg")
        t_cli, _ = best(lambda: subprocess.run([a.otvec, church, "-o", out, "-q"], check=True), a.reps)

        overheads, times = [], []
        for _ in range(a.reps):
            t = time.perf_counter()
            r = otvec.vectorize(church)
            svg = r.to_svg()
            times.append(time.perf_counter() - t)
            s = r.stats["seconds"]
            overheads.append(times[-1] - (s["load"] + s["reconstruct"] + s["tidy"] + s["curves"]))
        overheads.sort()
        overhead = overheads[len(overheads) // 2]
        same = svg == open(out).read()
        print("la02_church: command line %.3f s, module %.3f s (best of %d each), same SVG: %s"
              % (t_cli, min(times), a.reps, same))
        print("  module overhead (a call's time outside the pipeline's stages, median): %.4f s = %.2f%% of the "
              "command line's time" % (overhead, 100 * overhead / t_cli))

        pages = os.path.join(work, "pages")
        os.makedirs(pages)
        samples = sorted(glob.glob(os.path.join(ROOT, "samples", "*.png")))
        for i in range(a.pages):
            src = samples[i % len(samples)]
            shutil.copy(src, os.path.join(pages, "p%03d_%s" % (i, os.path.basename(src))))
        files = sorted(glob.glob(os.path.join(pages, "*.png")))
        cli_dir = os.path.join(work, "cli")
        os.makedirs(cli_dir)
        t = time.perf_counter()
        subprocess.run([a.otvec, *files, "-O", cli_dir, "-j", "2", "-q"], check=True)
        t_cli_batch = time.perf_counter() - t

        t = time.perf_counter()
        cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
        client = Client(cluster)
        t_start = time.perf_counter() - t
        client.run(lambda: __import__("otvec"))  # the module loaded in each worker, as a long batch has it
        t = time.perf_counter()
        report = otvec.batch(files, os.path.join(work, "dask"), client=client, progress=False)
        t_dask = time.perf_counter() - t
        client.close()
        cluster.close()
        same = all(open(os.path.join(cli_dir, n)).read() == open(os.path.join(work, "dask", n)).read()
                   for n in os.listdir(cli_dir))
        print("%d pages: otvec -j 2 %.2f s; Dask LocalCluster (2 workers) %.2f s = %.2fx (+ %.2f s to start the "
              "cluster); %d done, %d failed; same files: %s"
              % (len(files), t_cli_batch, t_dask, t_dask / t_cli_batch, t_start, len(report.done),
                 len(report.failed), same))
        per_core = len(files) / t_dask / 2
        print("  throughput: %.2f pages/s per core; a million such pages: %.0f core-hours"
              % (per_core, 1e6 / per_core / 3600))
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
