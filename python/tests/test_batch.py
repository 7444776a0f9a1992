"""Batches on a Dask LocalCluster of two worker processes: the CLI's files, a worker killed
mid-batch, an interrupted batch resumed."""

import glob
import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import otvec
from conftest import ROOT, drawing, run_cli, write_pnm

distributed = pytest.importorskip("distributed")

PAGES = 20


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    """A folder of generated pages, and the CLI's SVG of each (otvec -O)."""
    folder = tmp_path_factory.mktemp("pages")
    for i in range(PAGES):
        write_pnm(folder / ("page%02d.pgm" % i), drawing(360, 480, seed=i))
    return folder


@pytest.fixture(scope="module")
def cli_outputs(cli, pages, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    files = sorted(glob.glob(str(pages / "*.pgm")))
    assert run_cli(cli, *files, "-O", str(out), "-j", "2").returncode == 0
    return {os.path.basename(f): open(f, "rb").read() for f in glob.glob(str(out / "*.svg"))}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def outputs(folder):
    return {os.path.basename(f): open(f, "rb").read() for f in glob.glob(os.path.join(folder, "*.svg"))}


def no_temporaries(folder):
    return [f for f in os.listdir(folder) if f.endswith(".tmp")] == []


def test_a_folder_gives_the_clis_files(pages, cli_outputs, client, tmp_path):
    report = otvec.batch(str(pages), tmp_path, client=client, progress=False, in_flight=3)  # topped up
    assert len(report.done) == PAGES and not report.failed and not report.skipped
    assert outputs(tmp_path) == cli_outputs and len(cli_outputs) == PAGES
    saved = json.loads((tmp_path / "otvec-batch.json").read_text())
    assert len(saved["done"]) == PAGES
    # Run again: everything is there, nothing is redone.
    again = otvec.batch(str(pages), tmp_path, client=client, progress=False)
    assert len(again.skipped) == PAGES and not again.done


def test_bad_inputs_are_recorded_and_the_batch_goes_on(pages, client, tmp_path):
    bad = tmp_path / "in"
    bad.mkdir()
    (bad / "broken.png").write_bytes(b"\x89PNG\r\n\x1a\nshort")
    files = [str(bad / "broken.png"), str(pages / "page00.pgm")]
    report = otvec.batch(files, tmp_path / "out", client=client, progress=False)
    assert report.done == [files[1]]
    assert len(report.failed) == 1 and report.failed[0][0] == files[0] and "broken.png" in report.failed[0][1]
    assert not (tmp_path / "out" / "broken.svg").exists()
    with pytest.raises(ValueError, match="would both write"):
        otvec.batch([str(pages / "page00.pgm"), str(bad / "page00.pgm")], tmp_path / "x", client=client)
    with pytest.raises(TypeError):
        otvec.batch(files, tmp_path / "x", client=client, tolerence=1)
    with pytest.raises(ValueError, match="--tolerance"):
        otvec.batch(files, tmp_path / "x", client=client, tolerance=-2)


def test_a_worker_killed_mid_batch(pages, cli_outputs, client, tmp_path):
    """SIGKILL to one worker process once a few pages are done: Dask runs its task again, the
    batch completes, and every file is whole (the CLI's bytes), none half-written."""
    out = tmp_path / "out"
    result = {}

    def batch():
        result["report"] = otvec.batch(str(pages), out, client=client, progress=False, in_flight=4)

    t = threading.Thread(target=batch)
    t.start()
    pids = list(client.run(os.getpid).values())
    deadline = time.monotonic() + 120
    while len(glob.glob(str(out / "*.svg"))) < 3 and time.monotonic() < deadline and t.is_alive():
        time.sleep(0.01)
    assert t.is_alive(), "the batch ended before a worker could be killed"
    os.kill(pids[0], signal.SIGKILL)
    t.join(300)
    assert not t.is_alive()
    report = result["report"]
    assert len(report.done) == PAGES and not report.failed
    assert outputs(out) == cli_outputs
    assert no_temporaries(out)
    assert pids[0] not in client.run(os.getpid).values()  # the worker was replaced


def test_an_interrupted_batch_resumes(pages, cli_outputs, tmp_path):
    """python3 -m otvec.batch stopped by Ctrl-C (SIGINT) part way; the rerun does the rest
    and leaves the finished files as they were."""
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    cmd = [sys.executable, "-m", "otvec.batch", str(pages), "-O", str(out), "--workers", "2", "-q"]
    proc = subprocess.Popen(cmd, env=env, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while len(glob.glob(str(out / "*.svg"))) < 5 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.01)
        assert proc.poll() is None, "the batch ended before it could be interrupted"
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(60)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    done_before = {f: os.stat(f).st_mtime_ns for f in glob.glob(str(out / "*.svg"))}
    assert 5 <= len(done_before) < PAGES
    second = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stderr
    report = json.loads((out / "otvec-batch.json").read_text())
    assert len(report["skipped"]) == len(done_before)
    assert len(report["done"]) == PAGES - len(done_before)
    for f, mtime in done_before.items():
        assert os.stat(f).st_mtime_ns == mtime  # not redone
    assert outputs(out) == cli_outputs
    assert no_temporaries(out)


def test_the_command_line_of_the_batch(pages, tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    one = str(pages / "page01.pgm")
    r = subprocess.run([sys.executable, "-m", "otvec.batch", one, "-O", str(tmp_path), "-f", "svg", "-f", "json",
                        "--workers", "1", "--in-flight", "2", "-q", "--", "--tolerance", "1.5", "--no-invert"],
                       env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    expected = otvec.vectorize(one, tolerance=1.5, no_invert=True)
    assert (tmp_path / "page01.svg").read_text() == expected.to_svg()
    assert json.loads((tmp_path / "page01.json").read_text()) == json.loads(expected.to_json())
    r = subprocess.run([sys.executable, "-m", "otvec.batch", one, "-O", str(tmp_path), "--", "--tolerance", "-3"],
                       env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 1 and "--tolerance" in r.stderr
    r = subprocess.run([sys.executable, "-m", "otvec.batch", one, "-O", str(tmp_path), "--in-flight", "0"],
                       env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "--in-flight" in r.stderr
