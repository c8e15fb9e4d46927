"""Drawing the posed default body's spheres as anti-aliased, depth-ordered disks: spherebody
against skia-python, aggdraw and moderngl (llvmpipe, Mesa's CPU OpenGL) on the same spheres,
camera and image sizes, on one core (the issue's benchmark; llvmpipe rasterizing on the
calling thread, LP_NUM_THREADS=0, its fastest on one core: one rasterizer thread of its own
is slower) and on two (spherebody's picture in bands on two threads, llvmpipe on two threads,
its default here and how the GUIDE's figures were measured; skia and aggdraw draw a canvas on
one thread); then 100 bodies at 1080p and PNG encoding.

Peers have no depth buffer for disks, so they get the spheres sorted back to front (the
painter's algorithm) and a depth-cued grey per disk; moderngl draws instanced impostor quads
with a depth test and the common `clamp(r − d + 0.5)` edge. spherebody draws exact-depth disks
with exact coverage. Every method produces an RGBA array in memory; times are medians.

    make bench        (or: .venv/bin/python bench/render_bench.py [--repeats N] [--seconds S] [--cores N])
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

import spherebody as sb

SIZES = [(640, 480), (1920, 1080)]
# The targets per frame (set on the GUIDE's machine, whose best peers took 1.5 and 6.5 ms).
TARGET_MS = {(640, 480): 0.3, (1920, 1080): 1.5}


def median_ms(fn, repeats: int, seconds: float = 0.0) -> float:
    """Median of at least `repeats` frames, and of as many as fill `seconds`: every method is
    sampled over the same time, so a short stall of the machine weighs as little on a fast
    method as on a slow one."""
    fn()
    times = []
    start = time.perf_counter()
    while len(times) < repeats or time.perf_counter() - start < seconds:
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def scene(n_bodies: int, width: int, height: int):
    body = sb.Body.default()
    states = []
    for k in range(n_bodies):
        pose = body.random_pose(seed=k + 7)
        side = int(np.ceil(np.sqrt(n_bodies)))
        pose.set_translation("root", (0.0, 0.9 * (k % side - (side - 1) / 2), 0.0) if n_bodies > 1 else (0.0, 0.0, 0.0))
        pose_state = body.forward(pose)
        states.append(pose_state)
    spheres = np.concatenate([s.spheres for s in states])
    lo, hi = spheres[:, :3].min(0) - 0.15, spheres[:, :3].max(0) + 0.15
    centre = 0.5 * (lo + hi)
    extent = max(hi[2] - lo[2], (hi[1] - lo[1]) * height / width) * 1.05
    cam = sb.Camera.look_at(tuple(centre + (6.0, -2.0, 0.5)), tuple(centre), width=width, height=height, ortho_height_m=extent)
    return states, spheres, cam, extent


def projected(spheres: np.ndarray, cam: sb.Camera, height_m: float):
    """Pixel centres, pixel radii and a depth-cued grey per sphere, back to front."""
    uv = cam.project(spheres[:, :3])
    scale = cam.height / height_m
    eye_dir = np.array([6.0, -2.0, 0.5]) / np.linalg.norm([6.0, -2.0, 0.5])
    depth = -(spheres[:, :3] @ eye_dir)
    order = np.argsort(-depth, kind="stable")
    t = (depth - depth.min()) / max(np.ptp(depth), 1e-9)
    grey = 1.0 + (0.35 - 1.0) * t
    return uv[order], spheres[order, 3] * scale, grey[order], depth[order]


def bench_skia(uv, r, grey, w, h):
    import skia

    surface = skia.Surface(w, h)
    paints = [skia.Paint(AntiAlias=True, Color=skia.Color4f(g, g, g, 1.0)) for g in grey]
    items = list(zip(uv[:, 0].tolist(), uv[:, 1].tolist(), r.tolist(), paints))

    def draw():
        with surface as canvas:
            canvas.clear(skia.ColorBLACK)
            for x, y, rr, p in items:
                canvas.drawCircle(x, y, rr, p)
        return surface.toarray()

    return draw


def bench_aggdraw(uv, r, grey, w, h):
    import aggdraw

    brushes = [aggdraw.Brush((int(g * 255),) * 3) for g in grey]
    boxes = [(x - rr, y - rr, x + rr, y + rr) for (x, y), rr in zip(uv.tolist(), r.tolist())]

    def draw():
        d = aggdraw.Draw("RGBA", (w, h), (0, 0, 0, 255))
        for box, b in zip(boxes, brushes):
            d.ellipse(box, b)
        d.flush()
        return np.frombuffer(d.tobytes(), np.uint8)

    return draw


VERTEX = """
#version 330
in vec2 corner; in vec4 sphere; in float grey; in float depth;
out vec2 local; out float g; out float rad;
uniform vec2 size;
void main() {
    local = corner * (sphere.z + 1.0); g = grey; rad = sphere.z;
    vec2 p = sphere.xy + local;
    gl_Position = vec4(p.x / size.x * 2.0 - 1.0, 1.0 - p.y / size.y * 2.0, depth, 1.0);
}
"""
FRAGMENT = """
#version 330
in vec2 local; in float g; in float rad; out vec4 color;
void main() {
    float d = length(local);
    float a = clamp(rad - d + 0.5, 0.0, 1.0);
    if (a <= 0.0) discard;
    color = vec4(g * a, g * a, g * a, a);
}
"""


def bench_moderngl(uv, r, grey, depth, w, h):
    import moderngl

    ctx = moderngl.create_standalone_context(backend="egl")
    fbo = ctx.simple_framebuffer((w, h), components=4)
    fbo.use()
    prog = ctx.program(vertex_shader=VERTEX, fragment_shader=FRAGMENT)
    prog["size"].value = (w, h)
    corners = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], "f4"))
    z = 2.0 * (depth - depth.min()) / max(np.ptp(depth), 1e-9) - 1.0
    inst = np.column_stack([uv, r, np.zeros_like(r), grey, z * 0.999]).astype("f4")
    ibuf = ctx.buffer(inst)
    vao = ctx.vertex_array(prog, [(corners, "2f", "corner"), (ibuf, "4f 1f 1f/i", "sphere", "grey", "depth")])
    ctx.enable(moderngl.DEPTH_TEST | moderngl.BLEND)
    ctx.blend_func = moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA
    renderer = ctx.info["GL_RENDERER"]

    def draw():
        fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        vao.render(moderngl.TRIANGLE_STRIP, instances=len(r))
        return np.frombuffer(fbo.read(components=4), np.uint8)

    return draw, renderer


def count(n: int, word: str) -> str:
    """'1 core', '2 cores'."""
    return f"{n} {word}{'s' if n != 1 else ''}"


def display(cores: int, args: argparse.Namespace) -> None:
    """The table of one core count; llvmpipe reads its thread count (LP_NUM_THREADS, set by
    `main`: 0 for one core, the rasterizing done on the calling thread) when moderngl makes
    its context."""
    print(f"310 anti-aliased, depth-ordered spheres of the posed default body; median ms per frame ({count(cores, 'core')})")
    print(f"{'image':>10} {'method':<36} {'ms':>8} {'vs spherebody':>14}")
    for w, h in SIZES:
        states, spheres, cam, extent = scene(1, w, h)
        uv, r, grey, depth = projected(spheres, cam, extent)
        renderer, out = sb.Renderer(threads=cores), np.zeros((h, w, 4), np.uint8)
        ours = median_ms(lambda: renderer.render(states[0], cam, mode="antialiased", out=out), args.repeats, args.seconds)
        rows = [(f"spherebody ({count(cores, 'thread')}, exact)", ours)]
        for name, make in (("skia-python (painter's order)", bench_skia), ("aggdraw (painter's order)", bench_aggdraw)):
            try:
                rows.append((name, median_ms(make(uv, r, grey, w, h), args.repeats, args.seconds)))
            except ImportError as e:
                rows.append((f"{name}: not installed ({e.name})", float("nan")))
        try:
            draw, gl = bench_moderngl(uv, r, grey, depth, w, h)
            rows.append((f"moderngl on {gl.split(' (')[0]}, {count(cores, 'core')}", median_ms(draw, args.repeats, args.seconds)))
        except Exception as e:  # no GL on this machine: say so rather than fail
            rows.append((f"moderngl: unavailable ({type(e).__name__})", float("nan")))
        for name, ms in rows:
            print(f"{w}x{h:<5} {name:<36} {ms:8.3f} {ms / ours:13.1f}x")
        peers = [ms for _, ms in rows[1:] if not math.isnan(ms)]
        if peers:
            target = TARGET_MS[(w, h)]
            print(f"{w}x{h:<5} best peer / spherebody: {min(peers) / ours:.1f}x (target 5x); {ours:.3f} ms against the issue's {target} ms")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=50, help="at least this many frames per method")
    ap.add_argument("--seconds", type=float, default=0.5, help="and at least this long per method")
    ap.add_argument("--cores", type=int, help="only the display table on this many cores")
    args = ap.parse_args()
    if args.cores:
        os.environ["LP_NUM_THREADS"] = str(args.cores if args.cores > 1 else 0)
        display(args.cores, args)
        return
    os.environ["LP_NUM_THREADS"] = "0"
    display(1, args)
    # Two cores in a process of its own: llvmpipe's thread count is fixed when Mesa loads.
    sys.stdout.flush()
    print()
    subprocess.run([sys.executable, __file__, "--cores", "2", "--repeats", str(args.repeats), "--seconds", str(args.seconds)], check=True)
    print()
    states, spheres, cam, _ = scene(100, 1920, 1080)
    out = np.zeros((1080, 1920, 4), np.uint8)
    for cores in (1, 2):
        renderer = sb.Renderer(threads=cores)
        ms = median_ms(lambda: renderer.render(states, cam, mode="antialiased", out=out), max(5, args.repeats // 5))
        print(f"100 bodies ({len(spheres)} spheres) at 1920x1080, antialiased, {count(cores, 'thread')}: {ms:.2f} ms per frame")
    print("\nPNG encoding of the 1920x1080 picture (median ms)")
    enc = median_ms(lambda: sb.write_png(out), 10)
    print(f"  spherebody.write_png (fdeflate fast): {enc:8.2f}")
    try:
        import io

        from PIL import Image

        img = Image.fromarray(out)
        pil = median_ms(lambda: img.save(io.BytesIO(), format="PNG", compress_level=1), 10)
        print(f"  Pillow compress_level=1:              {pil:8.2f}  ({pil / enc:.1f}x)")
    except ImportError:
        print("  Pillow not installed")


if __name__ == "__main__":
    main()
