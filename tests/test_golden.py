"""Golden images: a few small pictures per mode, compared with the committed PNGs.

Update them (after checking the new pictures by eye) with `make golden`.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import spherebody as sb

GOLDEN = Path(__file__).parent / "golden"


def cases() -> dict[str, np.ndarray]:
    body = sb.Body.default()
    crossed = body.forward(sb.arms_crossed_pose(body))
    seated = body.forward(sb.seated_pose(body))
    cockpit = sb.Environment.load(sb.SAMPLE_COCKPIT)
    front = sb.Camera.look_at((4.0, -1.0, 1.0), (0.0, 0.0, 0.9), width=72, height=96, ortho_height_m=2.0)
    persp = sb.Camera.look_at((0.9, -2.6, 1.5), (0.15, 0.0, 0.6), width=96, height=72, fov_deg=45)
    return {
        "circles_ortho": sb.render(crossed, front, mode="circles"),
        "disks_ortho": sb.render(crossed, front, mode="disks"),
        "antialiased_ortho": sb.render(crossed, front, mode="antialiased"),
        "outline_ortho": sb.render(crossed, front, mode="outline", background=(1, 1, 1)),
        "shaded_cockpit_perspective": sb.render(seated, persp, mode="shaded", environment=cockpit, highlight={"r_hand": (1.0, 0.3, 0.2)}),
        "antialiased_cockpit_perspective": sb.render(seated, persp, mode="antialiased", environment=cockpit),
    }


@pytest.mark.parametrize("name", list(cases()))
def test_matches_the_golden_image(name):
    got = cases()[name]
    path = GOLDEN / f"{name}.png"
    assert path.exists(), f"{path} missing: run `make golden`"
    want = np.asarray(Image.open(path).convert("RGBA"))
    assert got.shape == want.shape
    diff = np.abs(got.astype(int) - want.astype(int))
    # Identical bytes on one machine; allow a level or two where a libm differs.
    assert diff.max() <= 2 and np.mean(diff > 0) < 0.005, f"{name}: {np.count_nonzero(diff)} values differ (max {diff.max()})"


if __name__ == "__main__" and sys.argv[1:] == ["--update"]:
    GOLDEN.mkdir(exist_ok=True)
    for name, img in cases().items():
        sb.write_png(img, GOLDEN / f"{name}.png")
        print(f"wrote {GOLDEN / name}.png")
