"""magmaOffenburg function behaviours (``.mfb``, keyframe-formats.md §3.1), sampled at 50 Hz.

Line 1: ``period,mirror,model`` (period in 20 ms cycles; model ``Nao`` or ``NaoToe``).
Then ``Joint,function,stiffness,(x y),(x y),...`` with magma joint names, x in cycles and y in
degrees (raw signs). Supported functions: ``linear`` (piecewise linear through the points,
holding the first/last value outside them) and ``sine`` (3 points: y = (y1-y0)·sin(2π(t-x0)/P)
+ y0 with P = 2(x2-x0)). Each cycle step = 0..period-1 becomes one 20 ms frame targeting every
listed joint at f(step); magma commands the remaining distance each cycle, which is execution
``reach`` over one cycle. The mirror flag and the stiffness are not used (magma's own mirror
rule differs from the geometric one; use ``--mirror``).
"""

from __future__ import annotations

import bisect
import itertools
import math
import re
from pathlib import Path

from ..errors import FormatError
from ..joints import CYCLE_S
from ..keyframe import Execution, Keyframe, KeyframeMotion
from .aliases import MAGMA_NAMES
from .common import (
    FormatSpec,
    ReadOptions,
    decode_text,
    drop_warning,
    has_joint,
    parse_number,
    pick_robot_type,
    target_rad,
)

MAX_PERIOD_CYCLES = 15_000
_POINT = re.compile(r"\(\s*([^()\s]+)\s+([^()\s]+)\s*\)")
_MODELS = {"Nao": None, "NaoToe": 4}


def _linear(points: list[tuple[float, float]]):
    xs = [p[0] for p in points]

    def f(t: float) -> float:
        if t <= xs[0]:
            return points[0][1]
        if t >= xs[-1]:
            return points[-1][1]
        i = bisect.bisect_right(xs, t) - 1
        (x0, y0), (x1, y1) = points[i], points[i + 1]
        return y0 + (y1 - y0) * (t - x0) / (x1 - x0)

    return f


def _sine(points: list[tuple[float, float]]):
    (x0, y0), (_, y1), (x2, _) = points
    period = 2.0 * (x2 - x0)
    return lambda t: (y1 - y0) * math.sin(2.0 * math.pi * (t - x0) / period) + y0


def read(data: bytes, path: Path, opts: ReadOptions) -> KeyframeMotion:
    text = decode_text(data, path)
    lines = [(n, s.strip()) for n, s in enumerate(text.splitlines(), 1) if s.strip()]
    if not lines:
        raise FormatError(path, None, "empty file", "a header line period,mirror,model")
    n, header = lines[0]
    parts = [p.strip() for p in header.split(",")]
    if len(parts) != 3:
        raise FormatError(path, n, f"header {header[:40]!r}", "period,mirror,model (e.g. 75.0,false,Nao)")
    period = parse_number(parts[0], path, n, "period")
    if not (1 <= period <= MAX_PERIOD_CYCLES):
        raise FormatError(path, n, f"period {period:g} cycles", f"1 to {MAX_PERIOD_CYCLES} cycles")
    if parts[1].lower() not in ("true", "false"):
        raise FormatError(path, n, f"mirror flag {parts[1][:20]!r}", "true or false")
    if parts[2] not in _MODELS:
        raise FormatError(path, n, f"model {parts[2][:20]!r}", f"one of {', '.join(_MODELS)}")
    robot_type = pick_robot_type(opts, _MODELS[parts[2]])
    functions = {}
    dropped: dict[str, list[int]] = {}
    for n, line in lines[1:]:
        fields = line.split(",", 3)
        if len(fields) < 4:
            raise FormatError(path, n, f"line {line[:40]!r}", "Joint,function,stiffness,(x y),(x y),...")
        name, kind, stiffness, rest = (f.strip() for f in fields)
        if name not in MAGMA_NAMES:
            raise FormatError(path, n, f"unknown joint {name[:30]!r}", f"one of {' '.join(MAGMA_NAMES)}")
        parse_number(stiffness, path, n, "stiffness")
        joint = MAGMA_NAMES[name]
        if joint in functions:
            raise FormatError(path, n, f"joint {name} has two functions", "one line per joint")
        if kind not in ("linear", "sine"):
            raise FormatError(path, n, f"function {kind[:20]!r} is not supported", "linear or sine")
        leftover = _POINT.sub("", rest).replace(",", "").strip()
        if leftover:
            raise FormatError(path, n, f"unexpected text {leftover[:20]!r} among the points", "(x y) points")
        points = [
            (parse_number(x, path, n, "point x"), parse_number(y, path, n, "point y")) for x, y in _POINT.findall(rest)
        ]
        if kind == "linear":
            if not points:
                raise FormatError(path, n, "linear function without points", "one or more (x y) points")
            if any(b[0] <= a[0] for a, b in itertools.pairwise(points)):
                raise FormatError(path, n, "point x values do not increase", "strictly increasing x")
            f = _linear(points)
        elif kind == "sine":
            if len(points) != 3 or points[2][0] <= points[0][0]:
                raise FormatError(path, n, f"sine with {len(points)} points", "exactly 3 points with x2 > x0")
            f = _sine(points)
        else:
            raise FormatError(path, n, f"function {kind[:20]!r} is not supported", "linear or sine")
        if not has_joint(robot_type, joint):
            dropped.setdefault(name, []).append(n)
            continue
        functions[joint] = (f, n)
    if not functions:
        raise FormatError(path, None, "no joint functions", "one or more Joint,function,... lines")
    frames = []
    for step in range(int(period)):
        targets = {
            j: target_rad(j, f(float(step)), robot_type, path, n, opts.strict) for j, (f, n) in functions.items()
        }
        frames.append(Keyframe(CYCLE_S, targets, source_line=None))
    drop_warning(path, dropped, f"toe joints exist only on type 4 (this is type {robot_type})")
    return KeyframeMotion(tuple(frames), robot_type, Execution.REACH, path.name.split(".")[0], source=f"{path} (magma)")


def sniff(data: bytes) -> bool:
    head = data[:200].decode("utf-8", "replace").splitlines()
    return bool(head) and re.fullmatch(r"\s*[\d.]+\s*,\s*(true|false)\s*,\s*\w+\s*", head[0]) is not None


SPEC = FormatSpec("magma", "magmaOffenburg function behaviour (.mfb), sampled at 50 Hz", (".mfb",), read, sniff=sniff)
