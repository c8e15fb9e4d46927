"""How spherebody's objects show in a notebook (Jupyter calls ``_repr_png_`` and
``_repr_html_``): a posed body as a picture, a motion and contacts as small tables."""

from __future__ import annotations

import base64
import html

from ._core import render, write_png

PICTURE = (360, 480)  # width, height of a State's picture


def state_png(state) -> bytes:
    """The posed body from the front, framed, shaded."""
    from .views import view_camera

    width, height = PICTURE
    camera = view_camera(state.spheres, "front", width=width, height=height, perspective=False)
    return write_png(render(state, camera, mode="shaded", background=(0.12, 0.12, 0.14)))  # light bodies on dark


def state_html(state) -> str:
    png = base64.b64encode(state_png(state)).decode()
    return f'<figure style="margin:0"><img src="data:image/png;base64,{png}"/><figcaption>{html.escape(repr(state))}</figcaption></figure>'


def _table(rows: list[tuple[str, object]]) -> str:
    cells = "".join(f"<tr><th style='text-align:left'>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>" for k, v in rows)
    return f"<table>{cells}</table>"


def motion_html(motion) -> str:
    n, dt = motion.n_frames, motion.frame_time_s
    moved = motion.translations is not None
    return _table([("frames", n), ("frame time", f"{dt:.4g} s ({1 / dt:.4g} Hz)"), ("duration", f"{n * dt:.2f} s"),
                   ("joints", motion.rotations_wxyz.shape[1] if n else 0), ("translations", "yes" if moved else "no")])


def contacts_html(contacts) -> str:
    text = contacts.text().strip() or "no contacts"
    return f"<pre>{html.escape(text)}</pre>"


def motion_contacts_html(mc) -> str:
    head = _table([("frames", mc.n_frames), ("frames with contacts", int((mc.counts > 0).sum())), ("events", len(mc.events()))])
    return head + f"<pre>{html.escape(mc.timeline_text().strip() or 'no contacts')}</pre>"
