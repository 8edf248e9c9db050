"""The native format, ``.kf.toml``: TOML, angles in degrees (or radians) for humans to edit.

```toml
# comments are allowed anywhere and survive hand editing
format_version = 1
robot_type = 0
angle_unit = "deg"          # or "rad"
execution = "pcontrol"      # pcontrol (UT), reach (FCP), linear (RoboNewbie)
name = "kick_right"

[[frame]]
duration_s = 0.3
[frame.targets]             # sparse: joints not named keep their previous target
rlj3 = 18.0
[frame.scales]              # optional, persists until changed (UT setscale)
rlj3 = 3.0
```

Reading is exact: ``save`` then ``load`` gives an equal motion, and saving a loaded file again
gives the same text. TOML parsers give no line per value, so lines are found by scanning the
text (``_Lines``).
"""

from __future__ import annotations

import math
import re
import sys
from collections.abc import Mapping
from pathlib import Path

import tomlkit

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from ..errors import FormatError
from ..joints import T1, RobotId, is_nao, joint_info, joint_names
from ..keyframe import Execution, Keyframe, KeyframeMotion
from .common import FormatSpec, ReadOptions, WriteOptions, decode_text, exact_degrees, target_rad

FORMAT_VERSION = 1
_TOP_KEYS = ("format_version", "robot_type", "angle_unit", "execution", "name", "frame")
_REQUIRED = ("format_version", "robot_type", "angle_unit", "execution", "frame")
_FRAME_KEYS = ("duration_s", "targets", "scales")


class _Lines:
    """Line numbers of top-level keys, of each ``[[frame]]`` and of keys inside a frame."""

    _HEADER = re.compile(r"^\s*\[\[\s*frame\s*\]\]")

    def __init__(self, text: str) -> None:
        self.lines = text.splitlines()
        self.frame_starts = [i + 1 for i, s in enumerate(self.lines) if self._HEADER.match(s)]
        first = self.frame_starts[0] if self.frame_starts else len(self.lines) + 1
        self.first_table = next((i + 1 for i, s in enumerate(self.lines) if s.lstrip().startswith("[")), first)

    def _find(self, key: str, start: int, stop: int) -> int | None:
        pattern = re.compile(r'(^|[\s{,.])["\']?' + re.escape(key) + r'["\']?\s*=')
        for n in range(start, min(stop, len(self.lines) + 1)):
            if pattern.search(self.lines[n - 1].split("#", 1)[0]):
                return n
        return None

    def top(self, key: str) -> int | None:
        return self._find(key, 1, self.first_table)

    def frame(self, index: int) -> int | None:
        return self.frame_starts[index] if index < len(self.frame_starts) else self.top("frame")

    def in_frame(self, index: int, key: str, table: str | None = None) -> int | None:
        start = self.frame(index)
        if start is None or index >= len(self.frame_starts):
            return start
        stop = self.frame_starts[index + 1] if index + 1 < len(self.frame_starts) else len(self.lines) + 1
        if table is not None:
            header = re.compile(r"^\s*\[\s*frame\s*\.\s*" + re.escape(table) + r"\s*\]")
            sub = next((n for n in range(start, stop) if header.match(self.lines[n - 1])), None)
            if sub is not None:
                end = next((n for n in range(sub + 1, stop) if self.lines[n - 1].lstrip().startswith("[")), stop)
                found = self._find(key, sub + 1, end)
                return found if found is not None else sub
            inline = self._find(table, start, stop)
            if inline is not None:
                return inline
        found = self._find(key, start, stop)
        return found if found is not None else start


def read(data: bytes, path: Path, opts: ReadOptions) -> KeyframeMotion:
    text = decode_text(data, path)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        msg = str(exc)
        m = re.search(r"\(at line (\d+), column \d+\)", msg)
        line = int(m.group(1)) if m else None
        msg = re.sub(r"\s*\(at (line \d+, column \d+|end of document)\)", "", msg)
        raise FormatError(path, line, f"bad TOML syntax: {msg}", "a valid TOML file (docs/formats.md)") from None
    except RecursionError:
        raise FormatError(path, None, "bad TOML: nested too deeply", "a k2p keyframe file") from None
    lines = _Lines(text)

    def fail(line: int | None, message: str, expected: str | None = None):
        raise FormatError(path, line, message, expected)

    for key in doc:
        if key not in _TOP_KEYS:
            fail(lines.top(key) or lines.first_table, f"unknown key {key!r}", f"one of {', '.join(_TOP_KEYS)}")
    for key in _REQUIRED:
        if key not in doc:
            fail(None, f"missing key {key!r}", f"the keys {', '.join(_REQUIRED)}")
    version = doc["format_version"]
    if type(version) is not int or version != FORMAT_VERSION:
        fail(lines.top("format_version"), f"format_version {version!r} is not supported", f"{FORMAT_VERSION}")
    robot_type = doc["robot_type"]
    if not ((type(robot_type) is int and robot_type in range(5)) or robot_type == T1):
        fail(lines.top("robot_type"), f"robot_type {robot_type!r} does not exist", f'0, 1, 2, 3, 4 or "{T1}"')
    if opts.robot_type is not None and opts.robot_type != robot_type:
        fail(
            lines.top("robot_type"),
            f"robot_type is {robot_type} but type {opts.robot_type} was asked for",
            f"robot_type = {opts.robot_type} (or no --robot-type)",
        )
    unit = doc["angle_unit"]
    if unit not in ("deg", "rad"):
        fail(lines.top("angle_unit"), f"angle_unit {unit!r} is not known", '"deg" or "rad"')
    execution = doc["execution"]
    if execution not in {e.value for e in Execution}:
        fail(lines.top("execution"), f"execution {execution!r} is not known", ", ".join(e.value for e in Execution))
    name = doc.get("name", "")
    if not isinstance(name, str):
        fail(lines.top("name"), f"name must be a string, got {name!r}", "a quoted string")
    frames_raw = doc["frame"]
    if not isinstance(frames_raw, list) or not frames_raw:
        fail(
            lines.top("frame") or lines.frame(0),
            "'frame' must be a non-empty array of tables",
            "one or more [[frame]] tables",
        )

    valid = joint_names(robot_type)
    frames = []
    for i, raw in enumerate(frames_raw):
        where = lines.frame(i)
        if not isinstance(raw, dict):
            fail(where, f"frame {i + 1} is not a table", "a [[frame]] table")
        for key in raw:
            if key not in _FRAME_KEYS:
                fail(lines.in_frame(i, key), f"frame {i + 1}: unknown key {key!r}", f"one of {', '.join(_FRAME_KEYS)}")
        if "duration_s" not in raw:
            fail(where, f"frame {i + 1}: missing key 'duration_s'", "duration_s = <seconds>")
        duration = _number(raw["duration_s"], path, lines.in_frame(i, "duration_s"), f"frame {i + 1} duration_s")
        if duration <= 0:
            fail(
                lines.in_frame(i, "duration_s"),
                f"frame {i + 1}: duration_s {duration!r} is not positive",
                "a duration > 0 seconds",
            )
        tables = {}
        for table in ("targets", "scales"):
            values = raw.get(table, {})
            if not isinstance(values, dict):
                fail(
                    lines.in_frame(i, table),
                    f"frame {i + 1}: {table} must be a table",
                    f"[frame.{table}] joint = value",
                )
            out = {}
            for joint, value in values.items():
                line = lines.in_frame(i, joint, table)
                if joint not in valid:
                    fail(
                        line,
                        f"frame {i + 1}: unknown joint {joint!r} in {table} (robot type {robot_type})",
                        f"one of {' '.join(valid)}",
                    )
                v = _number(value, path, line, f"frame {i + 1} {table}.{joint}")
                if table == "scales":
                    out[joint] = v
                elif unit == "deg":
                    out[joint] = target_rad(joint, v, robot_type, path, line, opts.strict)
                else:
                    out[joint] = _target_from_rad(joint, v, robot_type, path, line, opts.strict)
            tables[table] = out
        frames.append(Keyframe(duration, tables["targets"], tables["scales"], source_line=where))
    source = next((s[len("# from ") :] for s in lines.lines[:3] if s.startswith("# from ")), str(path))
    return KeyframeMotion(tuple(frames), robot_type, Execution(execution), name, source=source)


def _target_from_rad(joint: str, v: float, robot_type: RobotId, path: Path, line: int | None, strict: bool) -> float:
    """A radian target: kept bit for bit when in range, else clipped (or an error) like degrees."""
    info = joint_info(robot_type, joint)
    if info.min_rad <= v <= info.max_rad:
        return v
    return target_rad(joint, math.degrees(v), robot_type, path, line, strict)


def _number(value, path: Path, line: int | None, what: str) -> float:
    if type(value) not in (int, float):
        raise FormatError(path, line, f"{what} must be a number, got {value!r}"[:200], "a number")
    v = float(value)
    if not math.isfinite(v):
        raise FormatError(path, line, f"{what} is {v!r}, not a finite number", "a finite number")
    return v


def to_text(motion: KeyframeMotion, angle_unit: str | None = None, path: Path | None = None) -> str:
    """The file text for ``motion``; degrees unless a value has no exact degree form
    (``angle_unit=None``), or the unit asked for."""
    if angle_unit is None:
        exact = all(exact_degrees(v) is not None for f in motion.frames for v in f.targets_rad.values())
        angle_unit = "deg" if exact else "rad"
    out = ["# k2p keyframe motion (.kf.toml): see docs/formats.md. Comments may be added anywhere."]
    source = " ".join(motion.source.split())
    if source and source != str(path):
        out.append(f"# from {source}")
    if angle_unit == "rad":
        out.append("# angles in radians: some values have no exact degree form")
    out += [
        f"format_version = {FORMAT_VERSION}",
        f"robot_type = {motion.robot_type}" if is_nao(motion.robot_type) else f'robot_type = "{motion.robot_type}"',
        f'angle_unit = "{angle_unit}"',
        f'execution = "{motion.execution.value}"',
        f"name = {tomlkit.string(motion.name).as_string()}",
    ]
    order = {n: i for i, n in enumerate(motion.joint_names)}
    for i, frame in enumerate(motion.frames):
        out += ["", f"# frame {i + 1}", "[[frame]]", f"duration_s = {frame.duration_s!r}"]
        if frame.targets_rad:
            out.append("[frame.targets]")
            for joint in sorted(frame.targets_rad, key=order.__getitem__):
                q = frame.targets_rad[joint]
                d = exact_degrees(q) if angle_unit == "deg" else None
                value = q if angle_unit == "rad" else (d if d is not None else math.degrees(q))
                out.append(f"{joint} = {_float(value)}")
        if frame.scales:
            out.append("[frame.scales]")
            for joint in sorted(frame.scales, key=order.__getitem__):
                out.append(f"{joint} = {_float(frame.scales[joint])}")
    return "\n".join(out) + "\n"


def _float(x: float) -> str:
    text = repr(float(x))
    return text if any(c in text for c in ".en") else text + ".0"


def write(motion: KeyframeMotion, path: Path, opts: WriteOptions) -> Mapping[Path, str]:
    return {path: to_text(motion, opts.angle_unit, path)}


def sniff(data: bytes) -> bool:
    head = data[:4096].decode("utf-8", "replace")
    return re.search(r"^\s*format_version\s*=", head, re.M) is not None and "[[frame]]" in data.decode(
        "utf-8", "replace"
    )


SPEC = FormatSpec(
    name="k2p",
    description="k2p native keyframes (TOML)",
    extensions=(".kf.toml", ".toml"),
    read=read,
    write=write,
    sniff=sniff,
)
