"""Imported motion onto the sphere body: every mapped segment points where the performer's
bone points (orientation transfer, not Euler copying), and the end effectors follow."""

from __future__ import annotations

import numpy as np
import pytest

import spherebody as sb
from conftest import corpus_dir
from spherebody.retarget import detect_rig, retarget, rig_map

C = corpus_dir()
BODY = sb.Body.default()
SEG = {n: i for i, n in enumerate(BODY.segment_names)}
TAKES = {
    "cmu-asf": lambda: sb.Animation.load_asf_amc(C / "asfamc" / "pirouette.asf", C / "asfamc" / "pirouette.amc"),
    "cmu-bvh": lambda: sb.Animation.load_bvh(C / "bvh" / "cmu_01_01.bvh"),
    "poser": lambda: sb.Animation.load_bvh(C / "bvh" / "pirouette.bvh"),
    "openni": lambda: sb.Animation.load_bvh(C / "bvh" / "mae_wave" / "ko_wave1.bvh"),
}


def _points(a):
    pts = {n: i for i, n in enumerate(a.joint_names)}
    for e, (j, _) in enumerate(a.end_sites):
        pts.setdefault(f"END:{a.joint_names[j]}", a.n_joints + e)
    return pts


def _joint(result, segment):
    """World position of a segment's proximal joint, every frame."""
    j = list(BODY.joint_child).index(SEG[segment])
    return np.einsum("nij,j->ni", result.world_from_segment[:, SEG[segment]], np.r_[BODY.joint_in_child[j], 1.0])[:, :3]


@pytest.fixture(scope="module", params=list(TAKES))
def case(request):
    anim = TAKES[request.param]()
    r = retarget(BODY, anim)
    return request.param, anim, r, r.forward(BODY)


def test_the_rig_is_recognised(case):
    rig, anim, r, _ = case
    assert detect_rig(anim) == rig == r.rig
    assert r.rotations_wxyz.shape == (anim.n_frames, BODY.n_joints, 4)


def test_segments_point_where_the_performer_s_bones_point(case):
    rig, anim, r, res = case
    table, pts = rig_map(rig), _points(anim)
    pos = anim.positions() @ r.world_from_capture.T
    nxt = {"l_upper_arm": "l_forearm", "r_upper_arm": "r_forearm", "l_forearm": "l_hand", "r_forearm": "r_hand", "l_thigh": "l_shank", "r_thigh": "r_shank", "l_shank": "l_foot", "r_shank": "r_foot"}
    for seg, child in nxt.items():
        body_dir = _joint(res, child) - _joint(res, seg)
        _, a, b = table[seg]
        cap_dir = pos[:, pts[b]] - pos[:, pts[a]]
        cos = np.sum(body_dir * cap_dir, 1) / np.linalg.norm(body_dir, axis=1) / np.linalg.norm(cap_dir, axis=1)
        assert np.degrees(np.arccos(np.clip(cos, -1, 1))).max() < 0.5, (rig, seg)


def test_end_effectors_follow_after_scaling(case):
    """Feet from the hips and hands from the shoulders, each limb scaled to the body's length:
    within 6 cm (median). Directions are exact; what is left is the ratio of upper to lower
    limb, which differs between the performer and the default body."""
    rig, anim, r, res = case
    table, pts = rig_map(rig), _points(anim)
    pos = anim.positions() @ r.world_from_capture.T
    for root_seg, end_seg, mid in (("l_upper_arm", "l_hand", "l_forearm"), ("r_upper_arm", "r_hand", "r_forearm"), ("l_thigh", "l_foot", "l_shank"), ("r_thigh", "r_foot", "r_shank")):
        body_vec = _joint(res, end_seg) - _joint(res, root_seg)
        c0, c1, c2 = pos[:, pts[table[root_seg][1]]], pos[:, pts[table[mid][1]]], pos[:, pts[table[end_seg][0]]]
        body_len = np.linalg.norm(_joint(res, mid) - _joint(res, root_seg), axis=1) + np.linalg.norm(_joint(res, end_seg) - _joint(res, mid), axis=1)
        cap_len = np.linalg.norm(c1 - c0, axis=1) + np.linalg.norm(c2 - c1, axis=1)
        cap_vec = (c2 - c0) * (body_len / cap_len)[:, None]
        err = np.linalg.norm(body_vec - cap_vec, axis=1)
        assert np.median(err) < 0.06, (rig, end_seg, np.median(err))


def test_root_follows_the_hips_and_feet_stay_on_the_floor(case):
    rig, anim, r, res = case
    feet = np.isin(BODY.spheres("full")["segment"], [SEG["l_foot"], SEG["r_foot"]])
    sole = (res.spheres[:, feet, 2] - res.spheres[:, feet, 3]).min(1)
    assert sole.min() > -0.03 and np.median(sole) < 0.15, (rig, sole.min(), np.median(sole))
    pelvis = res.world_from_segment[:, SEG["pelvis"], :3, 3]
    assert 0.6 < np.median(pelvis[:, 2]) < 1.2


def test_unmapped_and_bad_maps_are_reported():
    anim = TAKES["openni"]()
    r = retarget(BODY, anim)
    assert "abdomen" in r.unmapped_segments
    with pytest.raises(ValueError, match="the root needs entries for l_thigh"):
        retarget(BODY, anim, mapping={"pelvis": ("TORSO#", "TORSO#", "NECK#")})
    with pytest.raises(ValueError, match="no joint TAIL"):
        retarget(BODY, anim, mapping={**rig_map("openni"), "pelvis": ("TORSO#", "TORSO#", "TAIL")})
    with pytest.raises(ValueError, match="coincide"):
        retarget(BODY, anim, mapping={**rig_map("openni"), "pelvis": ("TORSO#", "TORSO#", "TLS")})


@pytest.mark.parametrize("rig", ["cmu-bvh", "cmu-asf", "openni"])
def test_the_body_rebuilt_at_the_performer_s_size(rig):
    """`performer_body`: legs as long as the capture's (the root's path then needs no scaling)
    and the hands and feet closer to the performer's than on the reference adult."""
    from spherebody.retarget import performer_body, stature_m

    anim = TAKES[rig]()
    fitted = performer_body(anim)
    r = retarget(fitted, anim)
    assert abs(r.scale - 1.0) < 0.01, r.scale
    assert abs(stature_m(fitted) - stature_m(BODY) / retarget(BODY, anim).scale) < 0.01
    assert fitted.total_mass_kg / stature_m(fitted) ** 2 == pytest.approx(BODY.total_mass_kg / stature_m(BODY) ** 2, rel=0.02)
    pos = anim.positions() @ r.world_from_capture.T
    res = r.forward(fitted)
    table, pts = rig_map(rig), _points(anim)
    seg = {n: i for i, n in enumerate(fitted.segment_names)}
    j = list(fitted.joint_child).index(seg["l_foot"])
    ankle = np.einsum("nij,j->ni", res.world_from_segment[:, seg["l_foot"]], np.r_[fitted.joint_in_child[j], 1.0])[:, :3]
    hip_c = 0.5 * (pos[:, pts[table["l_thigh"][1]]] + pos[:, pts[table["r_thigh"][1]]])
    cap_ankle = pos[:, pts[table["l_foot"][0]]] - hip_c
    pelvis = res.world_from_segment[:, seg["pelvis"], :3, 3]
    # Ankle relative to the pelvis against the capture's ankle relative to the hips' centre.
    err = np.linalg.norm((ankle - pelvis) - cap_ankle, axis=1)
    assert np.median(err) < 0.08, np.median(err)


def test_cli_fit_performer(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "a.mp4"
    r = subprocess.run([sys.executable, "-m", "spherebody.cli", "animate", str(C / "bvh" / "mae_wave" / "ko_wave1.bvh"), "--fit-performer", "--size", "96x64", "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "scale 1.00" in r.stdout and out.exists()


def test_an_explicit_up_axis_agrees_with_the_skeleton_s():
    """Both corpus BVH rigs are y-up: naming it gives the same world as reading it from the
    spine (to the tilt of the rest spine); a wrong axis lays the body down."""
    anim = TAKES["cmu-bvh"]()
    auto, given, wrong = retarget(BODY, anim), retarget(BODY, anim, up="y"), retarget(BODY, anim, up="z")
    angle = np.degrees(np.arccos(np.clip(np.dot(auto.world_from_capture[2], given.world_from_capture[2]), -1, 1)))
    assert angle < 10, angle
    assert abs(np.dot(wrong.world_from_capture[2], [0, 1, 0])) < 1e-9
    with pytest.raises(ValueError, match="up axis 'w'"):
        retarget(BODY, anim, up="w")
    with pytest.raises(ValueError, match="along the hips"):
        retarget(BODY, anim, up="x")
