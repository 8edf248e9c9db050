"""What a log holds, per robot and for the ball, frame by frame (our conventions)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..joints import CYCLE_S, joint_names


def resample(
    time_s: np.ndarray, values: np.ndarray, t0: float | None = None, t1: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(grid, values on it): ``values`` (T, K) linearly interpolated every 20 ms from ``t0`` to
    ``t1`` (default: the first and last time)."""
    t0 = float(time_s[0]) if t0 is None else t0
    t1 = float(time_s[-1]) if t1 is None else t1
    grid = t0 + CYCLE_S * np.arange(int(np.floor((t1 - t0) / CYCLE_S + 1e-6)) + 1)
    return grid, np.column_stack([np.interp(grid, time_s, values[:, k]) for k in range(values.shape[1])])


def interpolation_label(step_s: float) -> str:
    """The Trajectory's ``interpolation`` for motions cut from a log of this step."""
    return "log" if step_s <= CYCLE_S + 1e-9 else f"log resampled from {step_s:g} s (linear)"


def _frozen(a) -> np.ndarray:
    arr = np.array(a, dtype=float)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class RobotTrack:
    """One robot over the frames it is in. ``frame`` indexes the log's frames (one per line
    with a scene); ``time_s = frame * step_s``. Angles in radians, canonical joint order."""

    side: str
    team: str
    unum: int
    robot_type: int
    type_source: str
    frame: np.ndarray
    time_s: np.ndarray
    root_pos_world: np.ndarray
    root_quat_wxyz: np.ndarray
    q_rad: np.ndarray
    feet_pos_world: np.ndarray
    """(T, F, 3): foot (and toe) centres, left side first."""
    feet_side: tuple[str, ...]
    exact: np.ndarray
    """(T, J) bool: the joint's parent and child transforms were both sent in that frame."""
    residual_max_rad: float
    """Largest rotation off the hinge axes (0 up to 6 digits for the server's Nao)."""
    anchor_gap_max_m: float
    """Largest joint-anchor mismatch in full frames: the robot's geometry against the model."""

    def __post_init__(self) -> None:
        for name in ("frame", "time_s", "root_pos_world", "root_quat_wxyz", "q_rad", "feet_pos_world"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))
        exact = np.array(self.exact, dtype=bool)
        exact.setflags(write=False)
        object.__setattr__(self, "exact", exact)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return joint_names(self.robot_type)

    @property
    def frames(self) -> int:
        return len(self.frame)

    def runs(self) -> list[np.ndarray]:
        """Row indices of each run of consecutive frames."""
        f = self.frame.astype(int)
        return np.split(np.arange(len(f)), np.flatnonzero(np.diff(f) != 1) + 1)

    @property
    def label(self) -> str:
        return f"{self.side} #{self.unum}" + (f" ({self.team})" if self.team else "")

    def describe(self) -> dict:
        return {
            "side": self.side,
            "team": self.team,
            "unum": self.unum,
            "robot_type": self.robot_type,
            "type_source": self.type_source,
            "frames": self.frames,
            "time_s": [float(self.time_s[0]), float(self.time_s[-1])] if self.frames else None,
            "residual_max_deg": round(float(np.degrees(self.residual_max_rad)), 4),
            "anchor_gap_max_mm": round(1000 * self.anchor_gap_max_m, 3),
        }


@dataclass(frozen=True)
class BallTrack:
    frame: np.ndarray
    time_s: np.ndarray
    pos_world: np.ndarray

    def __post_init__(self) -> None:
        for name in ("frame", "time_s", "pos_world"):
            object.__setattr__(self, name, _frozen(getattr(self, name)))


@dataclass(frozen=True)
class LogContent:
    """A whole imported log."""

    path: str
    step_s: float
    step_source: str
    """``game time``, ``full-scene period``, ``option`` or ``default``."""
    lines: int
    frames: int
    full_frames: int
    skipped_frames: int
    robots: tuple[RobotTrack, ...]
    ball: BallTrack
    teams: dict = field(default_factory=dict)
    warnings: tuple[str, ...] = ()

    def describe(self) -> dict:
        return {
            "path": self.path,
            "step_s": self.step_s,
            "step_source": self.step_source,
            "lines": self.lines,
            "frames": self.frames,
            "full_frames": self.full_frames,
            "skipped_frames": self.skipped_frames,
            "teams": self.teams,
            "ball_frames": len(self.ball.frame),
            "robots": [r.describe() for r in self.robots],
            "warnings": list(self.warnings),
        }
