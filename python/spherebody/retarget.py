"""Imported motion onto the sphere body, by segment orientation in the world.

For each body segment a rig map names the capture joint that drives it and two capture points
(a joint or ``END:joint``, the end site after it) that give the segment's direction in the
capture's rest skeleton. The capture world is turned into the body's (x forward, y left, z up)
from the rest skeleton itself (up along the spine, left from the right hip to the left), so
y-up, z-up and mirrored camera spaces all work. Rest poses differ (T-pose, A-pose, bent
forearms): each segment gets the smallest rotation that takes the capture's rest direction to
the body's, and then follows the capture joint's world rotation from there, twist included —
Euler numbers are never copied. The root follows the hips, scaled by the ratio of leg lengths,
 the lowest the soles get over the take
is put on the floor. Everything is vectorised over frames;
the loops run over the ~20 segments only.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._core import Animation, Body, BatchResult
from .rotation import quat_from_matrix, quat_to_matrix

_SIDES = ("l", "r")

# segment: (driving joint, direction from, direction to). "{L}"/"{l}" expand per side.
RIGS: dict[str, dict[str, tuple[str, str, str]]] = {
    "cmu-asf": {
        "pelvis": ("root", "root", "lowerneck"),
        "abdomen": ("lowerback", "lowerback", "upperback"),
        "thorax": ("thorax", "upperback", "lowerneck"),
        "neck": ("lowerneck", "lowerneck", "upperneck"),
        "head": ("head", "head", "END:head"),
        "{s}_clavicle": ("{s}clavicle", "{s}clavicle", "{s}humerus"),
        "{s}_upper_arm": ("{s}humerus", "{s}humerus", "{s}radius"),
        "{s}_forearm": ("{s}radius", "{s}radius", "{s}wrist"),
        "{s}_hand": ("{s}hand", "{s}hand", "END:{s}fingers"),
        "{s}_thigh": ("{s}femur", "{s}femur", "{s}tibia"),
        "{s}_shank": ("{s}tibia", "{s}tibia", "{s}foot"),
        "{s}_foot": ("{s}foot", "{s}foot", "END:{s}toes"),
    },
    "cmu-bvh": {
        "pelvis": ("Hips", "Hips", "Spine1"),
        "abdomen": ("LowerBack", "LowerBack", "Spine"),
        "thorax": ("Spine", "Spine", "Spine1"),
        "neck": ("Neck", "Neck", "Neck1"),
        "head": ("Neck1", "Neck1", "END:Head"),
        "{s}_clavicle": ("{S}Shoulder", "{S}Shoulder", "{S}Arm"),
        "{s}_upper_arm": ("{S}Arm", "{S}Arm", "{S}ForeArm"),
        "{s}_forearm": ("{S}ForeArm", "{S}ForeArm", "{S}Hand"),
        "{s}_hand": ("{S}Hand", "{S}Hand", "{s_}Fingers"),
        "{s}_thigh": ("{S}UpLeg", "{S}UpLeg", "{S}Leg"),
        "{s}_shank": ("{S}Leg", "{S}Leg", "{S}Foot"),
        "{s}_foot": ("{S}Foot", "{S}Foot", "{S}ToeBase"),
    },
    "poser": {
        "pelvis": ("hip", "hip", "neck"),
        "abdomen": ("abdomen", "abdomen", "chest"),
        "thorax": ("chest", "chest", "neck"),
        "neck": ("neck", "neck", "END:neck"),
        "head": ("neck", "neck", "END:neck"),
        "{s}_clavicle": ("{s}collar", "{s}collar", "{s}shldr"),
        "{s}_upper_arm": ("{s}shldr", "{s}shldr", "{s}forearm"),
        "{s}_forearm": ("{s}forearm", "{s}forearm", "{s}hand"),
        "{s}_hand": ("{s}hand", "{s}hand", "END:{s}hand"),
        "{s}_thigh": ("{s}thigh", "{s}thigh", "{s}shin"),
        "{s}_shank": ("{s}shin", "{s}shin", "{s}foot"),
        "{s}_foot": ("{s}foot", "{s}foot", "END:{s}foot"),
    },
    "openni": {
        "pelvis": ("TORSO#", "TORSO#", "NECK#"),
        "thorax": ("TN", "TORSO#", "NECK#"),
        "neck": ("NECK#", "NECK#", "HEAD"),
        "head": ("HEAD", "NECK#", "HEAD"),
        "{s}_clavicle": ("T{SH}S", "T{SH}S", "{SIDE}_SHOULDER#"),
        "{s}_upper_arm": ("{SIDE}_SHOULDER#", "{SIDE}_SHOULDER#", "{SIDE}_ELBOW"),
        "{s}_forearm": ("{SIDE}_ELBOW", "{SIDE}_ELBOW", "{SIDE}_HAND"),
        "{s}_hand": ("{SIDE}_HAND", "{SIDE}_ELBOW", "{SIDE}_HAND"),
        "{s}_thigh": ("{SIDE}_HIP#", "{SIDE}_HIP#", "{SIDE}_KNEE"),
        "{s}_shank": ("{SIDE}_KNEE", "{SIDE}_KNEE", "{SIDE}_FOOT"),
        "{s}_foot": ("{SIDE}_FOOT", "{SIDE}_KNEE", "{SIDE}_FOOT"),
    },
}
_SIDE_WORDS = {"l": dict(s="l", s_="L", S="Left", SIDE="LEFT", SH="L"), "r": dict(s="r", s_="R", S="Right", SIDE="RIGHT", SH="R")}


def rig_map(rig: str) -> dict[str, tuple[str, str, str]]:
    """The per-segment map of a built-in rig, with sides expanded."""
    out = {}
    for seg, entry in RIGS[rig].items():
        if "{s}" in seg:
            for side in _SIDES:
                words = _SIDE_WORDS[side]
                out[seg.format(**words)] = tuple(e.format(**words) for e in entry)
        else:
            out[seg] = entry
    return out


def load_map(path: str, body: Body) -> dict[str, tuple[str, str, str]]:
    """A user's joint map (``spherebody.rigmap`` JSON, docs/formats.md): per body segment, the
    file joint driving it and the two points (joints, or ``END:joint`` end sites) whose
    direction is the segment's long axis."""
    from ._core import ParseError
    from ._files import read_json

    doc = read_json(path)
    if not isinstance(doc, dict) or doc.get("format") != "spherebody.rigmap" or doc.get("version") != 1:
        raise ParseError(f'{path}: expected an object with "format": "spherebody.rigmap", "version": 1')
    segments = doc.get("segments")
    if not isinstance(segments, dict) or not segments:
        raise ParseError(f"{path}: segments: expected an object of segment: [joint, from, to]")
    out = {}
    for seg, entry in segments.items():
        if seg not in body.segment_names:
            raise ParseError(f"{path}: segments.{seg}: not a segment of the body; valid: {', '.join(body.segment_names[1:])}")
        if not (isinstance(entry, list) and len(entry) == 3 and all(isinstance(e, str) and e for e in entry)):
            raise ParseError(f"{path}: segments.{seg}: expected [driving joint, direction from, direction to]")
        out[seg] = tuple(entry)
    return out


def _rest_points(anim: Animation) -> np.ndarray:
    """The capture's rest skeleton (all rotations identity, roots at the origin): joints, then
    end sites, by cumulative offsets (a loop over joints, not frames)."""
    rest = np.zeros((anim.n_joints + len(anim.end_sites), 3))
    off, parents = anim.offsets, anim.parents
    for j in range(anim.n_joints):
        if parents[j] >= 0:
            rest[j] = rest[parents[j]] + off[j]
    for e, (j, o) in enumerate(anim.end_sites):
        rest[anim.n_joints + e] = rest[j] + o
    return rest


def _points(anim: Animation) -> dict[str, int]:
    names = {n: i for i, n in enumerate(anim.joint_names)}
    for e, (j, _) in enumerate(anim.end_sites):
        names.setdefault(f"END:{anim.joint_names[j]}", anim.n_joints + e)
    return names


def detect_rig(anim: Animation) -> str:
    """The built-in rig whose names the file uses most."""
    points = _points(anim)
    score = {rig: sum(all(p in points for p in entry) for entry in rig_map(rig).values()) for rig in RIGS}
    best = max(score, key=score.get)
    if score[best] < 8:
        raise ValueError(f"no built-in rig matches this skeleton's joint names ({', '.join(anim.joint_names[:6])}, …); give a map")
    return best


def _axis(name: str) -> np.ndarray:
    axes = {"x": 0, "y": 1, "z": 2}
    sign, letter = (-1.0, name[1:]) if name.startswith("-") else (1.0, name.lstrip("+"))
    if letter not in axes:
        raise ValueError(f"up axis '{name}': expected x, y or z (optionally signed: -y)")
    v = np.zeros(3)
    v[axes[letter]] = sign
    return v


def _normalize(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest rotation (3×3) taking unit vector a to unit vector b."""
    v, c = np.cross(a, b), float(np.dot(a, b))
    if c < -1 + 1e-12:
        axis = _normalize(np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0]))
        return 2 * np.outer(axis, axis) - np.eye(3)
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx / (1 + c)


@dataclass
class Retargeted:
    """Per-frame inputs of ``Body.forward_batch`` and what the mapping left out."""

    rotations_wxyz: np.ndarray
    translations: np.ndarray
    frame_time_s: float
    rig: str
    scale: float
    world_from_capture: np.ndarray
    unmapped_joints: list[str] = field(default_factory=list)
    unmapped_segments: list[str] = field(default_factory=list)

    def forward(self, body: Body, **kw) -> BatchResult:
        return body.forward_batch(self.rotations_wxyz, translations=self.translations, **kw)


def retarget(body: Body, anim: Animation, rig: str | None = None, mapping: dict | None = None, up: str | None = None) -> Retargeted:
    """`anim` on `body` by segment orientation in the world (module docstring). `up` ("x",
    "y", "z", or "-y" etc.) names the file's up axis; by default it is read from the rest
    skeleton (along the spine)."""
    rig = rig or ("custom" if mapping else detect_rig(anim))
    table = mapping or rig_map(rig)
    points = _points(anim)
    needed = [s for s in ("pelvis", "l_thigh", "r_thigh", "l_shank", "r_shank") if s not in table]
    if needed:
        raise ValueError(f"map: the root needs entries for {', '.join(needed)}")
    missing = sorted({p for entry in table.values() for p in entry if p not in points})
    if missing:
        raise ValueError(f"rig '{rig}': the file has no joint {', '.join(missing[:5])}")
    rest = _rest_points(anim)
    for seg, (_, a, b) in table.items():
        if np.linalg.norm(rest[points[b]] - rest[points[a]]) < 1e-9:
            raise ValueError(f"map entry {seg}: '{a}' and '{b}' coincide in the rest skeleton; choose points apart")
    hips = {s: points[table[f"{s}_thigh"][1]] for s in _SIDES}
    if up is None:
        up = _normalize(rest[points[table["pelvis"][2]]] - rest[points[table["pelvis"][1]]])
    else:
        up = _axis(up)
    left = rest[hips["l"]] - rest[hips["r"]]
    left = left - up * np.dot(left, up)
    if np.linalg.norm(left) < 1e-6 * max(np.linalg.norm(rest[hips["l"]] - rest[hips["r"]]), 1e-12):
        raise ValueError("up axis: lies along the hips (left to right); expected the file's vertical axis")
    left = _normalize(left)
    W = np.stack([np.cross(left, up), left, up])  # rows: body x (forward), y (left), z (up)
    # The body's rest: segment directions between its joints (or to its spheres' centroid).
    st = body.forward(body.pose())
    seg_index = {n: i for i, n in enumerate(body.segment_names)}
    jpos = {}
    for j, (p, c) in enumerate(zip(body.joint_parent, body.joint_child)):
        jpos[c] = (st.world_from_segment[c] @ np.r_[body.joint_in_child[j], 1.0])[:3]
    children = {}
    for p, c in zip(body.joint_parent, body.joint_child):
        children.setdefault(int(p), []).append(int(c))
    sphere_seg = body.spheres("full")["segment"]
    main_child = {"pelvis": "abdomen", "abdomen": "thorax", "thorax": "neck"}

    def body_direction(seg: str) -> np.ndarray:
        s = seg_index[seg]
        kids = children.get(s, [])
        if seg in main_child:
            target = jpos[seg_index[main_child[seg]]]
        elif len(kids) == 1:
            target = jpos[kids[0]]
        else:
            target = st.spheres[sphere_seg == s, :3].mean(0)
        return _normalize(target - jpos[s])

    world = quat_to_matrix(anim.world_rotations_wxyz())  # (N, J, 3, 3)
    n = anim.n_frames
    seg_world = np.repeat(np.eye(3)[None, None], n, 0).repeat(body.n_segments, 1)
    mapped = set()
    for seg, (driver, a, b) in table.items():
        if seg not in seg_index:
            raise ValueError(f"map: no segment '{seg}' in the body")
        d_cap = W @ _normalize(rest[points[b]] - rest[points[a]])
        align = _between(d_cap, body_direction(seg))
        # Capture rotation in body-world axes, from the aligned rest: D(t) = W R(t) Wᵀ Aᵀ.
        seg_world[:, seg_index[seg]] = np.einsum("ij,njk,kl,lm->nim", W, world[:, points[driver]], W.T, align.T)
        mapped.add(seg)
    # Unmapped segments keep their parent's orientation (no local rotation).
    parent_of = {int(c): int(p) for p, c in zip(body.joint_parent, body.joint_child)}

    def depth(s: int) -> int:
        return 0 if s not in parent_of else 1 + depth(parent_of[s])

    for s in sorted(range(body.n_segments), key=depth):
        name = body.segment_names[s]
        if name not in mapped and s in parent_of and body.segment_names[parent_of[s]] != body.stage:
            seg_world[:, s] = seg_world[:, parent_of[s]]
    local = np.empty((n, body.n_joints, 3, 3))
    for j, (p, c) in enumerate(zip(body.joint_parent, body.joint_child)):
        parent_rot = np.eye(3)[None] if body.segment_names[p] == body.stage else seg_world[:, p]
        local[:, j] = np.einsum("nji,njk->nik", parent_rot, seg_world[:, c])
    # Root: the hips' path, scaled by leg length, feet on the floor.
    leg_cap = np.linalg.norm(rest[points[table["l_thigh"][2]]] - rest[points[table["l_thigh"][1]]]) + np.linalg.norm(
        rest[points[table["l_shank"][2]]] - rest[points[table["l_shank"][1]]]
    )
    leg_body = np.linalg.norm(jpos[seg_index["l_shank"]] - jpos[seg_index["l_thigh"]]) + np.linalg.norm(jpos[seg_index["l_foot"]] - jpos[seg_index["l_shank"]])
    scale = float(leg_body / leg_cap)
    pos = anim.positions() @ W.T
    hip_centre = 0.5 * (pos[:, hips["l"]] + pos[:, hips["r"]])
    root = np.zeros((n, body.n_joints, 3))
    root[:, 0] = scale * (hip_centre - hip_centre[0] * [1.0, 1.0, 0.0])
    rotations = quat_from_matrix(local)
    # Feet on the floor: the lowest the soles get over the take is put at z = 0.
    coarse = body.forward_batch(rotations, translations=root, level="coarse")
    feet = np.isin(body.spheres("coarse")["segment"], [seg_index["l_foot"], seg_index["r_foot"]])
    root[:, 0, 2] -= float((coarse.spheres[:, feet, 2] - coarse.spheres[:, feet, 3]).min())
    used = {p for entry in table.values() for p in entry}
    return Retargeted(
        rotations_wxyz=rotations,
        translations=root,
        frame_time_s=anim.frame_time_s,
        rig=rig,
        scale=scale,
        world_from_capture=W,
        unmapped_joints=[n for n in anim.joint_names if n not in used],
        unmapped_segments=[s for s in body.segment_names if s not in mapped and s != "stage"],
    )


# Turning a y-up capture world into the project's z-up one: +90° about x (y → z).
_Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def skeleton_motion(anim: Animation, *, up: str | None = None, mass_kg: float = 70.0) -> tuple[Body, Retargeted]:
    """A sphere body made from the capture's own skeleton (``Animation.skeleton_body``) and
    the per-frame inputs that pose it: the file's local rotations as they are, the roots'
    translations, the whole turned so that ``up`` ("y" or "z"; default: the axis along which
    the rest skeleton is taller) points up. For files no joint map fits."""
    body = anim.skeleton_body(mass_kg=mass_kg)
    parents = np.asarray(anim.parents)
    if up is None:
        rest = _rest_points(anim)[: anim.n_joints]
        extent = rest.max(axis=0) - rest.min(axis=0)
        up = "y" if extent[1] >= extent[2] else "z"
    if up not in ("y", "z"):
        raise ValueError(f"up axis '{up}': expected y or z")
    turn = _Y_UP_TO_Z_UP if up == "y" else np.eye(3)
    rotations = np.array(anim.rotations_wxyz)
    translations = np.array(anim.translations)
    roots = parents < 0
    translations[:, ~roots] = 0.0  # only the roots slide; the bones' offsets are the model's
    rotations[:, roots] = quat_from_matrix(turn @ quat_to_matrix(rotations[:, roots]))
    translations[:, roots] = translations[:, roots] @ turn.T
    retargeted = Retargeted(rotations, translations, anim.frame_time_s, "skeleton", 1.0, turn)
    return body, retargeted


def stature_m(body: Body) -> float:
    """Height of the body's spheres standing at rest (top of the head to the soles)."""
    s = body.forward(body.pose()).spheres
    return float((s[:, 2] + s[:, 3]).max() - (s[:, 2] - s[:, 3]).min())


def performer_body(anim: Animation, *, sex: str = "male", rig: str | None = None, mapping: dict | None = None, up: str | None = None) -> Body:
    """The default body rebuilt at the performer's size: its stature scaled so that its legs
    (hip to ankle) are as long as the capture's, its mass with the same body-mass index, and
    its spheres fitted anew at that size. Retargeting onto it then needs (almost) no scaling
    of the root's path."""
    reference = Body.default(sex=sex)
    r = retarget(reference, anim, rig=rig, mapping=mapping, up=up)
    factor = 1.0 / r.scale
    stature = stature_m(reference) * factor
    if not 1.2 <= stature <= 2.3:
        raise ValueError(f"performer's legs give a stature of {stature:.2f} m: expected 1.2-2.3 m (check the file's units, --units)")
    return Body.default(sex=sex, stature_m=stature, mass_kg=reference.total_mass_kg * factor**2)
