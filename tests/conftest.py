"""Shared fixtures and strategies for the Python tests."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

import spherebody as sb

sys.path.insert(0, str(Path(__file__).parent))


def corpus_dir() -> Path:
    """The shared real-data corpus: $SPHEREBODY_CORPUS, else ../shared/corpus beside the
    repository. Missing data fails the tests that need it (never a silent skip)."""
    env = os.environ.get("SPHEREBODY_CORPUS")
    return Path(env) if env else Path(__file__).resolve().parents[2] / "shared" / "corpus"

def cli(*args, timeout: float = 600, cwd=None) -> subprocess.CompletedProcess:
    """``spherebody ARGS...`` run as a user runs it, in this interpreter's environment."""
    return subprocess.run([sys.executable, "-m", "spherebody.cli", *map(str, args)], capture_output=True, text=True, timeout=timeout, cwd=cwd)


def one_line_error(r: subprocess.CompletedProcess, *words: str) -> None:
    """Bad input's contract: status 2, one line ``spherebody: error: ...`` holding each of
    ``words``, no traceback."""
    assert r.returncode == 2, (r.returncode, r.stdout[-500:], r.stderr[-2000:])
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("spherebody: error: "), r.stderr
    assert "Traceback" not in r.stderr
    for w in words:
        assert w in lines[0], lines[0]


def corpus_bvh() -> list[Path]:
    """Every BVH take of the corpus: bvh/, and the Bandai-Namco dialect (bandai/: every joint
    with six channels restating its offset), which the importer reads as Blender does."""
    c = corpus_dir()
    return sorted((c / "bvh").rglob("*.bvh")) + sorted((c / "bandai").glob("*.bvh"))


def corpus_takes() -> list[tuple[Path, Path | None]]:
    """Every motion take in the corpus: (BVH, None) and (AMC, its ASF)."""
    c = corpus_dir()
    takes = [(p, None) for p in corpus_bvh()]
    takes += [(a, c / "asfamc" / (a.stem.rstrip("0123456789") + ".asf")) for a in sorted((c / "asfamc").glob("*.amc"))]
    return takes


settings.register_profile("project", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "project"))

@pytest.fixture(scope="session")
def body() -> sb.Body:
    return sb.Body.default()


@st.composite
def random_pose(draw, body: sb.Body, *, any_reference: bool = True):
    """A random pose as arrays: rotations (J, 4), root translation, placement, twist, reference."""
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(body.n_joints, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    t = np.zeros((body.n_joints, 3))
    t[body.joint_index("root")] = rng.uniform(-2, 2, 3)
    twist = np.zeros(body.n_segments)
    for s, name in enumerate(body.segment_names):
        if body.twist(name) is not None:
            twist[s] = rng.uniform(-2, 2)
    ref = body.segment_names[rng.integers(body.n_segments)] if any_reference else body.stage
    pq = rng.normal(size=4)
    placement = np.eye(4)
    placement[:3, :3] = sb.rotation.quat_to_matrix(pq / np.linalg.norm(pq))
    placement[:3, 3] = rng.uniform(-1, 1, 3)
    return {"rotations": q, "translations": t, "twist": twist, "reference": ref, "placement": placement}


def make_pose(body: sb.Body, p: dict) -> sb.Pose:
    pose = body.pose()
    pose.rotations_wxyz = p["rotations"]
    root = "root"
    pose.set_translation(root, p["translations"][body.joint_index(root)])
    for s, name in enumerate(body.segment_names):
        if p["twist"][s] != 0.0:
            pose.set_twist(name, float(p["twist"][s]))
    pl = p["placement"]
    pose.set_reference(p["reference"], position=pl[:3, 3], matrix=pl[:3, :3])
    return pose
