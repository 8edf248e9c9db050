"""The searched parameters of a keyframe motion and how a parameter vector changes the motion.

Two kinds of source:

* a UT Austin Villa skill (``.skl``) with its parameter files: the parameters are ``$name``
  values of the parameter files (``kick_p1``, ``kick_scale1``, ...), in the files' units (UT's
  kick parameters are degrees and gain offsets). A candidate is the skill re-read with those
  values substituted (textual, as UT does), so its targets are clamped to the joint ranges just as
  the file's own are. The result is written as a parameter file to put after the others.
* any other keyframe file (native ``.kf.toml`` and every format k2p reads): parameters
  ``F.JOINT`` (an offset in degrees added to frame F's target of JOINT; frames counted from 1, as
  in the native file's comments; a joint the frame does not set starts from the target it carries
  over) and ``F.duration_s`` (frame F's duration in seconds, rounded to whole 20 ms cycles). The
  result is written as a keyframe file.

A parameter spec on the command line is ``NAME`` (default bounds) or ``NAME=LOW:HIGH``. Default
bounds: UT values ± max(1, |value|/2); target offsets ±10°; durations 0.5-1.5 × the file's.
The optimisers see the unit box [0, 1]^n; ``values(u)`` maps it onto the bounds.
"""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from k2p.motion.errors import ConfigError
from k2p.motion.fileio import write_atomic
from k2p.motion.formats import load_motion, read_bytes, save_motion
from k2p.motion.formats.common import decode_text
from k2p.motion.formats.ut import choose_skill, parse_skills, resolve_skill
from k2p.motion.formats.ut_params import ParamValue, load_param_values, substitute_tracked, used_params
from k2p.motion.joints import CYCLE_S, joint_info
from k2p.motion.keyframe import KeyframeMotion
from k2p.motion.sources import SourceOptions, load_keyframes


@dataclass(frozen=True)
class Parameter:
    name: str
    low: float
    high: float
    base: float
    unit: str

    def __post_init__(self) -> None:
        if not (math.isfinite(self.low) and math.isfinite(self.high) and self.low < self.high):
            raise ConfigError(
                f"parameter {self.name}: bounds must be finite with LOW < HIGH, got {self.low!r}:{self.high!r}"
            )


def parse_spec(spec: str) -> tuple[str, tuple[float, float] | None]:
    """``NAME`` or ``NAME=LOW:HIGH`` -> (name, bounds or None)."""
    name, sep, rest = spec.partition("=")
    name = name.strip()
    if not name:
        raise ConfigError(f"--params {spec!r}: expected NAME or NAME=LOW:HIGH")
    if not sep:
        return name, None
    try:
        low, high = (float(v) for v in rest.split(":"))
    except ValueError:
        raise ConfigError(f"--params {spec!r}: expected NAME=LOW:HIGH with two numbers") from None
    return name, (low, high)


class SearchSpace:
    """Parameters, the unit-box mapping, and (in subclasses) motion building and writing."""

    kind = ""
    parameters: tuple[Parameter, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)

    @property
    def low(self) -> np.ndarray:
        return np.array([p.low for p in self.parameters])

    @property
    def high(self) -> np.ndarray:
        return np.array([p.high for p in self.parameters])

    @property
    def base(self) -> np.ndarray:
        return np.array([p.base for p in self.parameters])

    def values(self, u: np.ndarray) -> np.ndarray:
        """Parameter values of a point of the unit box (clipped into it)."""
        return self.low + np.clip(np.asarray(u, dtype=float), 0.0, 1.0) * (self.high - self.low)

    def unit(self, values: np.ndarray) -> np.ndarray:
        return (np.asarray(values, dtype=float) - self.low) / (self.high - self.low)

    def named(self, values: np.ndarray) -> dict[str, float]:
        return {n: float(v) for n, v in zip(self.names, values, strict=True)}

    def motion(self, values: np.ndarray) -> KeyframeMotion:
        raise NotImplementedError

    def save(self, values: np.ndarray, path: Path, note: str) -> None:
        raise NotImplementedError

    def describe(self) -> dict:
        """What identifies the space in a journal (a resumed run must match it)."""
        return {"kind": self.kind, "parameters": [p.__dict__ for p in self.parameters]}


def _check_base_in_bounds(params: tuple[Parameter, ...]) -> None:
    for p in params:
        if not p.low <= p.base <= p.high:
            raise ConfigError(
                f"parameter {p.name}: the file's value {p.base:g} is outside the bounds {p.low:g}:{p.high:g}"
            )


class UtSpace(SearchSpace):
    """``$name`` values of UT parameter files (module docstring)."""

    kind = "ut"

    def __init__(
        self,
        skill_path: Path,
        param_files: tuple[Path, ...],
        skill: str | None,
        specs: tuple[str, ...] = (),
        robot_type: int | None = None,
        strict: bool = False,
    ) -> None:
        self.skill_path = Path(skill_path)
        self.param_files = tuple(Path(p) for p in param_files)
        self.skill = skill
        self._raw = decode_text(read_bytes(self.skill_path), self.skill_path)
        self._params = {name: p.value for name, p in load_param_values(self.param_files).items()}
        base_motion = load_motion(
            self.skill_path, fmt="ut", params=self.param_files, skill=skill, robot_type=robot_type, strict=strict
        )
        self.robot_type = base_motion.robot_type
        self._skill_name = base_motion.name
        used = used_params(self._raw)
        names_bounds = [parse_spec(s) for s in specs] or [(n, None) for n in used]
        params = []
        for name, bounds in names_bounds:
            if name not in used:
                raise ConfigError(
                    f"--search {name}: {self.skill_path.name} does not use ${name}; "
                    f"it uses {', '.join(used) or 'no parameters'}"
                )
            try:
                base = float(self._params[name])
            except (KeyError, ValueError):
                raise ConfigError(
                    f"--search {name}: no numeric value for it in "
                    f"{', '.join(p.name for p in self.param_files) or 'the parameter files'}"
                ) from None
            if bounds is None:
                span = max(1.0, abs(base) / 2)
                bounds = (base - span, base + span)
            params.append(Parameter(name, bounds[0], bounds[1], base, "ut"))
        self.parameters = tuple(params)
        _check_base_in_bounds(self.parameters)

    def motion(self, values: np.ndarray) -> KeyframeMotion:
        merged = dict(self._params)
        merged.update({n: repr(float(v)) for n, v in zip(self.names, values, strict=True)})
        values = {name: ParamValue(value, Path("<k2p tune>"), 0) for name, value in merged.items()}
        text, _ = substitute_tracked(self._raw, values, self.skill_path, self.param_files)
        skill = choose_skill(parse_skills(text, self.skill_path), self._skill_name, self.skill_path)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # clipped targets: UT clamps them too, as the file's own
            return resolve_skill(skill, self.robot_type, self.skill_path, strict=False)

    def save(self, values: np.ndarray, path: Path, note: str) -> None:
        lines = [f"# {line}" for line in note.splitlines()]
        lines.append(f"# put after: {' '.join(str(p) for p in self.param_files)}")
        lines += [f"{n}\t{float(v)!r}" for n, v in zip(self.names, values, strict=True)]
        write_atomic(path, "\n".join(lines) + "\n")

    def describe(self) -> dict:
        return {
            **super().describe(),
            "skill_file": str(self.skill_path),
            "skill": self._skill_name,
            "param_files": [str(p) for p in self.param_files],
            "robot_type": self.robot_type,
        }


_FRAME_PARAM = re.compile(r"^(\d+)\.([a-z0-9_]+)$")


class FrameSpace(SearchSpace):
    """Frame target offsets and durations of any keyframe motion (module docstring)."""

    kind = "frames"

    def __init__(self, motion: KeyframeMotion, specs: tuple[str, ...], source_path: Path | None = None) -> None:
        if not specs:
            raise ConfigError(
                "--params: name the frame parameters to search, e.g. 3.rlj3 3.duration_s "
                "(frame 3's right hip pitch offset in degrees and its duration)"
            )
        self.base_motion = motion
        self.source_path = source_path
        from k2p.motion.world.stand import standing_pose_rad  # lazy: the world imports MuJoCo

        self._carried = motion.target_table_rad(standing_pose_rad(motion.robot_type))
        params = []
        for spec in specs:
            name, bounds = parse_spec(spec)
            frame, what = self._parse(name)
            if what == "duration_s":
                base = motion.frames[frame].duration_s
                params.append(Parameter(name, *(bounds or (max(CYCLE_S, 0.5 * base), 1.5 * base)), base, "s"))
            else:
                params.append(Parameter(name, *(bounds or (-10.0, 10.0)), 0.0, "deg"))
        self.parameters = tuple(params)
        _check_base_in_bounds(self.parameters)

    def _parse(self, name: str) -> tuple[int, str]:
        m = _FRAME_PARAM.match(name)
        n = len(self.base_motion.frames)
        if not m or not 1 <= int(m.group(1)) <= n:
            raise ConfigError(f"--search {name}: expected F.JOINT or F.duration_s with a frame F in 1..{n}")
        what = m.group(2)
        if what != "duration_s":
            joint_info(self.base_motion.robot_type, what)  # names the valid joints if not one
        return int(m.group(1)) - 1, what

    def motion(self, values: np.ndarray) -> KeyframeMotion:
        frames = list(self.base_motion.frames)
        index = {j: i for i, j in enumerate(self.base_motion.joint_names)}
        for name, value in zip(self.names, values, strict=True):
            f, what = self._parse(name)
            frame = frames[f]
            if what == "duration_s":
                frames[f] = replace(frame, duration_s=round(max(1, round(float(value) / CYCLE_S)) * CYCLE_S, 6))
                continue
            if value == 0 and what not in frame.targets_rad:
                continue  # the carried-over target, unchanged
            info = joint_info(self.base_motion.robot_type, what)
            start = frame.targets_rad.get(what, self._carried[f, index[what]])
            target = min(info.max_rad, max(info.min_rad, start + math.radians(float(value))))
            frames[f] = replace(frame, targets_rad={**frame.targets_rad, what: target})
        return replace(self.base_motion, frames=tuple(frames))

    def save(self, values: np.ndarray, path: Path, note: str) -> None:
        motion = self.motion(values)
        save_motion(replace(motion, source=note), path)

    def describe(self) -> dict:
        return {
            **super().describe(),
            "source": str(self.source_path or self.base_motion.source),
            "robot_type": self.base_motion.robot_type,
        }


def space_for(path: Path, specs: tuple[str, ...], options: SourceOptions | None = None) -> SearchSpace:
    """The search space of a keyframe file read under ``options`` (the commands' --from,
    --params, --skill, --robot-type, --strict): UT ``$`` parameters for a UT skill file (``.skl``,
    or ``--from ut``), frames otherwise. The file's warnings (clipped targets ...) are the caller's."""
    path, options = Path(path), options or SourceOptions()
    if options.fmt == "ut" or (options.fmt is None and path.suffix.lower() == ".skl"):
        return UtSpace(path, options.params, options.skill, specs, options.robot_type, options.strict)
    return FrameSpace(load_keyframes(path, options), specs, path)
