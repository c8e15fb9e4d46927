"""A slow, obviously-right numpy renderer to check the fast one: every sample ray is tested
against every sphere (ray–sphere intersection), supersampled where anti-aliasing is asked."""

from __future__ import annotations

import numpy as np

LIGHT = np.array([-0.4, -0.6, -1.0]) / np.linalg.norm([-0.4, -0.6, -1.0])


def camera_frame(eye, target, up=(0.0, 0.0, 1.0)):
    """World → camera (x right, y down, z forward), written independently of the core."""
    eye, target, up = map(np.asarray, (eye, target, up))
    f = (target - eye) / np.linalg.norm(target - eye)
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    d = np.cross(f, r)
    R = np.stack([r, d, f])
    return R, -R @ eye


class View:
    def __init__(self, eye, target, w, h, *, ortho_height=None, fov_deg=None):
        self.R, self.t = camera_frame(eye, target)
        self.w, self.h, self.ortho_height, self.fov_deg = w, h, ortho_height, fov_deg

    def rays(self, u, v):
        """Ray origins and unit directions (camera frame) through pixel points (u, v)."""
        w, h = self.w, self.h
        if self.ortho_height is not None:
            s = h / self.ortho_height
            o = np.stack([(u - w / 2) / s, (v - h / 2) / s, np.zeros_like(u)], -1)
            return o, np.broadcast_to([0.0, 0.0, 1.0], o.shape)
        f = 0.5 * h / np.tan(np.radians(self.fov_deg) / 2)
        d = np.stack([(u - w / 2) / f, (v - h / 2) / f, np.ones_like(u)], -1)
        return np.zeros_like(d), d / np.linalg.norm(d, axis=-1, keepdims=True)

    def hits(self, spheres, u, v):
        """Per sample and sphere: the depth (camera z) of the first hit, inf for a miss."""
        c = spheres[:, :3] @ self.R.T + self.t
        r = spheres[:, 3]
        o, d = self.rays(u, v)
        oc = c[None] - o[..., None, :]
        b = np.einsum("...i,...ki->...k", d, oc)
        disc = b**2 - (np.sum(oc**2, -1) - r**2)
        tt = b - np.sqrt(np.maximum(disc, 0.0))
        depth = o[..., None, 2] + tt * d[..., None, 2]
        return np.where(disc >= 0, depth, np.inf), c, o, d, tt

    def cue(self, spheres, z, near_far=(1.0, 0.35)):
        c = spheres[:, :3] @ self.R.T + self.t
        zn, zf = np.min(c[:, 2] - spheres[:, 3]), np.max(c[:, 2] + spheres[:, 3])
        return near_far[0] + (near_far[1] - near_far[0]) * np.clip((z - zn) / (zf - zn), 0, 1)


def render(view: View, spheres: np.ndarray, mode: str, samples: int = 1) -> np.ndarray:
    """Grey levels 0..255 (float) of "exact", "disks", "antialiased" or "shaded"."""
    n = samples
    v, u = np.mgrid[0 : view.h * n, 0 : view.w * n]
    u, v = (u + 0.5) / n, (v + 0.5) / n
    depth, c, o, d, tt = view.hits(spheres, u, v)
    if mode == "disks":
        depth = np.where(np.isfinite(depth), (c[:, 2] - spheres[:, 3]), np.inf)
    k = np.argmin(depth, -1)
    front = np.take_along_axis(depth, k[..., None], -1)[..., 0]
    g = view.cue(spheres, front)
    if mode == "shaded":
        t = np.take_along_axis(tt, k[..., None], -1)
        p = o + t * d
        normal = (p - c[k]) / spheres[k, 3][..., None]
        g = (0.25 + 0.75 * np.maximum(normal @ LIGHT, 0.0)) * (0.6 + 0.4 * g)
    grey = np.where(np.isfinite(front), np.clip(g, 0, 1) * 255.0, 0.0)
    return grey.reshape(view.h, n, view.w, n).mean(axis=(1, 3))


def front_ids(view: View, spheres: np.ndarray):
    """Per pixel centre: the nearest sphere's index (−1 for none) and its depth."""
    v, u = np.mgrid[0 : view.h, 0 : view.w] + 0.5
    depth = view.hits(spheres, u, v)[0]
    k = np.argmin(depth, -1)
    front = np.take_along_axis(depth, k[..., None], -1)[..., 0]
    return np.where(np.isfinite(front), k, -1), front


def circles(view: View, spheres: np.ndarray) -> np.ndarray:
    """Orthographic circles: one-pixel rings, brightness by the centre's depth, brightest wins."""
    c = spheres[:, :3] @ view.R.T + view.t
    s = view.h / view.ortho_height
    v, u = np.mgrid[0 : view.h, 0 : view.w] + 0.5
    cu, cv = c[:, 0] * s + view.w / 2, c[:, 1] * s + view.h / 2
    dist = np.hypot(u[..., None] - cu, v[..., None] - cv) - spheres[:, 3] * s
    level = np.clip(1.0 - np.abs(dist), 0, 1) * view.cue(spheres, c[:, 2])
    return np.round(level.max(-1) * 255.0)
