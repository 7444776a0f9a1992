"""Many pages on Dask: otvec.batch(paths, out_dir, client=None, **options).

Each input is vectorized by a task on a dask.distributed cluster (a LocalCluster of one worker
process a core when no client is given; a Client, or a scheduler address such as
"tcp://host:8786", for a real cluster). Each output is written through a temporary file renamed
into place, so a file under its final name is complete: a rerun skips the inputs whose outputs
all exist (restartable), and a worker lost mid-batch only costs its task, which Dask runs again
elsewhere. A bad input is recorded and the batch goes on. The same code runs on one laptop and
on a cluster; Dask does the scheduling.

    import otvec
    report = otvec.batch(["a.png", "b.png"], "out", tolerance=1.0)
    report.done, report.skipped, report.failed       # lists of inputs; failed: (input, message)

    python3 -m otvec.batch scans/*.png -O out [-f svg -f pdf] [--scheduler tcp://host:8786]
                           [-- --tolerance 1.0 ...]
"""

import glob
import json
import os
import sys
import time
import types

IMAGE_EXTENSIONS = {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".pgm", ".ppm", ".pbm", ".pnm", ".webp"}
REPORT_NAME = "otvec-batch.json"
# Tasks in flight at once: this many a worker thread, and never fewer than IN_FLIGHT_MIN.
IN_FLIGHT_PER_THREAD, IN_FLIGHT_MIN = 16, 32


class Report:
    """What a batch did: the inputs done now, those skipped as done before, those that failed."""

    def __init__(self):
        self.done = []      # inputs vectorized by this run
        self.skipped = []   # inputs whose outputs were all there
        self.failed = []    # (input, message)
        self.seconds = 0.0  # wall time of the run

    def as_dict(self):
        return {"done": self.done, "skipped": self.skipped,
                "failed": [{"input": i, "error": e} for i, e in self.failed], "seconds": self.seconds}

    def __repr__(self):
        return "<otvec batch: %d done, %d skipped, %d failed, %.1f s>" % (
            len(self.done), len(self.skipped), len(self.failed), self.seconds)


def expand_inputs(paths):
    """Files as given; a folder stands for the images in it (sorted)."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    out = []
    for p in paths:
        p = os.fspath(p)
        if os.path.isdir(p):
            out += sorted(f for f in glob.glob(os.path.join(p, "*"))
                          if os.path.splitext(f)[1].lower() in IMAGE_EXTENSIONS)
        else:
            out.append(p)
    return out


def plan_outputs(inputs, out_dir, formats):
    """The files each input writes: out_dir/<stem>.<format>. Two inputs of one stem would write
    the same files, which is refused."""
    plan, owner = {}, {}
    for path in inputs:
        stem = os.path.splitext(os.path.basename(path))[0]
        if stem in owner and owner[stem] != path:
            raise ValueError("'%s' and '%s' would both write %s.*: rename one or run them apart"
                             % (owner[stem], path, os.path.join(out_dir, stem)))
        owner[stem] = path
        plan[path] = [os.path.join(out_dir, stem + "." + f) for f in formats]
    return plan


def vectorize_one(path, outputs, options):
    """A task: vectorize one file and write its outputs. Returns (path, None) or (path, message)."""
    import otvec

    try:
        result = otvec.vectorize(path, **options)
        for out in outputs:
            result.save(out)
        return path, None
    except ValueError as e:
        return path, str(e)


def remove_stray_temporaries(out_dir, plan):
    """Temporary files left by a worker killed while writing (renamed into place when complete)."""
    names = {os.path.basename(o) for outs in plan.values() for o in outs}
    for f in os.listdir(out_dir):
        if f.startswith(".") and f.endswith(".tmp") and ".otvec-" in f:
            if f[1:f.rindex(".otvec-")] in names:
                try:
                    os.remove(os.path.join(out_dir, f))
                except OSError:
                    pass


class _Progress:
    def __init__(self, total, skipped, enabled):
        self.total, self.skipped, self.enabled = total, skipped, enabled
        self.start = self.last = time.monotonic()

    def show(self, done, failed, final=False):
        now = time.monotonic()
        if not self.enabled or (not final and now - self.last < 1.0):
            return
        self.last = now
        rate = done / (now - self.start) if now > self.start else 0.0
        left = (self.total - done) / rate if rate > 0 else 0.0
        sys.stderr.write("otvec batch: %d/%d done, %d failed, %d skipped, %.2f pages/s, ETA %.0f s\n"
                         % (done, self.total, failed, self.skipped, rate, left))
        sys.stderr.flush()


def run(paths, out_dir, client=None, formats=("svg",), progress=True, in_flight=None, **options):
    """Vectorizes `paths` (files, or folders of images) into `out_dir` (made if missing), one
    output a format (svg pdf ps eps png txt json dxf) named <stem>.<format>, with otvec's options.
    `client`: a dask.distributed Client, a scheduler address, or None for a LocalCluster here.
    `in_flight`: tasks submitted at once (default 16 a worker thread, at least 32), topped up as
    they end.
    Writes out_dir/otvec-batch.json (the report) and returns the Report."""
    import otvec

    if isinstance(formats, str):
        formats = [formats]
    for f in formats:
        if f not in ("svg", "pdf", "ps", "eps", "png", "txt", "json", "dxf"):
            raise ValueError("format '%s': unknown (svg pdf ps eps png txt json dxf)" % f)
    options.setdefault("threads", 1)  # one task a core; the result does not depend on it
    otvec._otvec.check_options(options)  # a bad option fails here, not in every task
    inputs = expand_inputs(paths)
    out_dir = os.fspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    plan = plan_outputs(inputs, out_dir, formats)
    report = Report()
    start = time.monotonic()
    todo = []
    for path in inputs:
        if all(os.path.exists(o) for o in plan[path]):
            report.skipped.append(path)
        else:
            todo.append(path)

    own = None
    if todo:
        from dask.distributed import Client, LocalCluster, as_completed

        if client is None:
            cores = os.cpu_count() or 1
            own = Client(LocalCluster(n_workers=cores, threads_per_worker=1, processes=True,
                                      dashboard_address=":0"))
            client = own
        elif isinstance(client, str):
            own = Client(client)
            client = own
        try:
            bar = _Progress(len(todo), len(report.skipped), progress)
            # A bounded number of tasks in flight, topped up as they end: an archive of millions
            # of files is not a million futures at once on the scheduler.
            window = in_flight or max(IN_FLIGHT_MIN, IN_FLIGHT_PER_THREAD * sum(client.nthreads().values()))
            pending = iter(todo)
            path_of = {}

            def submit_next():
                p = next(pending, None)
                if p is None:
                    return None
                f = client.submit(vectorize_one, p, plan[p], options, pure=False)
                path_of[f.key] = p
                return f

            running = as_completed([f for f in (submit_next() for _ in range(window)) if f is not None])
            for future in running:
                try:
                    path, error = future.result()
                except Exception as e:  # the task itself died (a worker lost too often)
                    path, error = path_of[future.key], "%s: %s" % (type(e).__name__, e)
                del path_of[future.key]
                nxt = submit_next()
                if nxt is not None:
                    running.add(nxt)
                if error is None:
                    report.done.append(path)
                else:
                    report.failed.append((path, error))
                bar.show(len(report.done) + len(report.failed), len(report.failed))
            bar.show(len(report.done) + len(report.failed), len(report.failed), final=True)
        finally:
            if own is not None:
                cluster = own.cluster
                own.close()
                if cluster is not None:
                    cluster.close()
    remove_stray_temporaries(out_dir, plan)
    report.seconds = time.monotonic() - start
    tmp = os.path.join(out_dir, "." + REPORT_NAME + ".tmp")
    with open(tmp, "w") as f:
        json.dump(report.as_dict(), f, indent=2)
    os.replace(tmp, os.path.join(out_dir, REPORT_NAME))
    return report


class _CallableModule(types.ModuleType):
    """otvec.batch(...) is otvec.batch.run(...)."""

    def __call__(self, *args, **kwargs):
        return run(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
