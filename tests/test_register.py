"""Camera registration from 2D–3D correspondences (DLT) and the body drawn over a photograph."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import spherebody as sb

TRUTH = dict(k=[900.0, 880.0, 322.0, 236.0], r=[[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]], t=(0.05, 0.95, 3.2))


def truth():
    return sb.Camera.from_matrices(np.array(TRUTH["k"]), TRUTH["r"], TRUTH["t"], width=640, height=480)


def landmarks():
    """Points a user would digitise: the corners of a 1 m calibration frame standing where the
    body stands, and four sphere centres of the body. (Points all at one depth leave focal
    length and distance trading off: a frame with depth is what fixes them.)"""
    frame = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (0.0, 1.0)])
    body = sb.Body.default()
    c = body.forward(body.pose()).spheres[:, :3]
    return np.vstack([frame, c[np.linspace(0, len(c) - 1, 4).astype(int)]])


def test_a_camera_is_recovered_from_its_projections_even_with_pixel_noise():
    world = landmarks()
    pixels = truth().project(world)
    cam, rep = sb.Camera.register(world, pixels, width=640, height=480)
    np.testing.assert_allclose(rep["intrinsics"], TRUTH["k"], rtol=1e-6)
    assert rep["rms_px"] < 1e-6 and abs(rep["skew"]) < 1e-6
    np.testing.assert_allclose(cam.project(world), pixels, atol=1e-6)
    noisy = pixels + np.random.default_rng(3).normal(0, 0.5, pixels.shape)
    cam, rep = sb.Camera.register(world, noisy, width=640, height=480)
    assert 0.2 < rep["rms_px"] < 1.0
    np.testing.assert_allclose(rep["intrinsics"][:2], TRUTH["k"][:2], rtol=0.05)
    assert np.abs(cam.project(world) - pixels).max() < 3.0


def test_registration_refuses_too_few_or_flat_points():
    world = landmarks()
    with pytest.raises(sb.ArgumentError, match="at least 6"):
        sb.Camera.register(world[:5], truth().project(world[:5]), width=640, height=480)
    flat = world.copy()
    flat[:, 0] = 0.0
    with pytest.raises(sb.ArgumentError, match="do not fix a camera"):
        sb.Camera.register(flat, truth().project(flat), width=640, height=480)


def test_the_body_over_a_photograph_with_a_registered_camera(tmp_path):
    world = landmarks()
    doc = {"format": "spherebody.camera", "version": 1, "correspondences": {"world": world.tolist(), "pixels": truth().project(world).tolist()}}
    (tmp_path / "cam.json").write_text(json.dumps(doc))
    # The "photograph": a colour gradient, so every background pixel is known.
    y, x = np.mgrid[0:480, 0:640]
    photo = np.dstack([x * 255 // 639, y * 255 // 479, np.full_like(x, 90)]).astype(np.uint8)
    rgba = np.dstack([photo, np.full((480, 640), 255, np.uint8)])
    sb.write_png(rgba, tmp_path / "photo.png")
    out = tmp_path / "over.npy"
    r = subprocess.run([sys.executable, "-m", "spherebody.cli", "render", "--camera", tmp_path / "cam.json", "--over", tmp_path / "photo.png", "--mode", "shaded", "-o", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    img = np.load(out)
    assert img.shape == (480, 640, 4)
    body = sb.Body.default()
    st = body.forward(body.pose())
    drawn = sb.render(st, truth(), mode="shaded", background=(0, 0, 0))[..., :3].any(axis=2)
    far = ~drawn
    far[1:-1, 1:-1] &= ~drawn[:-2, 1:-1] & ~drawn[2:, 1:-1] & ~drawn[1:-1, :-2] & ~drawn[1:-1, 2:]
    # Away from the body the photograph shows through unchanged; on the body it does not.
    assert np.abs(img[far][:, :3].astype(int) - photo[far].astype(int)).max() <= 1
    inside = drawn.copy()
    inside[1:-1, 1:-1] &= drawn[:-2, 1:-1] & drawn[2:, 1:-1] & drawn[1:-1, :-2] & drawn[1:-1, 2:]
    assert inside.sum() > 1000
    assert np.abs(img[inside][:, :3].astype(int) - photo[inside].astype(int)).mean() > 20
    r = subprocess.run([sys.executable, "-m", "spherebody.cli", "render", "--over", tmp_path / "nope.png", "-o", tmp_path / "x.png"], capture_output=True, text=True)
    assert r.returncode == 2 and "nope.png" in r.stderr and "Traceback" not in r.stderr
