"""``spherebody angles``: the anatomical joint angles of a take per frame (CSV), their ranges
over the take, the joints past their stops; ``--list`` names every joint's angles."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from .._text import count
from .._core import Error, Motion, Pose
from ..takes import UsageError
from .common import add_take_options, body_of, refuse_overwrite_of_input, take_of


def _list(body) -> int:
    for j, name in enumerate(body.joint_names):
        info = body.joint_angles(name)
        if info is None:
            continue
        parts = []
        for d in info["dofs"]:
            r = d["range_rad"]
            rng = f" [{np.degrees(r[0]):.0f}, {np.degrees(r[1]):.0f}]°" if r else ""
            parts.append(d["positive"] + (f" / {d['negative']}" if d["negative"] else "") + rng)
        aliases = f"; also {', '.join(info['aliases'])}" if info["aliases"] else ""
        print(f"{name}: {'; '.join(parts)}{aliases}")
    return 0


def cmd_angles(args: argparse.Namespace) -> int:
    from ..anatomy import angles_table, write_csv

    if args.list:
        return _list(body_of(args))
    if not args.take:
        raise UsageError("give a take (BVH, AMC with --asf, motion or pose JSON), or --list")
    path = Path(args.take)
    from ..takes import is_score

    if path.suffix.lower() == ".json" and not is_score(path):
        body = body_of(args)
        try:
            motion = Motion.load(body, path)
            rotations, frame_time_s = motion.rotations_wxyz, motion.frame_time_s
        except Error:  # a pose file: one frame
            rotations, frame_time_s = Pose.load(body, path).rotations_wxyz[None], 1.0
    else:
        take = take_of(args, path)
        if take.note and take.score is None:
            raise UsageError(f"{take.note}: its own skeleton has no anatomical angles")
        body, rotations, frame_time_s = take.body, take.rotations_wxyz, take.frame_time_s
    names, table = angles_table(body, rotations)
    if args.output:
        refuse_overwrite_of_input(args.output, [p for p in (args.take, args.asf, args.model, args.map) if p])
        n = write_csv(args.output, body, rotations, frame_time_s)
        print(f"wrote {args.output}: {count(n, 'frame')} x {count(len(names), 'angle')} (degrees)")
    else:
        lo, hi = np.nanmin(table, 0), np.nanmax(table, 0)
        for name, a, b in zip(names, lo, hi):
            print(f"{name[:-4]}: {a:.1f} to {b:.1f}°")
    return 0


def add_parser(sub) -> None:
    p = sub.add_parser("angles", help="anatomical joint angles (ISB) of a take per frame as CSV; --list names them")
    p.add_argument("take", nargs="?", help="BVH, AMC (with --asf), or a motion or pose JSON file")
    add_take_options(p)
    p.add_argument("--list", action="store_true", help="list every joint's anatomical angles and normal ranges")
    p.add_argument("-o", "--output", metavar="ANGLES.csv", help="write the angles per frame (degrees) as CSV")
    p.set_defaults(func=cmd_angles)
