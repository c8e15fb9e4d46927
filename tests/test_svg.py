"""SVG output of the line drawings: well-formed XML with the expected elements."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

import spherebody as sb

BODY = sb.Body.default()
STATE = BODY.forward(sb.arms_crossed_pose(BODY))
ENV = sb.Environment.load(sb.SAMPLE_COCKPIT)
NS = "{http://www.w3.org/2000/svg}"


def parse(text: str) -> ET.Element:
    root = ET.fromstring(text)
    assert root.tag == f"{NS}svg"
    return root


def test_circles_svg_has_one_ellipse_per_sphere_and_the_polygons():
    cam = sb.Camera.look_at((3.0, -2.0, 1.5), (0.0, 0.0, 0.8), width=320, height=240, fov_deg=50)
    root = parse(sb.render_svg(STATE, cam, mode="circles", environment=ENV))
    ellipses = root.findall(f"{NS}ellipse")
    assert len(ellipses) == len(STATE.spheres) > 250
    assert len(root.findall(f"{NS}polygon")) == len(ENV)
    # Perspective: off-axis spheres are true ellipses (rotated, unequal axes).
    rx = np.array([float(e.get("rx")) for e in ellipses])
    ry = np.array([float(e.get("ry")) for e in ellipses])
    assert np.all(rx >= ry) and np.any(rx > 1.01 * ry)
    # Back to front: black ink on white, nearer is darker, so strokes darken down the document.
    grey = np.array([int(e.get("stroke")[4:].split(",")[0]) for e in ellipses])
    assert np.corrcoef(np.arange(len(grey)), grey)[0, 1] < -0.5


def test_orthographic_circles_are_circles():
    cam = sb.Camera.look_at((4.0, 0.0, 1.0), (0.0, 0.0, 0.9), width=100, height=200, ortho_height_m=2.0)
    root = parse(sb.render_svg(STATE, cam, mode="circles"))
    for e in root.findall(f"{NS}ellipse"):
        assert e.get("rx") == e.get("ry") and e.get("transform") is None


def test_outline_svg_is_polylines_that_match_the_raster():
    cam = sb.Camera.look_at((4.0, -1.0, 1.0), (0.0, 0.0, 0.9), width=150, height=200, ortho_height_m=2.0)
    root = parse(sb.render_svg(STATE, cam, mode="outline"))
    lines = root.findall(f"{NS}polyline")
    assert 20 < len(lines) < 2000
    raster = sb.render(STATE, cam, mode="outline", background=(1, 1, 1))[..., 0] < 200
    pts = np.concatenate([np.array([p.split(",") for p in l.get("points").split()], float) for l in lines])
    assert np.all((pts >= 0) & (pts <= [150, 200]))
    ij = np.floor(pts).astype(int)
    ij = ij[(ij[:, 0] < 150) & (ij[:, 1] < 200)]
    assert raster[ij[:, 1], ij[:, 0]].mean() > 0.95, "every vector point is on a drawn line"
