"""Column text formats: one keyframe per line, a time column then one angle per joint.

RoboNewbie (ms + 22 raw angles), DreamWing/Apollo (s + 22 angles in FCP order and signs),
AIUT (ms + 24 raw angles, toes last) share this reader; each module gives its ``Layout``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from ..errors import FormatError
from ..keyframe import Execution, Keyframe, KeyframeMotion
from .aliases import FCP_FLIPPED
from .common import (
    ReadOptions,
    decode_text,
    drop_warning,
    has_joint,
    parse_number,
    pick_robot_type,
    robot_type_from_name,
    target_rad,
    ut_duration_s,
)


@dataclass(frozen=True)
class Layout:
    format_name: str
    columns: tuple[str, ...]
    time_unit_s: float
    """Seconds per unit of the time column (0.001 for ms)."""
    execution: Execution
    fcp_signs: bool = False
    ut_waits: bool = False
    """Durations as the UT runtime executes ``wait`` (whole cycles, at least one)."""
    comment_prefix: str | None = None


def data_lines(text: str, layout: Layout) -> list[tuple[int, list[str]]]:
    rows = []
    for n, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if not stripped or (layout.comment_prefix and stripped.startswith(layout.comment_prefix)):
            continue
        rows.append((n, stripped.split()))
    return rows


def read_columns(data: bytes, path: Path, opts: ReadOptions, layout: Layout) -> KeyframeMotion:
    text = decode_text(data, path)
    robot_type = pick_robot_type(opts, robot_type_from_name(path))
    rows = data_lines(text, layout)
    if not rows:
        raise FormatError(path, None, "no keyframe lines", f"lines of a time and {len(layout.columns)} angles")
    width = 1 + len(layout.columns)
    frames = []
    dropped: dict[str, list[int]] = {}
    for n, tokens in rows:
        if len(tokens) != width:
            raise FormatError(
                path,
                n,
                f"{len(tokens)} numbers on the line",
                f"{width}: a time and {len(layout.columns)} angles ({layout.format_name})",
            )
        time = parse_number(tokens[0], path, n, "time")
        duration = time * layout.time_unit_s
        if duration <= 0:
            raise FormatError(path, n, f"time {tokens[0]} is not positive", "a duration > 0")
        if layout.ut_waits:
            duration = ut_duration_s(duration)
        targets = {}
        for joint, token in zip(layout.columns, tokens[1:], strict=False):
            value = parse_number(token, path, n, f"angle of {joint}")
            if not has_joint(robot_type, joint):
                if value != 0:
                    dropped.setdefault(joint, []).append(n)
                continue
            if layout.fcp_signs and joint in FCP_FLIPPED:
                value = -value
            targets[joint] = target_rad(joint, value, robot_type, path, n, opts.strict)
        frames.append(Keyframe(duration, targets, source_line=n))
    drop_warning(path, dropped, f"toe joints exist only on type 4 (this is type {robot_type})")
    return KeyframeMotion(
        tuple(frames), robot_type, layout.execution, path.name.split(".")[0], source=f"{path} ({layout.format_name})"
    )


_NUM = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$")


def sniff_rows(data: bytes, width: int, comment_prefix: str | None = None) -> list[str] | None:
    """The time tokens if every data line has ``width`` numbers, else None."""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return None
    times = []
    for line in text.splitlines():
        s = line.strip()
        if not s or (comment_prefix and s.startswith(comment_prefix)):
            continue
        tokens = s.split()
        if len(tokens) != width or not all(_NUM.match(t) for t in tokens):
            return None
        times.append(tokens[0])
    return times or None
