"""Naming points by local direction and subpart, whatever the segment's orientation."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

import spherebody as sb

BODY = sb.Body.default()
quats = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda q: np.linalg.norm(q) > 0.1)


def _surface_point(body, state, segment, local_direction, subpart=None):
    """A world point on the segment's surface, furthest along a local direction."""
    sph = body.spheres(state.level)
    s = body.segment_index(segment)
    mine = sph["segment"] == s
    if subpart is not None:
        mine &= np.array(sph["subpart"], dtype=object) == subpart
    # The sphere whose surface reaches furthest that way: its extreme point is on the union's
    # surface (a smaller sphere's could be buried in a neighbour).
    k = np.flatnonzero(mine)[np.argmax(sph["center"][mine] @ local_direction + sph["radius"][mine])]
    m = state.transform(segment)
    c, r = state.spheres[k, :3], state.spheres[k, 3]
    return c + r * (m[:3, :3] @ local_direction)


@given(quats, quats, st.floats(-2, 2))
def test_the_back_of_the_right_hand_is_its_back_in_any_orientation(q_wrist, q_shoulder, twist):
    pose = BODY.pose().set("r_wrist", quat_wxyz=q_wrist).set("r_shoulder", quat_wxyz=q_shoulder).set_twist("r_forearm", twist)
    state = BODY.forward(pose)
    back = np.array(BODY.directions("r_hand")["back"])
    name = state.name_point("r_hand", _surface_point(BODY, state, "r_hand", back))
    assert name["directions"][0] == "back"


@given(quats)
def test_nose_and_nail_are_named(q):
    pose = BODY.pose().set("atlanto_occipital", quat_wxyz=q).set("l_wrist", quat_wxyz=q)
    state = BODY.forward(pose)
    front = np.array(BODY.directions("head")["front"])
    n = state.name_point("head", _surface_point(BODY, state, "head", front, "nose"))
    assert n["subpart"] == "nose" and n["directions"][0] == "front"
    back = np.array(BODY.directions("l_hand")["back"])
    n = state.name_point("l_hand", _surface_point(BODY, state, "l_hand", back, "nail"))
    assert n["subpart"] == "nail" and "back" in n["directions"]


def test_a_point_between_two_directions_gets_both(body):
    state = body.forward(body.pose())
    d = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    n = state.name_point("thorax", _surface_point(body, state, "thorax", d))
    assert set(n["directions"][:2]) == {"front", "left"}
