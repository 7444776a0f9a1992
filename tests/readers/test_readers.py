"""What real tools read from otvec's outputs: ezdxf (a strict DXF reader and auditor), Inkscape
(the size it opens an SVG at, its own DXF importer), and the pen order against a reference."""

import logging
import math
import os
import re
import shutil
import subprocess
import sys
import json
import xml.etree.ElementTree as ET

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SAMPLES = os.path.join(ROOT, "samples")
sys.path.insert(0, os.path.join(ROOT, "tools"))
import pen_travel  # noqa: E402

OTVEC = os.environ.get("OTVEC_BINARY", os.path.join(ROOT, "build", "otvec"))
IMAGES = ["la02_church.png", "hw_church.png", "kj01_ei.png", "la16_net.png"]
NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def otvec(*args):
    r = subprocess.run([OTVEC, *map(str, args), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


def svg_points(path):
    """Every coordinate pair of the SVG's paths, and the widest stroke."""
    pts, widest = [], 0.0
    for e in ET.parse(path).getroot().iter():
        if e.get("stroke-width"):
            widest = max(widest, float(e.get("stroke-width")))
        if e.tag.endswith("path"):
            v = [float(x) for x in re.findall(NUM, e.get("d", ""))]
            pts += list(zip(v[0::2], v[1::2]))
    return pts, widest


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    d = tmp_path_factory.mktemp("out")
    made = {}
    for name in IMAGES:
        stem = name.rsplit(".", 1)[0]
        otvec(os.path.join(SAMPLES, name), "-o", d / (stem + ".svg"), "-o", d / (stem + ".dxf"), "--stats", d / (stem + ".json"))
        made[stem] = d
    otvec(os.path.join(SAMPLES, "la02_church.png"), "--curves", "on", "--dxf-splines", "-o", d / "splines.dxf")
    otvec(os.path.join(SAMPLES, "la02_church.png"), "--units", "in", "--dpi", "300", "-o", d / "inches.dxf")
    otvec(os.path.join(SAMPLES, "si_horse_boundary.xy"), "-o", d / "points.dxf")
    return d


def read_strictly(path, caplog):
    """The DXF through ezdxf's recover loader and auditor: nothing to fix, nothing made up."""
    ezdxf = pytest.importorskip("ezdxf")
    from ezdxf import recover
    caplog.clear()
    with caplog.at_level(logging.INFO, logger="ezdxf"):
        doc, auditor = recover.readfile(str(path))
        again = doc.audit()
    assert not auditor.errors and not auditor.fixes, [e.message for e in auditor.errors + auditor.fixes]
    assert not again.errors and not again.fixes, [e.message for e in again.errors + again.fixes]
    made_up = [r.getMessage() for r in caplog.records if "creat" in r.getMessage().lower()]
    assert not made_up, made_up
    return doc


@pytest.mark.parametrize("stem", [n.rsplit(".", 1)[0] for n in IMAGES])
def test_dxf_is_clean_complete_and_in_mm(outputs, stem, caplog):
    doc = read_strictly(outputs / (stem + ".dxf"), caplog)
    assert doc.dxfversion == "AC1015"
    assert doc.header["$INSUNITS"] == 4 and doc.header["$MEASUREMENT"] == 1
    stats = json.loads((outputs / (stem + ".json")).read_text())
    polylines = doc.modelspace().query("LWPOLYLINE")
    assert len(polylines) == stats["paths"]
    # A layer a width class, with the standard lineweight nearest its width in mm at 96 dpi.
    standard = [0, 5, 9, 13, 15, 18, 20, 25, 30, 35, 40, 50, 53, 60, 70, 80, 90, 100, 106, 120, 140, 158, 200, 211]
    layers = {l.dxf.name: l.dxf.lineweight for l in doc.layers}
    classes = stats["width_classes"]
    names = ["lines"] if len(classes) == 1 else ["width-%d" % (i + 1) for i in range(len(classes))]
    for name, w in zip(names, classes):
        assert name in layers
        assert layers[name] == min(standard, key=lambda s: abs(s - w * 25.4 / 96 * 100)), (name, layers[name], w)
    # The coordinates are the SVG's, in mm, y up.
    svg_pts, _ = svg_points(outputs / (stem + ".svg"))
    height = float(ET.parse(outputs / (stem + ".svg")).getroot().get("viewBox").split()[3])
    k = 25.4 / 96
    svg_set = {(round(x * k, 3), round((height - y) * k, 3)) for x, y in svg_pts}
    dxf_pts = [(round(x, 3), round(y, 3)) for p in polylines for x, y, *_ in p.get_points()]
    assert len(dxf_pts) > 10
    missing = [q for q in dxf_pts if q not in svg_set and not any(abs(q[0] - a) < 2e-3 and abs(q[1] - b) < 2e-3 for a, b in svg_set)]
    assert not missing, missing[:5]


def test_dxf_splines_inches_and_point_sets(outputs, caplog):
    doc = read_strictly(outputs / "splines.dxf", caplog)
    assert len(doc.modelspace().query("SPLINE")) > 0
    doc = read_strictly(outputs / "inches.dxf", caplog)
    assert doc.header["$INSUNITS"] == 1 and doc.header["$MEASUREMENT"] == 0
    x0, _, _ = doc.header["$EXTMIN"]
    x1, _, _ = doc.header["$EXTMAX"]
    assert x1 - x0 == pytest.approx(1200 / 300, rel=1e-9)  # the page, 1200 px at 300 dpi
    doc = read_strictly(outputs / "points.dxf", caplog)
    assert doc.header["$INSUNITS"] == 0  # a point set's own units


@pytest.mark.parametrize("stem", [n.rsplit(".", 1)[0] for n in IMAGES])
def test_pen_travel_is_near_a_reference_order(outputs, stem):
    layers = pen_travel.layer_ends(str(outputs / (stem + ".svg")))
    ours = sum(pen_travel.travel(e, range(len(e)), [False] * len(e)) for e in layers)
    ref = sum(pen_travel.reference(e) for e in layers)
    assert ours <= 1.2 * ref + 1e-9, (ours, ref)


def inkscape_width(path):
    r = subprocess.run(["inkscape", "--query-width", str(path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return float(r.stdout.strip().splitlines()[-1])


needs_inkscape = pytest.mark.skipif(shutil.which("inkscape") is None, reason="inkscape is not installed")


@needs_inkscape
def test_inkscape_opens_the_svg_at_its_pixel_size(outputs):
    # The drawing's extent in Inkscape's px is its extent in image pixels (96 dpi by default).
    path = outputs / "la02_church.svg"
    pts, widest = svg_points(path)
    xs = [x for x, _ in pts]
    extent = max(xs) - min(xs)
    width = inkscape_width(path)
    assert extent <= width <= extent + widest + 1e-3, (width, extent, widest)
    # The page in mm (or at another dpi) is the same drawing at its real size.
    otvec(os.path.join(SAMPLES, "la02_church.png"), "--units", "mm", "-o", outputs / "mm.svg")
    assert inkscape_width(outputs / "mm.svg") == pytest.approx(width, rel=1e-3)
    otvec(os.path.join(SAMPLES, "la02_church.png"), "--dpi", "300", "-o", outputs / "300.svg")
    assert inkscape_width(outputs / "300.svg") == pytest.approx(width * 96 / 300, rel=1e-3)


IMPORTER = "/usr/share/inkscape/extensions/dxf_input.py"


@needs_inkscape
@pytest.mark.skipif(not os.path.exists(IMPORTER), reason="Inkscape's DXF importer is not installed")
def test_inkscape_imports_the_dxf_at_the_drawings_size(outputs, tmp_path):
    # Inkscape's own importer (the script its File > Open runs), with its default scale.
    imported = tmp_path / "imported.svg"
    with open(imported, "w") as out:
        r = subprocess.run([sys.executable, IMPORTER, str(outputs / "la02_church.dxf")], stdout=out,
                           stderr=subprocess.PIPE, text=True, cwd=os.path.dirname(IMPORTER), timeout=120)
    assert r.returncode == 0, r.stderr
    ours = inkscape_width(outputs / "la02_church.svg")
    theirs = inkscape_width(imported)
    assert theirs == pytest.approx(ours, rel=0.01)


PAGE = "/usr/lib/python3/dist-packages/skimage/data/page.png"


@pytest.mark.skipif(not os.path.exists(PAGE), reason="scikit-image's data (python3-skimage) is not installed")
def test_a_scanned_page_of_small_text_keeps_its_ink(tmp_path):
    # skimage's page.png: small printed text under uneven light; at least 90% of the ink in lines.
    otvec(PAGE, "-o", tmp_path / "page.svg", "--stats", tmp_path / "page.json")
    stats = json.loads((tmp_path / "page.json").read_text())
    assert stats["ink_left_out"] <= 0.10, stats["ink_left_out"]
    assert stats["edges"] > stats["isolated_vertices"]


def test_a_silhouettes_dxf_is_a_solid_hatch_and_closed_outlines(tmp_path, caplog):
    # The filled area: each outline a closed LWPOLYLINE on the "fills" layer, all of them the
    # boundary paths of one solid HATCH (odd parity), as ezdxf reads them.
    otvec(os.path.join(SAMPLES, "si_horse.png"), "-o", tmp_path / "horse.dxf", "--stats", tmp_path / "horse.json")
    stats = json.loads((tmp_path / "horse.json").read_text())
    outlines = stats["fills"]["outlines"]
    assert outlines >= 1 and stats["edges"] == 0
    doc = read_strictly(tmp_path / "horse.dxf", caplog)
    msp = doc.modelspace()
    rings = [p for p in msp.query("LWPOLYLINE") if p.dxf.layer == "fills"]
    assert len(rings) == outlines and all(p.closed for p in rings)
    hatches = msp.query("HATCH")
    assert len(hatches) == 1
    h = hatches[0]
    assert h.dxf.solid_fill == 1 and h.dxf.pattern_name == "SOLID" and h.dxf.hatch_style == 0
    assert len(h.paths) == outlines
    # The horse's outline spans the drawing: 400 x 328 px at 96 dpi, in mm.
    xs = [x for p in rings for x, *_ in p.get_points()]
    assert max(xs) - min(xs) == pytest.approx(380 * 25.4 / 96, rel=0.05)
