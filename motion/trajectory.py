"""Trajectory: a dense, timed joint-angle path for one robot (what interpolation produces)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import ConfigError
from .joints import RobotId, check_robot


@dataclass(frozen=True)
class Trajectory:
    """Joint angles sampled at ``time_s``; arrays are read-only copies.

    ``q_target_rad`` (optional) holds the keyframe targets in force at each sample, and
    ``unreached`` the frames whose targets could not be reached in time (interpolation reports).
    """

    time_s: np.ndarray
    """(T,) strictly increasing [s]."""
    q_rad: np.ndarray
    """(T, J) joint angles [rad]."""
    joint_names: tuple[str, ...]
    robot_type: RobotId
    """A Nao body type 0-4 or ``"t1"`` (``joints.RobotId``)."""
    q_target_rad: np.ndarray | None = None
    """(T, J) targets in force [rad], when known."""
    interpolation: str = ""
    source: str = ""
    unreached: tuple[str, ...] = field(default=(), compare=False)
    """Human-readable notes on targets not reached in time (frame, joint, error)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "robot_type", check_robot(self.robot_type))
        object.__setattr__(self, "joint_names", tuple(self.joint_names))
        t = _readonly(self.time_s, "time_s", ndim=1)
        q = _readonly(self.q_rad, "q_rad", ndim=2)
        if q.shape != (t.shape[0], len(self.joint_names)):
            raise ConfigError(
                f"q_rad has shape {q.shape}; expected ({t.shape[0]}, {len(self.joint_names)}) for "
                f"{t.shape[0]} samples of {len(self.joint_names)} joints"
            )
        if t.shape[0] > 1 and not np.all(np.diff(t) > 0):
            raise ConfigError("time_s must be strictly increasing")
        object.__setattr__(self, "time_s", t)
        object.__setattr__(self, "q_rad", q)
        if self.q_target_rad is not None:
            qt = _readonly(self.q_target_rad, "q_target_rad", ndim=2)
            if qt.shape != q.shape:
                raise ConfigError(f"q_target_rad has shape {qt.shape}; expected {q.shape}")
            object.__setattr__(self, "q_target_rad", qt)

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1] - self.time_s[0]) if len(self.time_s) else 0.0

    @property
    def dt_s(self) -> float:
        """Median sample spacing [s]."""
        return float(np.median(np.diff(self.time_s))) if len(self.time_s) > 1 else 0.0

    def qd_rad_s(self) -> np.ndarray:
        """Joint velocities by finite differences (T, J) [rad/s]."""
        if len(self.time_s) < 2:
            return np.zeros_like(self.q_rad)
        return np.gradient(self.q_rad, self.time_s, axis=0)


def _readonly(values: np.ndarray, name: str, ndim: int) -> np.ndarray:
    arr = np.array(values, dtype=float)
    if arr.ndim != ndim:
        raise ConfigError(f"{name} must have {ndim} dimension(s), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ConfigError(f"{name} has non-finite values")
    arr.setflags(write=False)
    return arr
