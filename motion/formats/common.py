"""What every format module shares: read/write options, warnings, angle and duration helpers."""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import ConfigError, FormatError
from ..joints import CYCLE_S, RobotId, check_robot_type, joint_info, joint_names
from ..keyframe import KeyframeMotion

MAX_FILE_BYTES = 16 * 1024 * 1024
"""Larger inputs are refused: no keyframe file is anywhere near this size."""


class FormatWarning(UserWarning):
    """A reader or writer changed or dropped something (clipped target, dropped joint, lost field)."""

    def __init__(self, path: str | Path | None, line: int | None, message: str) -> None:
        self.path = str(path) if path is not None else "<input>"
        self.line = line
        self.message = message
        where = self.path if line is None else f"{self.path}:{line}"
        super().__init__(f"{where}: {message}")


class ChoiceNote(FormatWarning):
    """Not a problem: what a reader chose where the file offers several (the first UT skill),
    so that the command can say which it picked."""


class ClipWarning(FormatWarning):
    """A target outside its joint's range was clipped to the range (as UT and FCP runtimes do)."""

    def __init__(self, path, line, joint: str, value_deg: float, limit_deg: float) -> None:
        self.joint = joint
        self.value_deg = value_deg
        self.limit_deg = limit_deg
        super().__init__(
            path, line, f"joint {joint}: target {value_deg:g} deg is outside its range; clipped to {limit_deg:g}"
        )


@dataclass(frozen=True)
class ReadOptions:
    """Options of ``load_motion`` (see there)."""

    robot_type: int | None = None
    params: tuple[Path, ...] = ()
    skill: str | None = None
    strict: bool = False

    def __post_init__(self) -> None:
        if self.robot_type is not None:
            check_robot_type(self.robot_type)
        object.__setattr__(self, "params", tuple(Path(p) for p in self.params))


@dataclass(frozen=True)
class WriteOptions:
    """Options of ``save_motion``: ``angle_unit`` (native: None = degrees when exact, else
    radians), ``params_path`` (UT: write values as ``$name`` into this parameter file)."""

    angle_unit: str | None = None
    params_path: Path | None = None

    def __post_init__(self) -> None:
        if self.angle_unit not in (None, "deg", "rad"):
            raise ConfigError(f"angle unit {self.angle_unit!r} is not known; valid: deg, rad")
        if self.params_path is not None:
            object.__setattr__(self, "params_path", Path(self.params_path))


Reader = Callable[[bytes, Path, ReadOptions], KeyframeMotion]
Writer = Callable[[KeyframeMotion, Path, WriteOptions], Mapping[Path, str]]
Sniffer = Callable[[bytes], bool]


@dataclass(frozen=True)
class FormatSpec:
    """One registered format: its ``--from``/``--to`` name, extensions, reader, writer, sniffer."""

    name: str
    description: str
    extensions: tuple[str, ...]
    read: Reader
    write: Writer | None = None
    sniff: Sniffer | None = None
    uses_params: bool = False


def decode_text(data: bytes, path: Path) -> str:
    """UTF-8 text (a BOM is dropped); other encodings are an error naming the line."""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise FormatError(path, line, "the file is not UTF-8 text", "a UTF-8 text file") from None
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise FormatError(path, line, "the file contains a NUL byte", "a text file")
    return text


def finite(value: float, path: Path, line: int | None, what: str) -> float:
    if not math.isfinite(value):
        raise FormatError(path, line, f"{what} is {value!r}, not a finite number", "a finite number")
    return float(value)


def parse_number(token: str, path: Path, line: int | None, what: str) -> float:
    """A plain decimal number (no inf/nan, no Python literal extras like '_')."""
    token = token.strip()
    if not _NUMBER.fullmatch(token):
        raise FormatError(path, line, f"{what} {token[:40]!r} is not a number", "a decimal number")
    return finite(float(token), path, line, what)


_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")


def target_rad(joint: str, value_deg: float, robot_type: RobotId, path: Path, line: int | None, strict: bool) -> float:
    """A joint target from degrees: finite, and inside the joint range (clipped with a
    ``ClipWarning``, or an error when ``strict``). Every reader converts with this function so
    that a value written as ``repr(degrees)`` reads back bit for bit."""
    finite(value_deg, path, line, f"joint {joint} target")
    info = joint_info(robot_type, joint)
    lo_deg, hi_deg = math.degrees(info.min_rad), math.degrees(info.max_rad)
    rad = math.radians(value_deg)
    if info.min_rad <= rad <= info.max_rad:
        return rad
    limit = info.min_rad if rad < info.min_rad else info.max_rad
    if strict:
        raise FormatError(
            path,
            line,
            f"joint {joint}: target {value_deg:g} deg is outside its range",
            f"a value in [{lo_deg:g}, {hi_deg:g}] deg (or strict=False to clip)",
        )
    warnings.warn(ClipWarning(path, line, joint, value_deg, math.degrees(limit)), stacklevel=2)
    return limit


def exact_degrees(q_rad: float) -> float | None:
    """The shortest double ``d`` with ``math.radians(d) == q_rad``, or None if none exists
    (some radian values have no exact degree double)."""
    d0 = math.degrees(q_rad)
    if not math.isfinite(d0):
        return None
    candidates = [d0]
    up = down = d0
    for _ in range(6):
        up, down = math.nextafter(up, math.inf), math.nextafter(down, -math.inf)
        candidates += [up, down]
    good = [d for d in candidates if math.radians(d) == q_rad]
    return min(good, key=lambda d: (len(repr(d)), abs(d - d0))) if good else None


def degrees_text(q_rad: float) -> str:
    """Degrees as text that reads back to ``q_rad`` exactly when possible (else the nearest)."""
    d = exact_degrees(q_rad)
    return repr(d if d is not None else math.degrees(q_rad))


def ut_cycles(wait_s: float) -> int:
    """Cycles a UT state lasts for ``wait t``: left at the first cycle with elapsed >= t - 1e-4
    (skill.cc), at least one cycle."""
    if wait_s <= CYCLE_S:
        return 1
    return max(1, math.ceil((wait_s - 1e-4) / CYCLE_S - 1e-9))


def ut_duration_s(wait_s: float) -> float:
    return ut_cycles(wait_s) / 50.0


def robot_type_from_name(path: Path) -> int | None:
    """A body type named in a file or folder name: ``_t3``/``t3_`` (UT, Apollo), ``r3`` folder (FCP)."""
    m = re.search(r"(?:^|[_\-.])t([0-4])(?:$|[_\-.])", path.stem)
    if m:
        return int(m.group(1))
    if re.fullmatch(r"r[0-4]", path.parent.name):
        return int(path.parent.name[1])
    return None


_HEADER_TYPE = re.compile(r"^\s*(?:#|<!--|//)\s*robot type ([0-4])\b", re.M)


def robot_type_from_header(text: str) -> int | None:
    """The body type k2p's writers state in a comment near the top (``# robot type 4`` in a UT
    skill, ``<!-- robot type 4; ... -->`` in an FCP slot file), so a converted file keeps it."""
    m = _HEADER_TYPE.search(text[:4096])
    return int(m.group(1)) if m else None


def pick_robot_type(opts: ReadOptions, *guesses: int | None) -> int:
    if opts.robot_type is not None:
        return opts.robot_type
    for g in guesses:
        if g is not None:
            return g
    return 0


def drop_warning(path: Path, dropped: Mapping[str, Sequence[int | None]], why: str) -> None:
    """One warning listing dropped joints and the lines they appeared on (where known)."""
    if not dropped:
        return
    parts = []
    for name, lines in dropped.items():
        known = sorted({n for n in lines if n is not None})
        shown = ",".join(str(n) for n in known[:5]) or "?"
        parts.append(f"{name} (line {shown}{'…' if len(known) > 5 else ''})")
    warnings.warn(FormatWarning(path, None, f"dropped {', '.join(parts)}: {why}"), stacklevel=3)


def has_joint(robot_type: int, name: str) -> bool:
    return name in joint_names(robot_type)
