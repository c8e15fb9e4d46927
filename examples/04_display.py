"""Drawing the body: every mode of the paper, perspective and orthographic, with a polygon
environment, highlights, SVG, and a calibrated camera.

Run: .venv/bin/python examples/04_display.py [OUT_DIR]   (default: a temporary folder)
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

import spherebody as sb

out = Path(sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="spherebody-display-"))
out.mkdir(parents=True, exist_ok=True)
body = sb.Body.default()
state = body.forward(sb.arms_crossed_pose(body))

# The seed's figures: circles (Fig. 1), depth-cued disks (Fig. 2), anti-aliased (Fig. 3), the
# outline drawing (Fig. 4); plus exact per-pixel depth and shading.
front = sb.Camera.look_at((4.0, -1.2, 1.1), (0.0, 0.0, 0.9), width=360, height=480, ortho_height_m=2.0)
for mode in ("circles", "disks", "exact", "antialiased", "shaded", "outline"):
    background = (1.0, 1.0, 1.0) if mode == "outline" else (0.0, 0.0, 0.0)
    img = sb.render(state, front, mode=mode, background=background)
    sb.write_png(img, out / f"{mode}.png")
    print(f"{mode:12s} {np.count_nonzero(np.any(img[..., :3] != img[0, 0, :3], -1)):6d} pixels drawn")

# The outline as vectors, for papers and plotters.
(out / "outline.svg").write_text(sb.render_svg(state, front, mode="outline"))

# An occupant in the sample cockpit, in perspective, with the hands highlighted.
seated = body.forward(sb.seated_pose(body))
cockpit = sb.Environment.load(sb.SAMPLE_COCKPIT)
side = sb.Camera.look_at((0.9, -2.6, 1.5), (0.15, 0.0, 0.6), width=640, height=480, fov_deg=45)
hands = {"l_hand": (1.0, 0.35, 0.2), "r_hand": (1.0, 0.35, 0.2)}
sb.write_png(sb.render(seated, side, mode="shaded", environment=cockpit, highlight=hands), out / "cockpit.png")

# A calibrated camera (intrinsics K, extrinsics R, t), e.g. registered to a photograph:
# camera x right, y down, z forward; here looking along −x from 3 m in front.
K = np.array([[600.0, 0.0, 320.0], [0.0, 600.0, 240.0], [0.0, 0.0, 1.0]])
R = [[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]]
calibrated = sb.Camera.from_matrices(K, R, (0.0, 0.9, 3.0), width=640, height=480)
print("head top lands at pixel", calibrated.project(state.spheres[np.argmax(state.spheres[:, 2]), None, :3])[0].round(1))
print(f"wrote the pictures to {out}")
