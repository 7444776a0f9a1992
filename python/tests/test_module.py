"""The Python module against the command line: same bytes, same errors, same options."""

import glob
import json
import os
import signal
import threading

import numpy as np
import pytest

import otvec
from conftest import SAMPLES, drawing, run_cli, svg_drawing, write_pnm


@pytest.mark.parametrize("name", ["la02_church.png", "hw_church.png", "kj01_ei.png", "la16_net.png"])
def test_svg_is_the_clis_on_the_samples(cli, tmp_path, name):
    path = os.path.join(SAMPLES, name)
    out = tmp_path / "cli.svg"
    assert run_cli(cli, path, "-o", str(out)).returncode == 0
    assert otvec.vectorize(path).to_svg() == out.read_text()


def test_options_are_the_clis(cli, tmp_path):
    path = os.path.join(SAMPLES, "la16_net.png")
    args = ["-n", "60", "--levels", "300,100", "--stroke-width", "1.5", "--color", "#ff0000", "--dpi", "96"]
    out = tmp_path / "cli.svg"
    assert run_cli(cli, path, "-o", str(out), *args).returncode == 0
    r = otvec.vectorize(path, vertices=60, levels=[300, 100], stroke_width=1.5, color="#ff0000", dpi=96)
    assert r.to_svg() == out.read_text()
    assert r.level_counts == [300, 100]
    sizes = [len(level.vertices) for level in r.levels] + [len(r.vertices)]
    assert sizes == sorted(sizes, reverse=True) and sizes[0] > sizes[-1]
    for level, count in zip(r.levels, (300, 100)):
        assert level.to_svg() == (tmp_path / ("cli-%d.svg" % count)).read_text()


def test_point_set_file_and_array_agree_with_the_cli(cli, tmp_path):
    path = os.path.join(SAMPLES, "si_horse_boundary.xy")
    out = tmp_path / "cli.json"
    assert run_cli(cli, path, "-o", str(out), "--max-points", "800").returncode == 0
    cli_json = json.loads(out.read_text())
    pts = np.loadtxt(path)
    xy, masses = (pts[:, :2], pts[:, 2]) if pts.shape[1] == 3 else (pts, None)
    r = otvec.reconstruct(xy, masses, max_points=800)
    by_file = otvec.vectorize(path, max_points=800)
    assert svg_drawing(r.to_svg()) == svg_drawing(by_file.to_svg())
    assert json.loads(by_file.to_json()) == cli_json
    assert r.cost == pytest.approx(cli_json["cost"], rel=1e-12)
    assert r.stats["points"] == 800


def test_encoded_bytes_give_what_the_file_gives(cli, tmp_path):
    path = os.path.join(SAMPLES, "la16_net.png")
    with open(path, "rb") as f:
        data = f.read()
    assert svg_drawing(otvec.vectorize(data).to_svg()) == svg_drawing(otvec.vectorize(path).to_svg())
    with pytest.raises(ValueError, match="cannot read 'bytes'"):
        otvec.vectorize(b"not an image")


@pytest.mark.parametrize("kind", ["gray8", "gray16", "rgb", "rgba"])
def test_pixels_give_what_the_file_gives(cli, tmp_path, kind):
    gray = drawing()
    if kind == "gray8":
        pixels, disk = gray, gray
    elif kind == "gray16":
        pixels = gray.astype(np.uint16) * 257
        disk = pixels
    else:
        rgb = np.stack([gray, np.clip(gray.astype(int) + 10, 0, 255).astype(np.uint8), gray // 2 + 100], axis=2)
        disk = rgb
        pixels = rgb if kind == "rgb" else np.concatenate([rgb, np.full(gray.shape + (1,), 255, np.uint8)], axis=2)
    image = tmp_path / ("page.pgm" if disk.ndim == 2 else "page.ppm")
    write_pnm(image, disk)
    out = tmp_path / "cli.svg"
    assert run_cli(cli, str(image), "-o", str(out)).returncode == 0
    r = otvec.vectorize(pixels)
    assert svg_drawing(r.to_svg()) == svg_drawing(out.read_text())
    assert len(r.polylines) > 0
    # A strided view (a crop of a larger array) reads as its pixels.
    wide = np.zeros((pixels.shape[0], pixels.shape[1] * 2) + pixels.shape[2:], pixels.dtype)
    wide[:, ::2] = pixels
    assert svg_drawing(otvec.vectorize(wide[:, ::2]).to_svg()) == svg_drawing(out.read_text())


def test_result_parts_are_consistent(tmp_path):
    r = otvec.vectorize(os.path.join(SAMPLES, "la16_net.png"))
    assert len(r.polylines) == len(r.widths) == len(r.closed) > 0
    edges_in_polylines = sum(len(p) - 1 for p in r.polylines)
    assert edges_in_polylines == len(r.edges)  # every edge in exactly one polyline
    for p, closed in zip(r.polylines, r.closed):
        assert p.shape[1] == 2 and p.dtype == np.float64
        assert closed == bool((p[0] == p[-1]).all() and len(p) > 2)
    assert all(w > 0 for w in r.widths)
    assert r.isolated.shape[1] == 3
    assert r.cost > 0 and r.cost == pytest.approx(r.stats["cost"])
    assert r.vertices.shape == (r.stats["vertices"], 2)
    pdf = tmp_path / "r.pdf"
    r.to_pdf(str(pdf))
    assert pdf.read_bytes()[:5] == b"%PDF-"
    r.save(str(tmp_path / "r.dxf"))
    assert b"ENTITIES" in (tmp_path / "r.dxf").read_bytes()
    assert r.to_bytes("png")[:8] == b"\x89PNG\r\n\x1a\n"
    assert "otvec.Result" in repr(r)
    # Curves: one path a polyline, from its first vertex to its last, pieces end to end.
    assert r.curves == []  # (off by default)
    r = otvec.vectorize(os.path.join(SAMPLES, "la16_net.png"), curves="auto")
    assert len(r.curves) == len(r.polylines) == len(r.curve_corners)
    for c, p, k, closed in zip(r.curves, r.polylines, r.curve_corners, r.closed):
        assert c.shape[1:] == (4, 2) and len(k) == len(c)
        assert (c[1:, 0] == c[:-1, 3]).all()
        if closed:
            assert (c[0, 0] == c[-1, 3]).all()
        else:
            assert (c[0, 0] == p[0]).all() and (c[-1, 3] == p[-1]).all()
    assert " C" in r.to_svg() or all(all(k) for k in r.curve_corners)


def test_errors_are_the_clis_messages(cli, tmp_path):
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"not an image at all")
    cli_err = run_cli(cli, str(bad), "-o", str(tmp_path / "x.svg")).stderr.strip()
    with pytest.raises(ValueError) as e:
        otvec.vectorize(str(bad))
    assert cli_err == "otvec: " + str(e.value)
    cli_err = run_cli(cli, str(bad), "--tolerance", "-1").stderr.strip()
    with pytest.raises(ValueError) as e:
        otvec.vectorize(str(bad), tolerance=-1)
    assert cli_err == "otvec: " + str(e.value)
    with pytest.raises(ValueError, match="--threshold"):
        otvec.vectorize(drawing(), threshold="high")
    with pytest.raises(ValueError, match="cannot open"):
        otvec.vectorize(str(tmp_path / "missing.png"))
    with pytest.raises(TypeError, match="unexpected keyword argument 'tolerence'"):
        otvec.vectorize(drawing(), tolerence=1)
    with pytest.raises(TypeError, match="'output'"):
        otvec.vectorize(drawing(), output="x.svg")  # the command line's, not the module's
    with pytest.raises(ValueError, match="uint8 or uint16"):
        otvec.vectorize(drawing().astype(np.float64))
    with pytest.raises(ValueError, match="shape"):
        otvec.vectorize(np.zeros((4, 4, 5), np.uint8))
    with pytest.raises(ValueError, match="no ink"):
        otvec.vectorize(np.full((50, 50), 200, np.uint8), threshold="0.5")
    with pytest.raises(ValueError, match="not finite"):
        otvec.reconstruct(np.array([[0.0, 0.0], [np.nan, 1.0]]))
    with pytest.raises(ValueError, match="mass"):
        otvec.reconstruct(np.array([[0.0, 0.0], [1.0, 1.0]]), masses=[1.0, -1.0])
    with pytest.raises(ValueError, match="shape"):
        otvec.reconstruct(np.zeros((5, 3)))
    with pytest.raises(ValueError, match="unknown"):
        otvec.vectorize(drawing()).to_bytes("gif")


def test_every_cli_option_is_a_keyword():
    names = otvec.option_names()
    for n in ("tolerance", "vertices", "levels", "tidy", "invert", "no_invert", "threshold", "stroke_width",
              "seed", "threads", "width_model", "max_points", "crop", "scale", "engine"):
        assert n in names
    for n in ("output", "format", "output_dir", "stats", "jobs", "quiet"):
        assert n not in names


def test_ctrl_c_stops_a_long_run():
    """SIGINT during the engine raises KeyboardInterrupt promptly (the GIL is released meanwhile)."""
    rng = np.random.default_rng(1)
    t = rng.uniform(0, 2 * np.pi, 200000)
    pts = np.stack([np.cos(t), np.sin(t)], axis=1) * 1000 + rng.normal(0, 2, (len(t), 2))
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            otvec.reconstruct(pts, vertices=10, threads=1)
    finally:
        timer.cancel()


def test_threads_release_the_gil():
    """Two runs in two Python threads give the results of two runs in turn."""
    img = drawing()
    alone = otvec.vectorize(img).to_svg()
    out = [None, None]

    def work(i):
        out[i] = otvec.vectorize(img).to_svg()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert out == [alone, alone]


def test_a_silhouette_is_filled_outlines_as_on_the_command_line(cli, tmp_path):
    """The horse is one filled area: its outlines, and no stroke; the same SVG as the CLI's."""
    path = os.path.join(SAMPLES, "si_horse.png")
    r = otvec.vectorize(path)
    assert len(r.outlines) >= 1 and len(r.edges) == 0
    outer = max(r.outlines, key=len)
    assert outer.shape[1] == 2 and 50 < len(outer) < 400
    assert len(otvec.vectorize(path, trace="centerline").outlines) == 0
    out = tmp_path / "horse.svg"
    assert run_cli(cli, path, "-o", str(out)).returncode == 0
    assert r.to_svg() == out.read_text()
