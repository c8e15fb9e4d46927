"""Captures written as the project's motion format, losslessly, and resampled by slerp."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import spherebody as sb
from conftest import corpus_dir
from spherebody.animate import resample_motion
from spherebody.retarget import retarget

BODY = sb.Body.default()
CLI = [sys.executable, "-m", "spherebody.cli", "capture"]


def angle(a, b):
    return 2 * np.arccos(np.clip(np.abs(np.sum(a * b, -1)), 0, 1))


def same_rotations(a, b, atol):
    """Quaternions equal up to sign, component by component (arccos loses precision near 0)."""
    sign = np.where(np.sum(a * b, -1, keepdims=True) < 0, -1.0, 1.0)
    return np.abs(a * sign - b).max() < atol


def test_resampling_interpolates_rotations_on_the_sphere():
    q = np.tile(np.array([1.0, 0, 0, 0]), (2, BODY.n_joints, 1))
    j = BODY.joint_index("r_shoulder")
    q[1, j] = [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]  # 90° about z
    m = sb.Motion(BODY, q, frame_time_s=0.3)
    r = resample_motion(BODY, m, 10.0)  # 0.1 s apart: 0°, 30°, 60°, 90°
    assert r.n_frames == 4 and r.frame_time_s == pytest.approx(0.1)
    got = np.degrees(angle(r.rotations_wxyz[:, j], np.array([1.0, 0, 0, 0])))
    np.testing.assert_allclose(got, [0, 30, 60, 90], atol=1e-9)
    assert np.allclose(np.linalg.norm(r.rotations_wxyz, axis=-1), 1)


def test_a_capture_becomes_a_motion_losslessly_and_resamples(tmp_path):
    bvh = corpus_dir() / "bvh" / "cmu_01_01.bvh"
    anim = sb.Animation.load_bvh(bvh)
    want = retarget(BODY, anim)
    r = subprocess.run([*CLI, bvh, "-o", tmp_path / "m.json"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    m = sb.Motion.load(BODY, tmp_path / "m.json")
    assert m.n_frames == anim.n_frames and m.frame_time_s == pytest.approx(anim.frame_time_s)
    assert same_rotations(m.rotations_wxyz, want.rotations_wxyz, 1e-12)
    np.testing.assert_allclose(m.translations, want.translations, atol=1e-12)
    r = subprocess.run([*CLI, bvh, "-o", tmp_path / "m30.json", "--fps-out", "30"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    m30 = sb.Motion.load(BODY, tmp_path / "m30.json")
    assert m30.n_frames == round((anim.n_frames - 1) / 4) + 1
    # Each 30 Hz frame lies on the arc between the two 120 Hz frames around its time (the
    # file's frame time is 0.0083333 s, not exactly 1/120: the frames drift off 4k).
    s = np.clip(np.arange(m30.n_frames) / 30.0 / m.frame_time_s, 0, m.n_frames - 1)
    i0 = np.floor(s).astype(int)
    i1 = np.minimum(i0 + 1, m.n_frames - 1)
    q, a, b = m30.rotations_wxyz, m.rotations_wxyz[i0], m.rotations_wxyz[i1]
    assert (angle(q, a) + angle(q, b) <= angle(a, b) + 1e-6).all()
    assert same_rotations(q[:1], m.rotations_wxyz[:1], 1e-12)
    r = subprocess.run([*CLI, bvh, "-o", tmp_path / "x.json", "--fps-out", "-5"], capture_output=True, text=True)
    assert r.returncode == 2 and "frame rate" in r.stderr
