"""ASF/AMC import on the CMU corpus, and the cross-format check: pirouette.amc and
pirouette.bvh are the same take, so the limbs must point the same way in both worlds."""

from __future__ import annotations

import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import spherebody as sb
from conftest import corpus_dir

CORPUS = corpus_dir()
assert CORPUS.is_dir(), f"the shared corpus is missing at {CORPUS} (set SPHEREBODY_CORPUS)"
ASF = CORPUS / "asfamc"
TAKES = [("pirouette.asf", "pirouette.amc", 591), ("charleston.asf", "charleston1.amc", 506), ("backflip.asf", "backflip.amc", 247)]
BIN = Path(sys.executable).parent / "spherebody"


@pytest.mark.parametrize("asf,amc,frames", TAKES)
def test_every_take_imports_with_its_counts(asf, amc, frames):
    a = sb.Animation.load_asf_amc(ASF / asf, ASF / amc)
    bones = len(re.findall(r"^\s*begin\s*$", (ASF / asf).read_text(), flags=re.M)) - 1  # less :hierarchy's
    assert a.n_joints == bones + 1 == 31  # the root and the bones
    frame_lines = [l for l in (ASF / amc).read_text().splitlines() if l.strip().isdigit()]
    assert a.n_frames == len(frame_lines) == frames
    assert a.frame_time_s == pytest.approx(1 / 120)
    assert a.metres_per_unit == pytest.approx(0.0254 / 0.45)
    p = a.positions()
    assert np.all(np.isfinite(p))
    height = np.ptp(p[:, :, 1], axis=1)  # y is up in CMU's world
    assert 0.8 < np.median(height) < 2.0, "a person-sized skeleton in metres"


# (AMC start, AMC end), (BVH start, BVH end); "END:x" is the end site after joint x.
LIMBS = {
    "left thigh": (("lfemur", "ltibia"), ("lthigh", "lshin")),
    "right thigh": (("rfemur", "rtibia"), ("rthigh", "rshin")),
    "left shin": (("ltibia", "lfoot"), ("lshin", "lfoot")),
    "right shin": (("rtibia", "rfoot"), ("rshin", "rfoot")),
    "left upper arm": (("lhumerus", "lradius"), ("lshldr", "lforearm")),
    "right upper arm": (("rhumerus", "rradius"), ("rshldr", "rforearm")),
    "spine": (("root", "lowerneck"), ("hip", "neck")),
    "left foot": (("lfoot", "END:ltoes"), ("lfoot", "END:lfoot")),
    "right foot": (("rfoot", "END:rtoes"), ("rfoot", "END:rfoot")),
}


def _column(anim: sb.Animation, name: str) -> int:
    if name.startswith("END:"):
        j = anim.joint_names.index(name[4:])
        return anim.n_joints + [e[0] for e in anim.end_sites].index(j)
    return anim.joint_names.index(name)


def test_pirouette_limbs_point_the_same_way_in_amc_and_bvh():
    amc = sb.Animation.load_asf_amc(ASF / "pirouette.asf", ASF / "pirouette.amc")
    bvh = sb.Animation.load_bvh(CORPUS / "bvh" / "pirouette.bvh")
    pa, pb = amc.positions(), bvh.positions()
    n = min(len(pa), len(pb))
    report = {}
    for limb, ((a0, a1), (b0, b1)) in LIMBS.items():
        da = pa[:n, _column(amc, a1)] - pa[:n, _column(amc, a0)]
        db = pb[:n, _column(bvh, b1)] - pb[:n, _column(bvh, b0)]
        cos = np.sum(da * db, 1) / (np.linalg.norm(da, axis=1) * np.linalg.norm(db, axis=1))
        angle = np.degrees(np.arccos(np.clip(cos, -1, 1)))[5:]  # frame n with frame n, skip 5
        report[limb] = (np.median(angle), np.percentile(angle, 95))
    for limb, (median, p95) in report.items():
        if "foot" in limb:
            assert median <= 12, report
        else:
            assert median <= 10 and p95 <= 15, report


ASF_TEXT = (ASF / "pirouette.asf").read_text()
AMC_HEAD = ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 17 0 0 0 0\n"

BAD = {
    "unknown bone": (ASF_TEXT, AMC_HEAD + "tail 1 2 3\n", "unknown bone 'tail'"),
    "value count": (ASF_TEXT, AMC_HEAD + "lfemur 1 2\n", "bone 'lfemur': 2 values for 3 dofs"),
    "nan": (ASF_TEXT, AMC_HEAD + "ltibia nan\n", "'nan' is not a finite number"),
    "missing bone": (ASF_TEXT, AMC_HEAD, "frame 0: no values for bone"),
    "junk amc": (ASF_TEXT, "\x00\x01garbage\n", "expected a frame number"),
    "bad dof": (ASF_TEXT.replace("dof rx ry rz", "dof rx qq rz", 1), AMC_HEAD, "dof 'qq'"),
    "truncated asf": (ASF_TEXT[: ASF_TEXT.index(":hierarchy")], AMC_HEAD, "no :hierarchy"),
    "hierarchy": (ASF_TEXT.replace("lfemur ltibia", "lfemur lshin"), AMC_HEAD, "unknown bone 'lshin'"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_malformed_files_fail_fast_with_the_line(case, tmp_path):
    asf_text, amc_text, message = BAD[case]
    (tmp_path / "s.asf").write_text(asf_text)
    (tmp_path / "m.amc").write_text(amc_text)
    t0 = time.perf_counter()
    with pytest.raises(sb.ParseError, match=re.escape(message)) as e:
        sb.Animation.load_asf_amc(tmp_path / "s.asf", tmp_path / "m.amc")
    assert time.perf_counter() - t0 < 1.0
    assert re.search(r"(s\.asf|m\.amc):\d+", str(e.value)), str(e.value)
    r = subprocess.run([str(BIN), "capture", str(tmp_path / "m.amc"), "--asf", str(tmp_path / "s.asf")], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_capture_cli_reads_asf_amc():
    r = subprocess.run([str(BIN), "capture", str(ASF / "backflip.amc"), "--asf", str(ASF / "backflip.asf")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "31 joints" in r.stdout and "247 frames" in r.stdout and "120.0 Hz" in r.stdout
    r = subprocess.run([str(BIN), "capture", str(ASF / "backflip.amc")], capture_output=True, text=True)
    assert r.returncode == 2 and "--asf" in r.stderr
