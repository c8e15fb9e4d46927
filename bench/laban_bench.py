"""Labanotation (issue 24), the figures it is judged by, on the corpus:

1. the pipeline is exact: every corpus score (2 MAE + 92 LabanotationSuite) performed by
   the default body; at each direction symbol's end, the part within 10° of the nominal
   direction; joints outside their stops; frames with a self-overlap deeper than 15 mm;
   the time to perform all of them (median of 3);
2. score → movement → score: each performance transcribed on its score's staff, and the
   scores that come back identical (symbols, and timing to a beat);
3. against the performers (MAE claps and waves, five each): the performers' parts within
   45° of the score's nominal directions, and of the generated movement; the performer's
   nearest direction class being the score's; each capture transcribed: its symbols the
   class nearest the performer's part at their end, ending within a beat of where the part
   settles, and the agreement with the hand-written score.

    make bench        (or: .venv/bin/python bench/laban_bench.py)
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import spherebody as sb  # noqa: E402
from conftest import corpus_dir  # noqa: E402
from spherebody.contact_measures import self_overlap_frames  # noqa: E402
from spherebody.laban_figures import performers  # noqa: E402

C = corpus_dir()
SCORES = [C / "bvh" / "mae_clap" / "clap.laban", C / "bvh" / "mae_wave" / "wave.laban", *sorted((C / "laban" / "microsoft").glob("*.json"))]


def pipeline(body: sb.Body) -> None:
    scores = [sb.Score.load(p) for p in SCORES]
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        runs = [s.perform(body) for s in scores]
        times.append(time.perf_counter() - t0)
    errors = np.array([c["error_deg"] for p in runs for c in p["checks"]])
    stops = overlapping = identical = 0
    symbols = matched = 0
    for s, p in zip(scores, runs):
        q = p["rotations_wxyz"]
        clamped, _ = body.clamp_to_stops(q)
        stops += int((np.abs((clamped * q).sum(-1)) < np.cos(0.5e-4)).any(axis=1).sum())  # frames a joint is 1e-4 rad past a stop
        motion = sb.contacts_over_motion(body, q, translations=p["translations"], frame_time_s=p["frame_time_s"])
        overlapping += int(self_overlap_frames(motion).sum())
        back, _ = sb.transcribe(body, q, translations=p["translations"], frame_time_s=p["frame_time_s"], like=s)
        a = s.agreement(back)
        symbols, matched = symbols + a["symbols"], matched + a["matched"]
        identical += a["matched"] == a["symbols"] and not a["extra"]
    n_frames = sum(len(p["rotations_wxyz"]) for p in runs)
    print(f"pipeline: {len(scores)} scores, {len(errors)} direction symbols, {n_frames} frames performed in {statistics.median(times):.2f} s (median of 3)")
    print(f"  within 10° of the nominal direction at the symbol's end: {np.mean(errors <= 10):.1%} (median {np.median(errors):.1f}°, 95th {np.percentile(errors, 95):.1f}°, max {errors.max():.1f}°)")
    print(f"  frames with a joint past its stops: {stops}; frames with a self-overlap deeper than 15 mm: {overlapping}")
    print(f"score → movement → score: {identical} of {len(scores)} scores identical; {matched} of {symbols} symbols")


def against_performers(body: sb.Body) -> None:
    for name in ("clap", "wave"):
        takes = sorted((C / "bvh" / f"mae_{name}").glob("*.bvh"))
        r = performers(C / "bvh" / f"mae_{name}" / f"{name}.laban", takes, body)
        n, g = r["nominal_deg"], r["generated_deg"]
        print(f"{name}s ({len(takes)} performers, {len(n)} symbol instances):")
        print(f"  performers within 45° of the nominal direction: {np.mean(n <= 45):.0%} (median {np.median(n):.1f}°)")
        print(f"  performers within 45° of the generated movement: {np.mean(g <= 45):.0%} (median {np.median(g):.1f}°)")
        print(f"  performer's nearest direction is the score's: {np.mean(r['nominal_class']):.0%}")
        c, s = r["class_nearest"], r["settle_beats"]
        print(f"  transcribed symbols: {len(c)}; the class nearest the performer's part at their end: {np.mean(c):.0%}; "
              f"ending within a beat of where the part settles: {np.mean(s <= 1.0):.0%} (median {np.median(s):.2f} beats)")
        a = r["agreement"]
        print(f"  agreement with the hand-written score: {sum(x['matched'] for x in a)} of {sum(x['symbols'] for x in a)} symbols "
              "(per performer: " + ", ".join(f"{x['matched']}/{x['symbols']}" for x in a) + ")")


def main() -> None:
    body = sb.Body.default()
    pipeline(body)
    against_performers(body)


if __name__ == "__main__":
    main()
