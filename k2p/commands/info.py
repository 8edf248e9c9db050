"""``k2p info FILE``: describe a keyframe file (any format), a rollout, a dataset or a checkpoint.

Dispatch is by kind: ``kind_of`` names the kind of a file and ``DESCRIBERS`` maps each kind to
a function ``(path, args) -> dict`` (JSON-able). Another kind plugs in by adding one entry.
"""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Callable
from pathlib import Path

from k2p.motion.errors import FormatError
from k2p.motion.formats import ChoiceNote, ClipWarning, FormatWarning, ReadOptions, format_of, load_motion, read_bytes
from k2p.motion.joints import max_speed_rad_s
from k2p.motion.npz_file import read_header
from k2p.motion.sources import kind_for

from ._options import add_source_options
from ._warnings import call_collecting
from .dataset import describe_file as describe_dataset


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "file", type=Path, help="keyframe file (any format), .npz rollout/dataset, .pt checkpoint, .onnx export"
    )
    parser.add_argument("--json", action="store_true", help="print the description as JSON")
    add_source_options(parser)


def kind_of(path: Path) -> str:
    """'rollout'/'dataset' for a k2p .npz (its header says), a registered kick-source kind
    (``k2p.motion.sources``: checkpoint, onnx), else 'keyframes'."""
    if path.is_dir():
        raise FormatError(path, None, "is a folder", "a file")
    if not path.exists():
        raise FormatError(path, None, "no such file")
    if path.suffix.lower() == ".npz":
        header = read_header(path)
        if "kind" not in header:
            raise FormatError(path, None, "the header has no kind", "a rollout or dataset written by k2p")
        return str(header["kind"])
    kind = kind_for(path)
    return kind.name if kind is not None else "keyframes"


def describe_keyframes(path: Path, args: argparse.Namespace) -> dict:
    """Format, robot type, joints, frames, duration, per-joint range used, targets beyond the
    speed limit (from the world's standing start for the first frame) and beyond the joint range."""
    data = read_bytes(path)
    spec = format_of(
        path,
        data,
        args.fmt,
        ReadOptions(robot_type=args.robot_type, params=tuple(args.params), skill=args.skill, strict=args.strict),
    )
    motion, record = call_collecting(
        lambda: load_motion(
            path,
            fmt=spec.name,
            robot_type=args.robot_type,
            params=tuple(args.params),
            skill=args.skill,
            strict=args.strict,
        )
    )
    from k2p.motion.world.stand import standing_pose_rad

    names = motion.joint_names
    start = standing_pose_rad(motion.robot_type)
    table = motion.target_table_rad(start)
    speed = max_speed_rad_s(motion.robot_type)
    index = {n: i for i, n in enumerate(names)}
    used = motion.joints_used
    ranges = {}
    for j in used:
        values = [f.targets_rad[j] for f in motion.frames if j in f.targets_rad]
        ranges[j] = [round(math.degrees(min(values)), 6), round(math.degrees(max(values)), 6)]
    too_fast = []
    previous = start
    for i, frame in enumerate(motion.frames):
        for j in frame.targets_rad:
            k = index[j]
            change = abs(table[i, k] - previous[k])
            needed = change / frame.duration_s
            if needed > speed[k] * (1 + 1e-9):
                too_fast.append(
                    {
                        "frame": i + 1,
                        "line": frame.source_line,
                        "joint": j,
                        "change_deg": round(math.degrees(change), 4),
                        "duration_s": frame.duration_s,
                        "needed_rad_s": round(needed, 4),
                        "limit_rad_s": round(float(speed[k]), 5),
                    }
                )
        previous = table[i]
    clipped = [
        {
            "line": w.message.line,
            "joint": w.message.joint,
            "value_deg": round(w.message.value_deg, 6),
            "clipped_to_deg": round(w.message.limit_deg, 6),
        }
        for w in record
        if isinstance(w.message, ClipWarning)
    ]
    notes = [w.message.message for w in record if isinstance(w.message, ChoiceNote)]
    other = [
        w.message.message if isinstance(w.message, FormatWarning) else str(w.message)
        for w in record
        if not isinstance(w.message, (ClipWarning, ChoiceNote))
    ]
    summary = []  # every problem listed below counts: "warnings: none" means none at all
    if too_fast:
        summary.append(f"{len(too_fast)} target(s) need more than the joint speed limit (beyond_speed_limit)")
    if clipped:
        summary.append(f"{len(clipped)} target(s) outside the joint range, clipped (beyond_joint_range)")
    out = {
        "file": str(path),
        "kind": "keyframes",
        "format": spec.name,
        "format_description": spec.description,
        "name": motion.name,
        "robot_type": motion.robot_type,
        "execution": motion.execution.value,
        "frames": len(motion.frames),
        "duration_s": round(motion.duration_s, 9),
        "joints": list(used),
        "scaled_joints": sorted({j for f in motion.frames for j in f.scales}, key=index.__getitem__),
        "joint_range_used_deg": ranges,
        "beyond_speed_limit": too_fast,
        "beyond_joint_range": clipped,
        "kicking_foot": _kicking_foot(motion, start),
        "warnings": summary + other,
        "notes": notes,
    }
    if spec.name == "ut":
        from k2p.motion.formats.ut import skill_names

        out["skills"] = skill_names(data, path, tuple(args.params))
    return out


def _kicking_foot(motion, start) -> str:
    """The foot that kicks, found from the motion as the protocol finds it (kick_foot.py)."""
    from k2p.motion.kick_foot import kicking_foot
    from k2p.motion.player import execute_kinematic

    estimate = kicking_foot(motion.robot_type, execute_kinematic(motion, start).q_rad)
    return (
        f"{estimate.foot} (found from the motion: {100 * estimate.reach_m[estimate.foot]:.0f} cm ahead of and "
        f"{100 * estimate.lift_m[estimate.foot]:.0f} cm above the other foot)"
    )


def describe_rollout(path: Path, args: argparse.Namespace) -> dict:
    from k2p.motion.rollout import Rollout

    r = Rollout.load(path)
    return {
        "file": str(path),
        "kind": "rollout",
        "robot_type": r.robot_type,
        "steps": r.steps,
        "dt_s": r.dt_s,
        "duration_s": round(r.steps * r.dt_s, 9),
        "joints": list(r.joint_names),
        "source": r.source,
        "seed": r.seed,
    }


DESCRIBERS: dict[str, Callable[[Path, argparse.Namespace], dict]] = {
    "keyframes": describe_keyframes,
    "rollout": describe_rollout,
    "dataset": describe_dataset,
}
"""kind -> describe function for the kinds this command knows; the kick-source kinds
(checkpoint, onnx) describe themselves (``SourceKind.describe``)."""


def describe(path: Path, args: argparse.Namespace) -> dict:
    kind = kind_of(path)
    source_kind = kind_for(path)
    if source_kind is not None and source_kind.name == kind and source_kind.describe is not None:
        return source_kind.describe(path)
    if kind not in DESCRIBERS:
        raise FormatError(
            path, None, f"k2p info cannot describe a {kind!r} file yet", f"one of the kinds {', '.join(DESCRIBERS)}"
        )
    return DESCRIBERS[kind](path, args)


def _render(info: dict) -> str:
    lines = []
    for key, value in info.items():
        if isinstance(value, dict):
            lines.append(f"{key}:" + ("" if value else " none"))
            lines += [f"  {k}: {v}" for k, v in value.items()]
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            lines.append(f"{key}: {len(value)}")
            lines += ["  " + ", ".join(f"{k} {v}" for k, v in item.items()) for item in value[:20]]
            if len(value) > 20:
                lines.append(f"  ... and {len(value) - 20} more")
        elif isinstance(value, list) and any(" " in str(v) for v in value):
            lines.append(f"{key}: {len(value)}")
            lines += [f"  {v}" for v in value]
        elif isinstance(value, list):
            lines.append(f"{key}: {' '.join(map(str, value)) if value else 'none'}")
        else:
            lines.append(f"{key}: {value}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    info = describe(args.file, args)
    print(json.dumps(info, indent=2) if args.json else _render(info))
    return 0
