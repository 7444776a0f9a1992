"""otvec: line art from images and point sets by optimal-transport reconstruction.

    import otvec
    r = otvec.vectorize("drawing.png")              # a path, or a numpy array of pixels
    r.polylines, r.widths, r.isolated, r.cost, r.stats
    open("drawing.svg", "w").write(r.to_svg())       # the bytes `otvec drawing.png` writes
    r.to_pdf("drawing.pdf")

    r = otvec.reconstruct(points, masses=None, tolerance=0.5)   # an (n, 2) array

Options are the command line's, by the same names ('-' as '_') and with the same defaults:
`otvec --help` lists them (vertices, tolerance, levels, tidy, mode, invert, threshold, scale,
stroke_width, color, dpi, seed, threads, ...). Bad input or a bad option raises ValueError
with the command line's message; Ctrl-C stops a long run with KeyboardInterrupt.
otvec.batch() vectorizes many files on Dask (otvec.batch).
"""

import os

from . import _otvec
from ._otvec import Result

__version__ = _otvec.__version__
__all__ = ["vectorize", "reconstruct", "batch", "option_names", "Result"]


def option_names():
    """The options vectorize() and reconstruct() take, as keyword names."""
    return sorted(n.replace("-", "_") for n in _otvec.option_names())


def vectorize(image, **options):
    """Vectorizes an image: a path (str or os.PathLike), the bytes of an encoded image (PNG,
    JPEG, ...), or a numpy array of pixels (uint8 or uint16; (h, w) gray, (h, w, 2) gray and
    alpha, (h, w, 3) RGB, (h, w, 4) RGBA).
    A path to a text point set (.xy .xym .txt .csv) is reconstructed as the command line does.
    Returns an otvec.Result."""
    if isinstance(image, (str, os.PathLike)):
        return _otvec.vectorize_path(os.fspath(image), options)
    if isinstance(image, (bytes, bytearray, memoryview)):
        return _otvec.vectorize_encoded(bytes(image), options.pop("name", "bytes"), options)
    import numpy as np

    if not isinstance(image, np.ndarray):
        raise TypeError("vectorize() takes a path or a numpy array, not " + type(image).__name__)
    return _otvec.vectorize_array(image, options.pop("name", "array"), options)


def reconstruct(points, masses=None, **options):
    """Reconstructs a point set: an (n, 2) array of x, y (and optional masses, n values > 0,
    1 each by default). Returns an otvec.Result."""
    import numpy as np

    name = options.pop("name", "points")
    pts = np.asarray(points, dtype=np.float64)
    m = None if masses is None else np.asarray(masses, dtype=np.float64)
    return _otvec.reconstruct_points(pts, m, name, options)


# otvec.batch is a module that can be called: otvec.batch(paths, out_dir, client=None, **options)
# runs otvec.batch.run, and `python3 -m otvec.batch` is its command line.
from . import batch  # noqa: E402  (Dask itself is imported when a batch runs)
