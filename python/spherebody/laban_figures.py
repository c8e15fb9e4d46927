"""The figures Labanotation is judged by (issue 24), measured on real performers: a score
performed by the body against each performer's capture of it, and each capture transcribed
against the hand-written score. ``bench/laban_bench.py`` prints them; the tests hold them.

Angles between a part and a direction are measured in the standard cross of the body the
capture is retargeted onto (``part_directions``: forward where its pelvis faces); a
performer's part is taken at its best frame within one beat of the symbol's end (the
performers are not on the beat), the generated part at the symbol's end."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._core import Body, Score, nearest_direction, part_directions, transcribe
from .takes import on_body


def _angles(d: np.ndarray, v) -> np.ndarray:
    return np.degrees(np.arccos(np.clip(d @ np.asarray(v, float), -1.0, 1.0)))


def performers(score_path: str | Path, takes: list[str | Path], body: Body | None = None) -> dict:
    """Per symbol and performer: the angle from the performer's part to the score's nominal
    direction and to the generated part, and whether the performer's nearest class is the
    score's; per transcribed symbol: whether its class is the nearest to the performer's
    part at its end, and how many beats its end is from where the part settles; the
    agreement of each transcription with the score."""
    body = body or Body.default()
    score = Score.load(score_path)
    perf = score.perform(body)
    checks = perf["checks"]
    parts = sorted({(c["part"], c["side"]) for c in checks}, key=str)
    beat = score.beat_duration_s
    nominal, generated, nominal_class, classes, settle, agree = [], [], [], [], [], []
    written = [(m.get("horizontal"), m.get("level")) for m in score.movements()]  # by movement index
    for path in takes:
        take = on_body(Path(path), body)
        d = part_directions(take.body, take.rotations_wxyz, translations=take.translations, parts=parts)
        t = np.arange(len(d)) * take.frame_time_s
        for c in checks:
            k = parts.index((c["part"], c["side"]))
            near = np.abs(t - c["time_s"]) <= beat + 1e-9
            to_nominal = _angles(d[near, k], c["nominal"])
            nominal.append(to_nominal.min())
            generated.append(_angles(d[near, k], c["achieved"]).min())
            best = nearest_direction(d[near, k][[int(np.argmin(to_nominal))]])[0]
            nominal_class.append((best[0], best[1]) == written[c["movement"]])
        back, _ = transcribe(take.body, take.rotations_wxyz, translations=take.translations, frame_time_s=take.frame_time_s, like=score, title=Path(path).stem)
        moved = [m for m in back.movements() if m["symbol"] == "direction" and m["measure"] > 0]
        if moved:
            frames = np.minimum(np.round(np.array([m["end_s"] for m in moved]) / take.frame_time_s).astype(int), len(d) - 1)
            at = np.array([d[f, parts.index((m["part"], m["side"]))] for f, m in zip(frames, moved)])
            seen = nearest_direction(at)
            classes += [(s[0], s[1]) == (m["horizontal"], m["level"]) for s, m in zip(seen, moved)]
            # where the part settles, from the capture itself (unsmoothed): the frame of
            # least angular speed within two beats of the symbol's end — it comes to rest
            # there, or slows most before flowing into its next movement
            step = np.degrees(np.arccos(np.clip((d[1:] * d[:-1]).sum(-1), -1.0, 1.0))) / take.frame_time_s
            speed = np.vstack([step[:1], step])  # (N, P): degrees a second
            reach = int(round(2 * beat / take.frame_time_s))
            for f, m in zip(frames, moved):
                k = parts.index((m["part"], m["side"]))
                lo, hi = max(0, f - reach), min(len(d), f + reach + 1)
                settle.append(abs(lo + int(np.argmin(speed[lo:hi, k])) - f) * take.frame_time_s / beat)
        agree.append(score.agreement(back))
    return {
        "nominal_deg": np.array(nominal), "generated_deg": np.array(generated), "nominal_class": np.array(nominal_class, bool),
        "class_nearest": np.array(classes, bool), "settle_beats": np.array(settle), "agreement": agree,
    }
