"""End to end, the seed's videotape: a real take (FK + contacts + drawing + H.264 encoding)
to MP4 at 640×480, as `spherebody animate` does it, with each stage timed alone on the same
frames, and PyAV's encoder alone on the same pictures (libx264 superfast, one thread, from YUV).

    make bench        (or: .venv/bin/python bench/animate_bench.py)
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import spherebody as sb  # noqa: E402
from conftest import corpus_dir  # noqa: E402
from spherebody.animate import CHUNK, _Mp4Sink, render_video, resample  # noqa: E402
from spherebody.takes import on_body  # noqa: E402
from spherebody.views import view_camera  # noqa: E402

BVH = corpus_dir() / "bvh" / "cmu_01_01.bvh"
SIZE = (640, 480)


def timed(fn, repeats=3):
    out, times = None, []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return out, statistics.median(times)


def main() -> None:
    body = sb.Body.default()
    take = on_body(BVH, body)
    fps = 60.0
    q, tr, _ = resample(take.rotations_wxyz, take.translations, take.frame_time_s, fps, 1.0)
    n = len(q)
    print(f"{BVH.name}: {n} video frames at {fps:g} fps, {SIZE[0]}x{SIZE[1]}, mode shaded, contacts highlighted")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "take.mp4"
        _, total = timed(lambda: render_video(body, q, 1 / fps, out, translations=tr, size=SIZE, progress=False), repeats=5)
        batch, t_fk = timed(lambda: body.forward_batch(q, translations=tr))
        _, t_contacts = timed(lambda: sb.contacts_over_motion(body, q, translations=tr, frame_time_s=1 / fps))
        s = batch.spheres
        lo, hi = np.nanmin(s[..., :3] - s[..., 3:], (0, 1)), np.nanmax(s[..., :3] + s[..., 3:], (0, 1))
        corners = np.array([[x, y, z, 0.0] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
        cam = view_camera(corners, "three-quarter", width=SIZE[0], height=SIZE[1], perspective=True)
        def draw():
            return [sb.render_frames(s[k:k + CHUNK], cam, mode="shaded", body=body, pixel_format="yuv420p") for k in range(0, n, CHUNK)]

        chunks, t_draw = timed(draw)

        def encode():
            sink = _Mp4Sink(Path(tmp) / "enc.mp4", fps, *SIZE)
            for chunk in chunks:
                for img in chunk:
                    sink.add(img)
            sink.close()

        _, t_enc = timed(encode)
    print(f"\n{'stage':<34} {'ms total':>9} {'frames/s':>9}")
    for name, t in (("forward kinematics (batched)", t_fk), ("contacts over the motion", t_contacts), ("drawing to YUV (all cores)", t_draw),
                    ("H.264 encoding alone (PyAV, 1 thread)", t_enc), ("end to end: render_video", total)):
        print(f"{name:<34} {t * 1e3:>9.1f} {n / t:>9.0f}")
    print(f"\nend to end {n / total:.0f} frames/s (target 300); encoding alone {n / t_enc:.0f} frames/s")


if __name__ == "__main__":
    main()
