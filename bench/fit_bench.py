"""Sphere decomposition against MorphIt-rs on the same meshes at equal sphere counts: the
analytic shapes (fine meshes) and a default-body segment lofted from its cross-sections.
Both fits are measured by the same evaluator (spherebody's Solid.evaluate: protrusion,
gaps, coverage, volume ratio); times are medians of a few runs, both libraries using the
machine's cores.

    make bench        (or: .venv/bin/python bench/fit_bench.py [--quick])
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

import spherebody as sb

SHAPES = ["sphere", "capsule", "ellipsoid", "box", "torus", "l_thigh", "thorax"]
COUNTS = [64, 256]


def solid(name: str) -> sb.Solid:
    if name in ("sphere", "capsule", "ellipsoid", "box", "torus"):
        return sb.Solid.analytic(name)
    return sb.Solid.body_segment(name)


def median_s(fn, repeats: int):
    out, times = None, []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def row(label: str, ms: float, m: dict, ratio: str) -> str:
    return (
        f"{label:<22} {m['spheres']:>5} {ms:>9.1f} {ratio:>8} {m['protrusion_max_m'] * 1e3:>9.2f} {m['gap_max_m'] * 1e3:>8.2f}"
        f" {m['surface_gap_p95_m'] * 1e3:>8.2f} {m['coverage']:>8.4f} {m['volume_ratio']:>7.3f}"
    )


def main() -> None:
    quick = "--quick" in sys.argv
    try:
        import morphit_rs as mi
    except ImportError:
        mi = None
        print("morphit-rs is not installed (make bench installs it): spherebody only")
    print(f"{'mesh / fitter':<22} {'n':>5} {'ms':>9} {'speedup':>8} {'prot mm':>9} {'gap mm':>8} {'p95 mm':>8} {'coverage':>8} {'vol':>7}")
    for name in SHAPES[:3] if quick else SHAPES:
        s = solid(name)
        for n in COUNTS:
            ours_s, (c, r, eps) = median_s(lambda: s.fit(spheres=n), 1 if quick else 3)
            ours = s.evaluate(c, r)
            if mi is not None:
                mesh = mi.Mesh.from_arrays(s.vertices, s.triangles.astype(np.uint32))
                cfg = mi.Config.preset("MorphIt-B", num_spheres=n, seed=0)
                theirs_s, res = median_s(lambda: mi.pack(mesh, cfg), 1)
                theirs = s.evaluate(res.centers, res.radii)
                print(row(f"{name} morphit-rs", theirs_s * 1e3, theirs, ""))
                print(row(f"{name} spherebody", ours_s * 1e3, ours, f"{theirs_s / ours_s:.1f}x"))
            else:
                print(row(f"{name} spherebody", ours_s * 1e3, ours, ""))
    # The default body rebuild (both levels, one sex) from the anthropometric data.
    t, body = median_s(lambda: sb.Body.default(rebuild=True), 3)
    counts = ", ".join(f"{lv} {len(body.spheres(lv)['radius'])}" for lv in body.level_names)
    print(f"default body rebuild: {t * 1e3:.0f} ms ({counts})")


if __name__ == "__main__":
    main()
