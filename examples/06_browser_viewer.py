"""The browser viewer from Python: a scene of takes on sphere bodies, served to a page on this
machine (`sb.view`), or baked into one HTML file that plays from a file URL (`export_html`).

    spherebody view take.bvh --env sample-cockpit      # the same from the command line
    spherebody export-html take.bvh -o take.html
"""

import tempfile
import urllib.request
from pathlib import Path

import spherebody as sb
from spherebody.demo import crossing_motion
from spherebody.takes import Take
from spherebody.viewer import scene_of

body = sb.Body.default()

# A take of our own: from standing to arms folded in one second, at 30 frames a second.
rotations, frame_time_s = crossing_motion(body)
take = Take("arms folding", body, rotations, None, frame_time_s)

# Two bodies side by side, 0.9 m apart, in the sample cockpit. The core poses every frame and
# finds every contact now; the page only draws.
scene = scene_of([take, take], env="sample-cockpit", spacing_m=0.9)
print(f"{len(scene.bodies)} bodies, {scene.n_frames} frames, {len(scene.encode()) / 1e3:.0f} kB on the wire")

# Served on 127.0.0.1, on a free port, behind a random token (open_browser=False: this example
# runs in the tests; leave it out to have the page open).
server = sb.view(scene=scene, open_browser=False)
with urllib.request.urlopen(server.url) as r:
    print(f"the page answers {r.status}; without the token it would be refused")
server.close()

# One file for someone with nothing installed.
out = Path(tempfile.mkdtemp()) / "arms-folding.html"
sb.export_html([take], out)
print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB): open it in a browser")
