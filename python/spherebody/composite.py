"""Superimposition (the seed's registration with high-speed photography): the body drawn in a
registered camera over a photograph or a video frame.

The renderer draws opaque pictures; the body's coverage (anti-aliased edges included) is
recovered exactly from two renders, over black and over white, since a pixel is
``body·α + background·(1 − α)``. All in whole-array numpy.
"""

from __future__ import annotations

import os

import numpy as np

from ._core import FileError, render


def read_image(path: str | os.PathLike[str]) -> np.ndarray:
    """The first frame of an image or video file (PNG, JPEG, MP4, …) as (H, W, 3) uint8, read
    with PyAV."""
    import av

    try:
        with av.open(os.fspath(path)) as container:
            frame = next(container.decode(video=0))
            return frame.to_ndarray(format="rgb24")
    except (av.error.FFmpegError, StopIteration, OSError) as e:
        raise FileError(f"{path}: cannot read an image: {e}") from None


def render_over(scene, camera, image: np.ndarray, **options) -> np.ndarray:
    """Draws ``scene`` with ``camera`` over ``image`` ((H, W, 3) uint8, the camera's size);
    returns (H, W, 4) uint8. ``options`` are those of ``render`` except ``background``."""
    image = np.asarray(image)
    if image.shape[:2] != (camera.height, camera.width) or image.ndim != 3 or image.shape[2] < 3:
        raise FileError(f"background image is {image.shape[1]}×{image.shape[0]}; the camera is {camera.width}×{camera.height}")
    black = render(scene, camera, background=(0.0, 0.0, 0.0), **options)[..., :3].astype(np.float32)
    white = render(scene, camera, background=(1.0, 1.0, 1.0), **options)[..., :3].astype(np.float32)
    alpha = 1.0 - (white - black).mean(axis=2, keepdims=True) / 255.0
    out = black + image[..., :3].astype(np.float32) * (1.0 - alpha)
    rgba = np.empty((camera.height, camera.width, 4), dtype=np.uint8)
    rgba[..., :3] = np.clip(np.rint(out), 0, 255)
    rgba[..., 3] = 255
    return rgba
