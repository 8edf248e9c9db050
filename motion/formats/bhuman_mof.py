"""B-Human special actions (``.mof``, keyframe-formats.md §8), real Nao.

Rows of 26 angles in degrees (HY HP LSP LSR LEY LER LWY LH RSP RSR REY RER RWY RH LHYP LHR
LHP LKP LAP LAR RHYP RHR RHP RKP RAP RAR), then ``Int`` (1 = interpolate, 0 = jump) and
``Dur`` in ms; ``-`` keeps the previous angle, ``*`` = don't care (both: no target).
``"`` starts a comment; ``motion_id = name`` names the motion; ``stiffness``, ``label`` and
``transition`` lines are skipped, and rows are taken once in file order (labels and loops are
not followed). Angles map to the sim by ``spl.real_row_to_targets``; execution ``linear``
(``Int 0`` jumps are approximated by a linear move over ``Dur``, with a warning).
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

from ..errors import FormatError
from ..keyframe import Execution, Keyframe, KeyframeMotion
from .common import (
    FormatSpec,
    FormatWarning,
    ReadOptions,
    decode_text,
    drop_warning,
    parse_number,
    pick_robot_type,
)
from .spl import real_row_to_targets

COLUMNS = ("HY HP LSP LSR LEY LER LWY LH RSP RSR REY RER RWY RH "
           "LHYP LHR LHP LKP LAP LAR RHYP RHR RHP RKP RAP RAR").split()  # fmt: skip
_SKIPPED = ("stiffness", "label", "transition")


def read(data: bytes, path: Path, opts: ReadOptions) -> KeyframeMotion:
    text = decode_text(data, path)
    robot_type = pick_robot_type(opts)
    name = path.name.split(".")[0]
    frames, jumps = [], []
    dropped: dict[str, list[int]] = {}
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.split('"', 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"motion_id\s*=\s*(\S+)", line)
        if m:
            name = m.group(1)
            continue
        tokens = line.split()
        if tokens[0] in _SKIPPED:
            continue
        if len(tokens) != len(COLUMNS) + 2:
            raise FormatError(
                path,
                n,
                f"{len(tokens)} fields on the line",
                f"{len(COLUMNS)} angles (or - or *), Int and Dur, or a motion_id/label/transition/stiffness line",
            )
        values = {}
        for short, token in zip(COLUMNS, tokens, strict=False):
            if token in ("-", "*"):
                continue
            values[short] = parse_number(token, path, n, f"angle of {short}")
        interpolate = tokens[-2]
        if interpolate not in ("0", "1"):
            raise FormatError(path, n, f"Int {interpolate[:10]!r}", "0 (jump) or 1 (interpolate)")
        duration = parse_number(tokens[-1], path, n, "Dur") / 1000.0
        if duration <= 0:
            raise FormatError(path, n, f"Dur {tokens[-1]} is not positive", "a duration > 0 ms")
        if interpolate == "0":
            jumps.append(n)
        targets = real_row_to_targets(values, robot_type, path, n, opts.strict, dropped)
        frames.append(Keyframe(duration, targets, source_line=n))
    if not frames:
        raise FormatError(path, None, "no motion rows", "rows of 26 angles, Int and Dur")
    drop_warning(path, {k: v for k, v in dropped.items()}, "the simulated Nao has no wrists or hands")
    if jumps:
        warnings.warn(
            FormatWarning(
                path, jumps[0], f"{len(jumps)} row(s) with Int 0 (jump) are approximated by linear moves over their Dur"
            ),
            stacklevel=2,
        )
    return KeyframeMotion(tuple(frames), robot_type, Execution.LINEAR, name, source=f"{path} (bhuman-mof)")


def sniff(data: bytes) -> bool:
    text = data[:8192].decode("utf-8", "replace")
    return re.search(r"^\s*motion_id\s*=", text, re.M) is not None


SPEC = FormatSpec("bhuman-mof", "B-Human special action (.mof), real Nao", (".mof",), read, sniff=sniff)
