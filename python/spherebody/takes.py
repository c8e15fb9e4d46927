"""A take from a file, on a sphere body: the one path from a capture file (BVH, ASF/AMC),
the project's motion JSON or a Labanotation score (performed) to the per-frame inputs of
``Body.forward_batch``, shared by ``animate``, ``view``, ``export-html``, ``contacts`` and
``angles``."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ._core import Animation, Body, Capture, Error, Motion, Pose
from ._files import read_json

# Metres per BVH unit for --units (CMU's ASF unit is 0.0254 / 0.45 m; GUIDE §6).
UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001, "in": 0.0254, "cmu": 0.0254 / 0.45}


class UsageError(Exception):
    """A command-line value or input file that is not of the expected form."""


def load_animation(path: Path, asf: str | None, fps: float, *, frames_mismatch_ok: bool = False, units: str = "auto"):
    """A BVH or ASF/AMC take as an Animation, and the BVH Capture it came from (None for AMC).
    ``units`` names the BVH's length unit (``auto``: guessed from the rest skeleton)."""
    path = Path(path)
    if path.suffix.lower() == ".amc":
        if not asf:
            raise UsageError(f"{path}: an AMC motion needs its skeleton: --asf FILE.asf")
        if units != "auto":
            raise UsageError("--units applies to BVH files; an ASF states its own (:units)")
        return Animation.load_asf_amc(asf, path, fps=fps), None
    if path.suffix.lower() != ".bvh":
        raise UsageError(f"{path}: expected a .bvh file, or an .amc file with --asf")
    capture = Capture.load_bvh(path, frames_mismatch_ok=frames_mismatch_ok)
    return capture.to_animation(None if units == "auto" else UNITS[units]), capture


@dataclass
class Take:
    """A motion ready to pose: the body it poses and its per-frame inputs."""

    name: str
    body: Body
    rotations_wxyz: np.ndarray
    translations: np.ndarray | None
    frame_time_s: float
    template: Pose | None = None
    rig: str = "motion"
    scale: float = 1.0
    n_joints_in_file: int = 0
    n_frames_in_file: int = 0
    unmapped_segments: tuple[str, ...] = ()
    note: str = ""
    score: object | None = None  # the Score a performed take came from


SCORE_SUFFIXES = (".laban", ".xml")


def is_score(path: str | Path) -> bool:
    """Whether `path` is a Labanotation score: MAE XML (.laban, .xml), or a JSON file that is
    a LabanotationSuite gesture (one entry of keyframes Position0, …) rather than a
    ``spherebody.motion``."""
    path = Path(path)
    if path.suffix.lower() in SCORE_SUFFIXES:
        return True
    if path.suffix.lower() != ".json":
        return False
    try:
        head = read_json(path)
    except Error:
        return False  # the motion reader says what is wrong
    if not isinstance(head, dict) or "format" in head or len(head) != 1:
        return False
    gesture = next(iter(head.values()))
    return isinstance(gesture, dict) and any(str(k).startswith("Position") for k in gesture)


def on_body(
    path: str | Path,
    body: Body,
    *,
    asf: str | None = None,
    fps_in: float = 120.0,
    units: str = "auto",
    map_path: str | None = None,
    skeleton: bool = False,
    up: str | None = None,
    strict: bool = False,
    fit_performer: bool = False,
    sex: str = "male",
    untangle: bool = True,
) -> Take:
    """The take in `path` on `body` (retargeted by a built-in or `map_path` joint map), or on
    a sphere body built from the file's own skeleton (`skeleton`, or when no map fits and not
    `strict`). A ``spherebody.motion`` JSON file is read as it is, on `body`; a Labanotation
    score is performed by `body` (``laban.perform``). With
    `fit_performer`, the default body of `sex` is first rebuilt at the performer's size
    (``retarget.performer_body``). ``untangle=False`` keeps the overlaps the retargeted
    capture asks for (``retarget(untangle=)``)."""
    from .retarget import load_map, performer_body, retarget, skeleton_motion

    path = Path(path)
    if is_score(path):
        from .laban import perform

        return perform(path, body, untangle=untangle)
    if path.suffix.lower() == ".json":
        m = Motion.load(body, path)
        return Take(path.name, body, m.rotations_wxyz, m.translations, m.frame_time_s, m.template, n_frames_in_file=m.n_frames)
    anim, _ = load_animation(path, asf, fps_in, units=units)
    note = ""
    try:
        if skeleton:
            body, r = skeleton_motion(anim, up=up)
        else:
            mapping = load_map(map_path, body) if map_path else None
            if fit_performer:
                if strict:
                    raise UsageError("--fit-performer rebuilds the default body; it cannot resize a model file")
                body = performer_body(anim, sex=sex, mapping=mapping, up=up)
            try:
                r = retarget(body, anim, mapping=mapping, up=up, untangle=untangle)
            except ValueError as e:
                if strict or mapping or isinstance(e, Error):  # the core's errors are the file's fault
                    raise
                note = f"{path.name}: {e}; drawing the file's own skeleton as spheres (--skeleton)"
                body, r = skeleton_motion(anim, up=up)
    except ValueError as e:
        raise UsageError(str(e)) from None
    return Take(
        path.name, body, r.rotations_wxyz, r.translations, r.frame_time_s, None, r.rig, r.scale,
        anim.n_joints, anim.n_frames, tuple(r.unmapped_segments), note,
    )
