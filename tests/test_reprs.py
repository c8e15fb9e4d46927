"""How objects show in a notebook and a console: reprs that say what they hold, a posed body's
picture (``_repr_png_``), small HTML tables, and a docstring on every public class."""

from __future__ import annotations

import io

import numpy as np
from PIL import Image

import spherebody as sb


def test_a_state_shows_as_its_picture(body):
    pose = body.pose()
    pose.set("l_knee", flexion_deg=60)
    state = body.forward(pose)
    assert repr(state) == "<spherebody.State of 'default-male': 20 segments, 309 spheres (full)>"
    img = np.asarray(Image.open(io.BytesIO(state._repr_png_())).convert("RGB"))
    assert img.shape == (480, 360, 3)
    body_px = img.max(-1) > 100  # light body on the dark background
    assert 0.05 < body_px.mean() < 0.5 and body_px[:, :40].sum() == 0  # framed: the body in the middle
    assert state._repr_html_().startswith('<figure style="margin:0"><img src="data:image/png;base64,')


def test_motions_and_contacts_show_as_tables(body):
    q = np.tile([1.0, 0, 0, 0], (3, body.n_joints, 1))
    m = sb.Motion(body, q, frame_time_s=0.1)
    assert repr(m) == "<spherebody.Motion on 'default-male': 3 frames at 0.1000 s (0.30 s)>"
    assert "<th style='text-align:left'>duration</th><td>0.30 s</td>" in m._repr_html_()
    mc = sb.contacts_over_motion(body, q)
    assert repr(mc) == "<spherebody.MotionContacts: 3 frames, 0 with contacts, 0 events>" and "no contacts" in mc._repr_html_()
    c = sb.contacts(body.forward(body.pose()))
    assert repr(c) == f"<spherebody.Contacts: {len(c)} contacts>"


def test_every_public_class_has_a_docstring():
    for name in ("Body", "Pose", "State", "Camera", "Motion", "Environment", "Contacts", "MotionContacts", "Score", "Capture", "Animation"):
        doc = getattr(sb, name).__doc__ or ""
        assert len(doc.split()) >= 6, name
