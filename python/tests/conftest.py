"""Shared fixtures: where the repository, the built CLI and the samples are."""

import os
import subprocess

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SAMPLES = os.path.join(ROOT, "samples")


@pytest.fixture(scope="session")
def cli():
    """The otvec command line built beside the module (OTVEC_BINARY, else build/otvec)."""
    path = os.environ.get("OTVEC_BINARY", os.path.join(ROOT, "build", "otvec"))
    assert os.access(path, os.X_OK), "no otvec binary at " + path
    return path


def svg_drawing(svg):
    """An SVG's drawing: all but its title and metadata, which name the input."""
    return "".join(l for l in svg.splitlines(True) if not l.startswith(("<title>", "<metadata>")))


def run_cli(cli, *args):
    return subprocess.run([cli, *args, "--quiet"], capture_output=True, text=True)


def write_pnm(path, pixels):
    """A PGM (gray) or PPM (RGB) file of a uint8 or uint16 array, as OpenCV reads them."""
    pixels = np.asarray(pixels)
    magic = b"P5" if pixels.ndim == 2 else b"P6"
    maxval = 255 if pixels.dtype == np.uint8 else 65535
    data = pixels.astype(">u2").tobytes() if maxval == 65535 else pixels.tobytes()
    with open(path, "wb") as f:
        f.write(b"%s\n%d %d\n%d\n" % (magic, pixels.shape[1], pixels.shape[0], maxval) + data)


def drawing(height=160, width=200, seed=0):
    """A gray page (uint8) with a few dark lines and a circle, drawn with numpy."""
    rng = np.random.default_rng(seed)
    img = np.full((height, width), 240, np.uint8)
    yy, xx = np.mgrid[0:height, 0:width]
    for _ in range(3):
        x0, y0, x1, y1 = rng.uniform(20, min(height, width) - 20, 4)
        d = np.abs((y1 - y0) * xx - (x1 - x0) * yy + x1 * y0 - y1 * x0) / np.hypot(x1 - x0, y1 - y0)
        t = ((xx - x0) * (x1 - x0) + (yy - y0) * (y1 - y0)) / ((x1 - x0) ** 2 + (y1 - y0) ** 2)
        img[(d < 1.5) & (t >= 0) & (t <= 1)] = 20
    r = np.hypot(xx - width * 0.7, yy - height * 0.5)
    img[np.abs(r - 25) < 1.5] = 30
    return img
