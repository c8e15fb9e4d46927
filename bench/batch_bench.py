"""Whole corpora (issue 28): the corpus's motion takes (BVH, ASF/AMC, Bandai, MAE, C3D)
repeated, each copy made distinct by a trailing newline, to at least 200 takes, measured by
``sb.batch.run`` on a Dask LocalCluster of one worker process and of two (three times each,
alternating; medians); prints the takes
per second, the speed-up of two workers over one, the per-take cost against its frames
(a least-squares line and how well it fits) and where a take's time goes.

    make bench        (or: .venv/bin/python bench/batch_bench.py [TAKES])
"""

from __future__ import annotations

import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from conftest import corpus_dir  # noqa: E402
from spherebody import batch  # noqa: E402


def corpus_copies(folder: Path, at_least: int) -> list[str]:
    takes = batch.find_takes([corpus_dir() / d for d in ("bvh", "asfamc", "bandai", "c3d")])
    out, k = [], 0
    while len(out) < at_least:
        for t in takes:
            d = folder / f"copy{k:03d}"
            d.mkdir(exist_ok=True)
            target = d / Path(t.path).name
            shutil.copyfile(t.path, target)
            with open(target, "ab") as f:
                f.write(b"\n" * (k + 1))  # distinct content: a take of its own, not a re-run
            if t.asf:
                shutil.copyfile(t.asf, d / Path(t.asf).name)
            out.append(str(target))
        k += 1
    return out


def timed(paths: list[str], workers: int) -> tuple[float, object]:
    client, cluster = batch._local_client(workers)
    try:
        client.run(lambda: __import__("spherebody.batch").batch._body("male") and None)  # warm: imports and the body
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            table = batch.run(paths, out=out, client=client)
            return time.perf_counter() - t0, table
    finally:
        client.close()
        cluster.close()


def where_the_time_goes(path: str) -> dict[str, float]:
    """One BVH take's stages, timed in this process."""
    import spherebody as sb
    from spherebody.anatomy import angles_table
    from spherebody.retarget import retarget
    from spherebody.takes import load_animation

    body = sb.Body.default()
    t = {}
    t0 = time.perf_counter()
    anim, _ = load_animation(Path(path), None, 120.0)
    t["read"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    r = retarget(body, anim)
    t["retarget (with untangling)"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    sb.contacts_over_motion(body, r.rotations_wxyz, translations=r.translations, frame_time_s=r.frame_time_s)
    t["contacts"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    body.clamp_to_stops(r.rotations_wxyz)
    angles_table(body, r.rotations_wxyz)
    t["stops and angles"] = time.perf_counter() - t0
    return t


def main() -> None:
    at_least = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    with tempfile.TemporaryDirectory() as tmp:
        paths = corpus_copies(Path(tmp), at_least)
        ones, twos = [], []
        for _ in range(3):  # alternating, medians: the machine's noise is larger than the gap
            t, table = timed(paths, 1)
            ones.append(t)
            twos.append(timed(paths, 2)[0])
        one, two = statistics.median(ones), statistics.median(twos)
        ok = table[table["status"] == "ok"]
        print(f"batch: {len(paths)} takes ({len(ok)} measured, {int(ok['frames'].sum())} frames)")
        print(f"  1 worker : {one:6.1f} s  {len(paths) / one:5.2f} takes/s   (median of {', '.join(f'{t:.1f}' for t in ones)})")
        print(f"  2 workers: {two:6.1f} s  {len(paths) / two:5.2f} takes/s   (median of {', '.join(f'{t:.1f}' for t in twos)})  speed-up {one / two:.2f}x (target >= 1.8x)")
        body = ok[ok["kind"] != "c3d"]
        x, y = body["frames"].to_numpy(float), body["seconds"].to_numpy(float)
        slope, icept = np.polyfit(x, y, 1)
        r2 = 1 - np.sum((y - (slope * x + icept)) ** 2) / np.sum((y - y.mean()) ** 2)
        print(f"  per take: {icept * 1e3:.0f} ms + {slope * 1e6:.0f} µs a frame (R² {r2:.3f} over {len(body)} body takes)")
        longest = max((p for p in paths if p.endswith(".bvh")), key=lambda p: Path(p).stat().st_size)
        stages = where_the_time_goes(longest)
        total = sum(stages.values())
        print(f"  where the time goes ({Path(longest).name}): " + ", ".join(f"{k} {100 * v / total:.0f} %" for k, v in stages.items()))


if __name__ == "__main__":
    main()
