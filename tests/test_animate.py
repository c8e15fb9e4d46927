"""Video of a capture on the sphere body: MP4 that decodes back, PNG sequences, stretched
time by quaternion interpolation, contacts beside it, no partial output when interrupted."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import av
import numpy as np
import pytest

import spherebody as sb
import spherebody.animate as animate
from conftest import corpus_dir
from spherebody.demo import crossing_motion

BIN = Path(sys.executable).parent / "spherebody"
BODY = sb.Body.default()
WAVE = corpus_dir() / "bvh" / "mae_wave" / "ko_wave1.bvh"


def decode(path: Path):
    with av.open(str(path)) as c:
        frames = [f.to_ndarray(format="rgb24") for f in c.decode(video=0)]
    return frames


def test_cli_animates_a_corpus_file_to_mp4_with_contacts(tmp_path):
    out = tmp_path / "wave.mp4"
    r = subprocess.run([str(BIN), "animate", str(WAVE), "--size", "160x120", "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    frames = decode(out)
    anim = sb.Animation.load_bvh(WAVE)
    assert len(frames) == anim.n_frames and frames[0].shape == (120, 160, 3)
    assert max(f.max() for f in frames) > 150, "the body is drawn"
    assert (tmp_path / "wave.contacts.txt").read_text().strip()
    assert "rig openni" in r.stdout


def test_slow_motion_interpolates_rotations():
    q, dt = crossing_motion(BODY, seconds=0.5, fps=10)
    q2, _, times = animate.resample(q, None, dt, fps=10, slow=4)
    assert len(q2) == 4 * (len(q) - 1) + 1
    np.testing.assert_allclose(q2[::4], q, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(q2, axis=-1), 1.0, atol=1e-12)
    # Halfway between two frames is the slerp midpoint: equal angle to both neighbours.
    mid, a, b = q2[2], q[0], q[1]
    da, db = np.abs(np.sum(mid * a, -1)), np.abs(np.sum(mid * b, -1))
    np.testing.assert_allclose(da, db, atol=1e-12)


def test_png_sequence_and_highlighted_contacts(tmp_path):
    q, dt = crossing_motion(BODY, seconds=1.0, fps=10)
    video = animate.render_video(BODY, q, dt, tmp_path / "frames", size=(96, 128), view="front", progress=False)
    pngs = sorted((tmp_path / "frames").glob("frame_*.png"))
    assert len(pngs) == video.frames == len(q)
    assert "first contact" in video.timeline and (tmp_path / "frames" / "contacts.txt").exists()


def test_an_interrupted_render_leaves_no_file(tmp_path, monkeypatch):
    q, dt = crossing_motion(BODY, seconds=3.0, fps=30)
    calls = []

    def failing(*a, **k):
        calls.append(1)
        if len(calls) > 1:
            raise KeyboardInterrupt
        return sb.render_frames(*a, **k)

    monkeypatch.setattr(animate, "render_frames", failing)
    out = tmp_path / "cut.mp4"
    with pytest.raises(KeyboardInterrupt):
        animate.render_video(BODY, q, dt, out, size=(64, 48), progress=False)
    assert list(tmp_path.iterdir()) == [], "neither the video nor a temporary file remains"


def test_animate_errors_are_one_line(tmp_path):
    amc = corpus_dir() / "asfamc" / "backflip.amc"
    for args, message in (
        ([str(amc), "-o", str(tmp_path / "x.mp4")], "--asf"),
        ([str(WAVE), "--size", "161x120", "-o", str(tmp_path / "x.mp4")], "even width and height"),
        ([str(WAVE), "-o", str(tmp_path / "x.avi")], "expected an .mp4"),
        ([str(WAVE), "--slow", "0", "-o", str(tmp_path / "x.mp4")], "--slow"),
    ):
        r = subprocess.run([str(BIN), "animate", *args], capture_output=True, text=True)
        assert r.returncode == 2 and message in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not list(tmp_path.iterdir())


def _corpus_takes():
    c = corpus_dir()
    takes = [(p, None) for p in sorted((c / "bvh").rglob("*.bvh"))]
    takes += [(a, c / "asfamc" / (a.stem.rstrip("0123456789") + ".asf")) for a in sorted((c / "asfamc").glob("*.amc"))]
    return takes


@pytest.mark.parametrize("path, asf", _corpus_takes(), ids=lambda v: getattr(v, "name", ""))
def test_every_corpus_take_becomes_a_video_with_its_listing(tmp_path, path, asf):
    """One command per corpus file: the MP4 decodes to the frames the take spans at the
    video rate, the body is drawn, and the contact listing is written beside it."""
    out = tmp_path / "take.mp4"
    extra = ["--asf", str(asf)] if asf else []
    r = subprocess.run([str(BIN), "animate", str(path), *extra, "--size", "96x64", "--fps", "15", "-o", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    anim = sb.Animation.load_asf_amc(asf, path) if asf else sb.Animation.load_bvh(path)
    expected = int(np.floor((anim.n_frames - 1) * anim.frame_time_s * 15 + 0.5)) + 1
    frames = decode(out)
    assert len(frames) == expected and frames[0].shape == (64, 96, 3)
    assert max(f.max() for f in frames[:: max(1, len(frames) // 10)]) > 120, "the body is drawn"
    assert (tmp_path / "take.contacts.txt").is_file()
