"""KeyframeMotion: a keyframe file's meaning, whatever format it came from.

A motion is a sequence of frames. Each frame sets targets for some joints at its start and lasts
``duration_s``; joints it does not name keep the target they had (UT's settar semantics; a full
pose per frame is the special case that names every joint). Frames may also set a per-joint gain
scale that stays in force until a later frame changes it (UT's setscale). How targets become joint
velocities is the motion's ``execution`` (the team runtime it was written for):

* ``pcontrol``: UT Austin Villa, v = scale·(0.15·e + 0.01·Δe) with e in degrees, every cycle;
* ``reach``: FC Portugal slots, linear from the frame's start pose to the target, arriving at the
  frame's end;
* ``linear``: RoboNewbie, linear from the current pose over ms/20 − 1 cycles.

Angles are radians. Which joints exist, and their ranges, depends on ``robot_type``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import Enum
from types import MappingProxyType

import numpy as np

from .errors import ConfigError
from .joints import RobotId, check_robot, joint_names, robot_label


class Execution(str, Enum):
    """The runtime a motion's targets are meant for (see the module docstring)."""

    PCONTROL = "pcontrol"
    REACH = "reach"
    LINEAR = "linear"

    @classmethod
    def parse(cls, value: str | Execution) -> Execution:
        try:
            return cls(value)
        except ValueError:
            valid = ", ".join(e.value for e in cls)
            raise ConfigError(f"execution {value!r} is not known; valid: {valid}") from None


def _frozen_mapping(values: Mapping[str, float]) -> Mapping[str, float]:
    return MappingProxyType({str(k): float(v) for k, v in values.items()})


@dataclass(frozen=True)
class Keyframe:
    """One frame: targets (and gain scales) set at its start, then ``duration_s`` of motion.

    ``source_line`` is where the frame came from in its file (for error messages); it takes no
    part in equality.
    """

    duration_s: float
    targets_rad: Mapping[str, float]
    scales: Mapping[str, float] = field(default_factory=dict)
    source_line: int | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "targets_rad", _frozen_mapping(self.targets_rad))
        object.__setattr__(self, "scales", _frozen_mapping(self.scales))
        if not (math.isfinite(self.duration_s) and self.duration_s > 0):
            raise ConfigError(f"frame duration must be a positive number of seconds, got {self.duration_s!r}")
        for name, value in (*self.targets_rad.items(), *self.scales.items()):
            if not math.isfinite(value):
                raise ConfigError(f"joint {name}: value must be finite, got {value!r}")

    def __reduce__(self):
        # MappingProxyType does not pickle; rebuild from plain dicts (process pools need this).
        return (Keyframe, (self.duration_s, dict(self.targets_rad), dict(self.scales), self.source_line))


@dataclass(frozen=True)
class KeyframeMotion:
    """A keyframe motion for one body type; see the module docstring for its meaning."""

    frames: tuple[Keyframe, ...]
    robot_type: RobotId = 0
    execution: Execution = Execution.PCONTROL
    name: str = ""
    source: str = field(default="", compare=False)
    """Where it came from (file path, format), for provenance; not part of equality."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "frames", tuple(self.frames))
        object.__setattr__(self, "execution", Execution.parse(self.execution))
        object.__setattr__(self, "robot_type", check_robot(self.robot_type))
        if not self.frames:
            raise ConfigError("a keyframe motion needs at least one frame")
        valid = set(self.joint_names)
        for i, frame in enumerate(self.frames):
            unknown = (set(frame.targets_rad) | set(frame.scales)) - valid
            if unknown:
                raise ConfigError(
                    f"frame {i}: joint(s) {', '.join(sorted(unknown))} not on a {robot_label(self.robot_type)}; "
                    f"valid: {' '.join(self.joint_names)}"
                )

    @property
    def joint_names(self) -> tuple[str, ...]:
        return joint_names(self.robot_type)

    @property
    def duration_s(self) -> float:
        return float(sum(f.duration_s for f in self.frames))

    @property
    def joints_used(self) -> tuple[str, ...]:
        """Joints that any frame sets, in canonical order."""
        used = {n for f in self.frames for n in f.targets_rad}
        return tuple(n for n in self.joint_names if n in used)

    def target_table_rad(self, start_q_rad: np.ndarray) -> np.ndarray:
        """Absolute targets after each frame, (n_frames, n_joints): unset joints carry over,
        starting from ``start_q_rad`` (the pose the motion starts from)."""
        names = self.joint_names
        current = np.array(start_q_rad, dtype=float).copy()
        if current.shape != (len(names),):
            raise ConfigError(f"start pose must have {len(names)} joints, got shape {current.shape}")
        index = {n: i for i, n in enumerate(names)}
        rows = []
        for frame in self.frames:
            for name, value in frame.targets_rad.items():
                current[index[name]] = value
            rows.append(current.copy())
        return np.array(rows)
