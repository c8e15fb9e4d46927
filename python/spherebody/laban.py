"""Labanotation from Python: a score performed as a take (`perform`), a take transcribed as
a score (`transcribe_take`). The work is the core's (``Score.perform``, ``transcribe``);
this module joins it to takes, the viewer and the video writer.

    >>> import spherebody as sb
    >>> take = sb.laban.perform("clap.laban")            # a Take: view, animate, contacts
    >>> score, angles = sb.laban.transcribe_take("ah_clap1.bvh", like=sb.Score.load("clap.laban"))
"""

from __future__ import annotations

import os
from pathlib import Path

from ._core import Body, Score, direction_vector, nearest_direction, part_directions, transcribe
from .takes import Take, UsageError, on_body

__all__ = ["perform", "transcribe_take", "load_score", "part_directions", "nearest_direction", "direction_vector", "transcribe"]


def load_score(score: Score | str | os.PathLike) -> Score:
    """A score, or one read from a file (.laban / .xml MAE XML, .json LabanotationSuite)."""
    if isinstance(score, Score):
        return score
    if not Path(score).is_file():
        raise UsageError(f"{score}: no such file")
    return Score.load(score)


def perform(score: Score | str | os.PathLike, body: Body | None = None, *, fps: float = 30.0, untangle: bool = True) -> Take:
    """The score performed by `body` (default: the default body) as a Take, its notes
    (clamped or held frames, symbols no processor performs) in `note`."""
    s = load_score(score)
    body = body or Body.default()
    p = s.perform(body, fps=fps, untangle=untangle)
    notes = list(s.warnings) + list(p["notes"])
    name = s.title or (Path(score).stem if not isinstance(score, Score) else "score")
    return Take(
        name, body, p["rotations_wxyz"], p["translations"], p["frame_time_s"], rig="labanotation",
        n_frames_in_file=len(p["rotations_wxyz"]), note="; ".join(notes), score=s,
    )


def transcribe_take(take: Take | str | os.PathLike, *, like: Score | None = None, body: Body | None = None, title: str | None = None, **take_options) -> tuple[Score, list[float]]:
    """A take (a Take, or a BVH / AMC (with asf=) / motion JSON file, retargeted onto
    `body`) transcribed on `like`'s staff, or a LabanotationSuite gesture's. Returns the
    score and per symbol the angle between the part and the direction written."""
    if not isinstance(take, Take):
        take = on_body(Path(take), body or Body.default(), **take_options)
    return transcribe(
        take.body, take.rotations_wxyz, translations=take.translations, frame_time_s=take.frame_time_s,
        like=like, title=title or take.name,
    )
