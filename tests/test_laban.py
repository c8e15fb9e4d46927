"""Labanotation scores from Python and the command line: the corpus's MAE and
LabanotationSuite scores read, listed and converted; bad files refused on one line."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import spherebody as sb
from conftest import corpus_dir

C = corpus_dir()
CLAP = C / "bvh" / "mae_clap" / "clap.laban"
WAVE = C / "bvh" / "mae_wave" / "wave.laban"
MS = sorted((C / "laban" / "microsoft").glob("*.json"))
CLI = [sys.executable, "-m", "spherebody.cli", "laban"]


def test_the_clap_score_reads_as_notated():
    s = sb.Score.load(CLAP)
    assert (s.title, s.measures, s.beats_per_measure, s.beat_duration_s) == ("Clap", 4, 5, 0.2)
    m = s.movements()
    forearms = [x for x in m if x["part"] == "lower_arm" and x["measure"] >= 1]
    assert {x["side"] for x in forearms} == {"left", "right"}
    assert all((x["horizontal"], x["level"]) == ("forward", "middle") for x in forearms)
    # the clap: both forearms arrive forward at about 1.58 s
    assert max(x["end_s"] for x in forearms) == pytest.approx(1.58)
    assert "right lower arm" in s.text() and "start position" in s.text()


def test_every_corpus_score_reads_and_converts_both_ways(tmp_path):
    assert len(MS) == 92
    for path in [CLAP, WAVE, *MS]:
        s = sb.Score.load(path)
        # MAE XML holds every score; the LabanotationSuite's keyframes hold its own
        for fmt in ("laban", "json") if path.suffix == ".json" else ("laban",):
            text, lost = s.to_text(fmt)
            assert lost == []
            again = sb.Score.from_text(text, format=fmt, origin=f"{path.name}.{fmt}")
            assert again.movements() == s.movements() and again.duration_s == s.duration_s, path.name
        if path.suffix == ".laban":
            gesture = sb.Score.from_text(s.to_text("json")[0], format="json")
            # its last keyframe is where the score's last symbol ends
            last = max(x["end_s"] for x in s.movements())
            assert max(x["end_s"] for x in gesture.movements()) == pytest.approx(last)


def test_the_command_lists_and_converts(tmp_path):
    r = subprocess.run([*CLI, str(WAVE)], capture_output=True, text=True)
    assert r.returncode == 0 and "right arm" in r.stdout and "forward middle" in r.stdout
    out = tmp_path / "wave.json"
    r = subprocess.run([*CLI, str(WAVE), "--convert", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    g = sb.Score.load(out)
    # a whole arm written as both of its segments, forward middle at the end
    last = {x["part"]: x for x in g.movements() if x["side"] == "right"}
    assert (last["upper_arm"]["horizontal"], last["lower_arm"]["horizontal"]) == ("right-forward", "right-forward")
    r = subprocess.run([*CLI, str(C / "laban" / "microsoft" / "wave_happily.json")], capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.count("warning:") == 2 and "Position8" in r.stdout


@pytest.mark.parametrize(
    "name, text, expected",
    [
        ("bad.laban", CLAP.read_text().replace("<laban:horizontal>forward<", "<laban:horizontal>up<"), "bad.laban:"),
        ("bad.laban", "<score><staff>", "not well-formed"),
        ("bad.json", '{"g": {"Position0": {"start time": ["1"]}}}', 'missing "head"'),
        ("bad.json", "[1, 2", "not JSON"),
    ],
)
def test_bad_scores_are_one_line_errors(tmp_path, name, text, expected):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(sb.ParseError, match=expected):
        sb.Score.load(path)
    r = subprocess.run([*CLI, str(path)], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert expected in r.stderr


def test_outputs_are_atomic_and_never_an_input(tmp_path):
    src = tmp_path / "clap.laban"
    src.write_text(CLAP.read_text())
    r = subprocess.run([*CLI, str(src), "-o", str(src)], capture_output=True, text=True)
    assert r.returncode == 2 and "also an input" in r.stderr and src.read_text() == CLAP.read_text()
    with pytest.raises(sb.ArgumentError, match=r"\.laban or \.xml"):
        sb.Score.load(tmp_path / "clap.txt")
    assert sb.Score.load(CLAP).save(tmp_path / "out.laban") == []
    assert (tmp_path / "out.laban").read_text() == CLAP.read_text()
    assert not list(tmp_path.glob(".*tmp*"))


def test_a_score_performed_reaches_its_directions_inside_the_stops_and_out_of_itself():
    body = sb.Body.default()
    for path in (CLAP, C / "laban" / "microsoft" / "bad.json"):
        p = sb.Score.load(path).perform(body, fps=30)
        n = p["rotations_wxyz"].shape[0]
        assert p["rotations_wxyz"].shape == (n, len(body.joint_names), 4)
        assert p["translations"].shape == (n, len(body.joint_names), 3)
        errors = np.array([c["error_deg"] for c in p["checks"]])
        assert len(errors) == sum(1 for m in sb.Score.load(path).movements() if m["symbol"] == "direction")
        assert np.median(errors) < 1.0
        rows = sb.contacts_over_motion(body, p["rotations_wxyz"], translations=p["translations"], frame_time_s=p["frame_time_s"]).rows()
        own = np.asarray(rows["sphere_b"]) >= 0
        deep = (np.asarray(rows["kind"]) == "overlap") & own & (np.asarray(rows["distance_m"]) < -0.015)
        assert not deep.any()
    # the clap's forearms meet forward as notated
    clap = sb.Score.load(CLAP).perform(body)
    assert all(c["error_deg"] < 10 for c in clap["checks"] if c["part"] == "lower_arm")


def test_a_bad_frame_rate_is_refused():
    with pytest.raises(sb.ArgumentError, match="fps"):
        sb.Score.load(CLAP).perform(sb.Body.default(), fps=0)


def test_a_performance_transcribes_back_to_its_score():
    body = sb.Body.default()
    for path in (CLAP, WAVE, C / "laban" / "microsoft" / "hello.json"):
        score = sb.Score.load(path)
        take = sb.laban.perform(score, body)
        back, angles = sb.laban.transcribe_take(take, like=score)
        a = score.agreement(back)
        assert (a["matched"], a["missing"], a["extra"]) == (a["symbols"], [], []), path.name
        assert max(angles) < 22.5  # every symbol written is the part's nearest direction
    # without a staff to follow, a LabanotationSuite gesture's keyframes
    gesture, _ = sb.transcribe(body, take.rotations_wxyz, frame_time_s=take.frame_time_s)
    assert {c["part"] for c in gesture.columns()} >= {"head", "upper_arm", "lower_arm"}


def test_a_capture_is_transcribed_with_its_agreement_reported(tmp_path):
    out = tmp_path / "ah.laban"
    take = C / "bvh" / "mae_clap" / "ah_clap1.bvh"
    r = subprocess.run([*CLI[:-1], "transcribe", str(take), "--like", str(CLAP), "-o", str(out), "--draw", str(tmp_path / "ah.svg")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "agreement with clap.laban" in r.stdout
    back = sb.Score.load(out)
    forearms = [m for m in back.movements() if m["part"] == "lower_arm" and m["measure"] > 0]
    # the performer's forearms move forward for the clap, within a beat of 1.58 s
    assert any(m["horizontal"].startswith("forward") or m["horizontal"] == "forward" for m in forearms)
    assert (tmp_path / "ah.svg").read_text().startswith("<svg")


def test_the_score_is_drawn_as_a_staff():
    svg = sb.Score.load(CLAP).svg()
    assert svg.startswith("<svg") and svg.count('class="symbol"') == len(sb.Score.load(CLAP).movements())
    assert "right lower arm" in svg and 'fill="black"' in svg  # the columns named, low symbols filled


def test_the_command_performs_a_score_to_a_motion_and_refuses_what_it_cannot_write(tmp_path):
    motion = tmp_path / "clap.json"
    r = subprocess.run([*CLI, str(CLAP), "-o", str(motion)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    m = sb.Motion.load(sb.Body.default(), motion)
    assert m.n_frames == 151 and m.frame_time_s == pytest.approx(1 / 30)
    r = subprocess.run([*CLI, str(CLAP), "-o", str(tmp_path / "clap.gif")], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "clap.gif" in r.stderr
    r = subprocess.run([*CLI[:-1], "transcribe", str(CLAP), "-o", str(tmp_path / "x.txt")], capture_output=True, text=True)
    assert r.returncode == 2 and "score file" in r.stderr


@pytest.mark.parametrize("name", ["clap", "wave"])
def test_against_the_performers_the_movement_is_human_and_transcription_sees_them(name):
    from spherebody.laban_figures import performers

    takes = sorted((C / "bvh" / f"mae_{name}").glob("*.bvh"))
    assert len(takes) == 5
    r = performers(C / "bvh" / f"mae_{name}" / f"{name}.laban", takes)
    n, g = r["nominal_deg"], r["generated_deg"]
    # measured: claps 100 % within 45° (median 17.8°), waves 93 % (20.1°), both ways
    assert np.mean(g <= 45) >= np.mean(n <= 45) >= (1.0 if name == "clap" else 0.9)
    assert np.median(g) <= np.median(n) + 0.5
    assert len(r["class_nearest"]) >= 5 and np.mean(r["class_nearest"]) >= 0.95
    # measured: 80 % of the transcribed symbols end within a beat of where the part settles
    assert np.mean(r["settle_beats"] <= 1.0) >= 0.75
    assert sum(a["matched"] for a in r["agreement"]) >= 4


def test_an_arm_moving_across_the_chest_goes_round_it():
    import json

    def key(ms, rf, _, ru):
        return {"start time": [str(ms)], "duration": ["0"], "head": ["Forward", "Normal"], "right elbow": list(ru), "right wrist": list(rf),
                "left elbow": ["Place", "Low"], "left wrist": ["Place", "Low"], "rotation": ["ToRight", "0"]}
    gesture = {"across": {
        "Position0": key(1, ("Place", "Low"), None, ("Place", "Low")),
        "Position1": key(1500, ("Left", "Low"), None, ("Left", "Low")),
    }}
    score = sb.Score.from_text(json.dumps(gesture), format="json")
    body = sb.Body.default()
    p = score.perform(body)
    rows = sb.contacts_over_motion(body, p["rotations_wxyz"], translations=p["translations"], frame_time_s=p["frame_time_s"]).rows()
    own = np.asarray(rows["sphere_b"]) >= 0
    assert not ((np.asarray(rows["kind"]) == "overlap") & own & (np.asarray(rows["distance_m"]) < -0.015)).any()
    # the right arm notated to the left low, through the body: it goes round in front of it
    d = sb.laban.part_directions(body, p["rotations_wxyz"], translations=p["translations"], parts=[("arm", "right")])[:, 0]
    assert p["untangled_frames"] > 0
    assert d[-1, 1] > 0.3 and d[-1, 0] > 0.3  # across to the left, in front
    free = sb.Score.from_text(json.dumps(gesture), format="json").perform(body, untangle=False)
    through = sb.laban.part_directions(body, free["rotations_wxyz"], parts=[("arm", "right")])[:, 0]
    assert through[-1, 0] < d[-1, 0] - 0.2  # without the monitor's collision check it would be in the body


def test_a_score_is_a_take_for_every_command(tmp_path):
    bad = C / "laban" / "microsoft" / "bad.json"
    run = lambda *a: subprocess.run([sys.executable, "-m", "spherebody.cli", *map(str, a)], capture_output=True, text=True)
    r = run("capture", CLAP)
    assert r.returncode == 0 and "a Labanotation score" in r.stdout and "100% reached within 10°" in r.stdout, r.stderr
    r = run("contacts", bad)
    assert r.returncode == 0 and "first contact: left hand / right hand" in r.stdout, r.stderr
    r = run("angles", bad, "-o", tmp_path / "bad.csv")
    assert r.returncode == 0, r.stderr
    # the viewer's scene of a performed score carries its staff
    from spherebody.viewer import scene_of

    scene = scene_of([CLAP])
    assert scene.score_svg is not None and scene.score_svg.startswith("<svg")
    # a motion JSON is still a motion, not a score
    motion = tmp_path / "clap.json"
    assert run("laban", CLAP, "-o", motion).returncode == 0
    assert not sb.takes.is_score(motion) and sb.takes.is_score(bad) and sb.takes.is_score(CLAP)


def test_a_score_to_video_in_real_time_or_slower(tmp_path):
    av = pytest.importorskip("av")
    frames = {}
    for slow in (1, 2):
        out = tmp_path / f"clap{slow}.mp4"
        r = subprocess.run([*CLI, str(CLAP), "-o", str(out), "--slow", str(slow), "--size", "160x120"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        with av.open(str(out)) as f:
            frames[slow] = sum(1 for _ in f.decode(video=0))
        assert (tmp_path / f"clap{slow}.contacts.txt").exists()
    # twice as slow: twice the frames at the same rate (interpolated)
    assert frames[2] == pytest.approx(2 * frames[1], abs=2) and frames[1] == 151
