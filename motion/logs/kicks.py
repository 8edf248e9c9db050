"""Kicks in a log: frames where the ball's speed jumps next to one of a robot's feet.

Ball speed is the backward difference of its positions, ``|p_k − p_{k−1}| / Δt``, so frame k is
the first in which the ball has left its spot. A kick is a frame where the speed rises by at
least ``min_jump_m_s`` to at least ``min_speed_m_s`` while the ball is within
``max_foot_distance_m`` of a foot (or toe) centre of the robot, at k or k−1; detections closer
than ``merge_s`` are one kick; a ball faster than ``max_speed_m_s`` was moved, not kicked. The
kick's frame is where the ball began to move (`_onset`: a contact can start within a log step).

`cut_kick` takes the robot's joint angles from ``before_s`` before to ``after_s`` after the kick,
resampled to 50 Hz, as a Trajectory starting at t = 0; if the robot stood still (every joint
slower than ``rest_speed_rad_s`` for ``rest_s``) in that time, the cut starts where it last began
to move, so that the motion starts from a pose held at rest, as a keyframe kick does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from ..joints import CYCLE_S
from ..trajectory import Trajectory
from .tracks import BallTrack, RobotTrack, interpolation_label, resample

ONSET_SPEED_M_S = 0.2
"""A ball this fast in the frames before a jump was already being kicked."""


@dataclass(frozen=True)
class KickConfig:
    min_speed_m_s: float = 1.0
    max_speed_m_s: float = 20.0
    """Faster is a relocation (the trainer, a kick-off reset), not a kick."""
    min_jump_m_s: float = 0.8
    max_foot_distance_m: float = 0.2
    merge_s: float = 1.0
    before_s: float = 4.0
    after_s: float = 1.5
    rest_speed_rad_s: float = 0.05
    rest_s: float = 0.2

    def __post_init__(self) -> None:
        for name in ("min_speed_m_s", "max_speed_m_s", "min_jump_m_s", "max_foot_distance_m", "merge_s"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"kick {name} must be > 0, got {v!r}")
        for name in ("before_s", "after_s", "rest_speed_rad_s", "rest_s"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ConfigError(f"kick {name} must be >= 0 s, got {v!r}")


@dataclass(frozen=True)
class Kick:
    """One kick: who, with which foot, when (log frame and time) and how fast the ball left."""

    side: str
    unum: int
    foot: str
    frame: int
    time_s: float
    ball_speed_m_s: float
    foot_distance_m: float

    def describe(self) -> dict:
        return {
            "side": self.side,
            "unum": self.unum,
            "foot": self.foot,
            "frame": self.frame,
            "time_s": round(self.time_s, 4),
            "ball_speed_m_s": round(self.ball_speed_m_s, 3),
            "foot_distance_m": round(self.foot_distance_m, 4),
        }


def ball_speed(ball: BallTrack, step_s: float) -> tuple[np.ndarray, np.ndarray]:
    """(frames, speed) for every frame whose predecessor also has the ball."""
    f = ball.frame.astype(int)
    ok = np.flatnonzero(np.diff(f) == 1) + 1
    v = np.linalg.norm(ball.pos_world[ok] - ball.pos_world[ok - 1], axis=1) / step_s
    return f[ok], v


def find_kicks(
    robots: tuple[RobotTrack, ...] | list[RobotTrack], ball: BallTrack, step_s: float, config: KickConfig = KickConfig()
) -> list[Kick]:
    """Every kick by one of ``robots`` (see the module docstring), in time order."""
    frames, speed = ball_speed(ball, step_s)
    before = np.concatenate([[0.0], speed[:-1]])
    contiguous = np.concatenate([[False], np.diff(frames) == 1])
    before = np.where(contiguous, before, 0.0)
    candidates = np.flatnonzero(
        (speed >= config.min_speed_m_s)
        & (speed <= config.max_speed_m_s)
        & (speed - before >= config.min_jump_m_s)
        & (before <= config.max_speed_m_s)
    )
    ball_at = {int(f): p for f, p in zip(ball.frame.astype(int), ball.pos_world, strict=True)}
    kicks: list[Kick] = []
    for i in candidates:
        k = int(frames[_onset(int(i), speed, contiguous)])
        best: tuple[float, RobotTrack, str] | None = None
        for robot in robots:
            rows = {int(f): n for n, f in enumerate(robot.frame.astype(int))}
            for fr in (k - 1, k):
                if fr in rows and fr in ball_at:
                    d = np.linalg.norm(robot.feet_pos_world[rows[fr]] - ball_at[fr], axis=1)
                    j = int(np.argmin(d))
                    if best is None or d[j] < best[0]:
                        best = (float(d[j]), robot, robot.feet_side[j])
        if best is None or best[0] > config.max_foot_distance_m:
            continue
        if kicks and k * step_s - kicks[-1].time_s < config.merge_s:
            continue
        kicks.append(Kick(best[1].side, best[1].unum, best[2], k, k * step_s, float(speed[i]), best[0]))
    return kicks


def _onset(i: int, speed: np.ndarray, contiguous: np.ndarray) -> int:
    """The frame where the ball began to move: up to 2 frames before the jump at ``i`` when those
    already show it moving (a contact that began within a log step), else ``i``."""
    j = i
    while j > 0 and i - j < 2 and contiguous[j] and speed[j - 1] >= max(ONSET_SPEED_M_S, 0.1 * speed[i]):
        j -= 1
    return j


def cut_kick(
    robot: RobotTrack, kick: Kick, step_s: float, config: KickConfig = KickConfig(), source: str = ""
) -> Trajectory:
    """The robot's joint angles around ``kick`` at 50 Hz, time from 0 (within one run of frames)."""
    f = robot.frame.astype(int)
    run = next((r for r in robot.runs() if f[r[0]] <= kick.frame <= f[r[-1]]), None)
    if run is None:
        raise ConfigError(f"{robot.label} is not in the log at the kick's frame {kick.frame}")
    t = robot.time_s[run]
    t0 = max(float(t[0]), kick.time_s - config.before_s)
    t1 = min(float(t[-1]), kick.time_s + config.after_s)
    grid, q = resample(t, robot.q_rad[run], t0, t1)
    if len(grid) < 2:
        raise ConfigError(f"the kick at {kick.time_s:.2f} s leaves fewer than 2 samples to cut")
    start = _motion_start(q, int(round((kick.time_s - t0) / CYCLE_S)), config)
    grid, q = grid[start:], q[start:]
    return Trajectory(
        time_s=grid - t0,
        q_rad=q,
        joint_names=robot.joint_names,
        robot_type=robot.robot_type,
        interpolation=interpolation_label(step_s),
        source=source,
    )


def _motion_start(q_rad: np.ndarray, kick_index: int, config: KickConfig) -> int:
    """The last sample before ``kick_index`` that ends a rest of ``rest_s`` (0 if none)."""
    speed = np.abs(np.diff(q_rad, axis=0)).max(axis=1) / CYCLE_S
    still = speed < config.rest_speed_rad_s
    need = max(1, int(round(config.rest_s / CYCLE_S)))
    run = 0
    start = 0
    for i in range(min(kick_index, len(still))):
        run = run + 1 if still[i] else 0
        if run >= need:
            start = i + 1
    return start
