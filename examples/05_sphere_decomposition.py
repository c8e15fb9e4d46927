"""Spheres from cross-sections or a mesh, within a tolerance, with the quality measures; the
default body's segments come from the same algorithm, and the body goes to MuJoCo.

Run: .venv/bin/python examples/05_sphere_decomposition.py
"""

import numpy as np

import spherebody as sb

# Three digitised outlines of a skull-like dome (as from two x-rays), ending in the crown.
t = np.linspace(0, 2 * np.pi, 24, endpoint=False)[:, None]
ring = lambda z, a, b: np.hstack([a * np.cos(t), b * np.sin(t), np.full_like(t, z)])
skull = sb.Solid.from_sections([ring(0.00, 0.085, 0.070), ring(0.06, 0.095, 0.078), ring(0.12, 0.075, 0.062), [[0.0, 0.0, 0.16]]])
fit = sb.fit_spheres(skull, tolerance=0.004, min_radius=0.005)
print(fit.summary())  # the flat base's sharp rim wants spheres under 5 mm: the miss is reported
print(sb.fit_spheres(skull, tolerance=0.004).summary())

# The same measures for any sphere set, e.g. a single sphere.
print(skull.evaluate(np.array([[0.0, 0.0, 0.07]]), np.array([0.09])))

# A fixed budget of spheres instead of a tolerance: a body segment at 32 spheres.
thigh = sb.Solid.body_segment("l_thigh")
centers, radii, tolerance = thigh.fit(spheres=32)
print(f"thigh: {len(radii)} spheres at {tolerance * 1e3:.1f} mm; coverage {thigh.evaluate(centers, radii)['coverage']:.4f}")

# The default body is this decomposition of its anthropometric sections; export it.
body = sb.Body.default()
mjcf = body.to_mjcf("coarse")
print(mjcf.splitlines()[1], "...", f"{mjcf.count('<geom')} sphere geoms")
