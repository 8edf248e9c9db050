"""A Trajectory as a keyframe motion: one frame per sample, executed with ``reach``.

``reach`` moves linearly from the pose at a frame's start to its targets, arriving at the
frame's end, so a motion of 20 ms frames replays the samples one cycle each (within the speed
limit the trajectory already respects). This is how a retargeted or exported trajectory
becomes a file that ``k2p eval`` can run on any agent that plays keyframes.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ConfigError
from .joints import CYCLE_S, RobotId, max_speed_rad_s
from .keyframe import Execution, Keyframe, KeyframeMotion
from .trajectory import Trajectory


def lead_in_s(
    start_q_rad: np.ndarray, first_q_rad: np.ndarray, robot_type: RobotId, speed_fraction: float = 0.5
) -> float:
    """Whole cycles needed to move from ``start_q_rad`` to ``first_q_rad`` at ``speed_fraction``
    of the speed limit (0 when they are equal)."""
    gap = np.abs(np.asarray(first_q_rad) - np.asarray(start_q_rad))
    if not np.any(gap > 1e-9):
        return 0.0
    seconds = float(np.max(gap / (speed_fraction * max_speed_rad_s(robot_type))))
    return CYCLE_S * max(1, math.ceil(seconds / CYCLE_S - 1e-9))


def keyframes_from_trajectory(
    trajectory: Trajectory,
    *,
    start_q_rad: np.ndarray | None = None,
    name: str = "",
) -> KeyframeMotion:
    """One ``reach`` frame per sample after the first (targets: every joint). With
    ``start_q_rad`` (the pose the player starts from), a first frame moves from it to the
    trajectory's first sample at half the speed limit."""
    t, q = np.asarray(trajectory.time_s), np.asarray(trajectory.q_rad)
    if len(t) < 2:
        raise ConfigError("a trajectory of at least 2 samples is needed to write keyframes")
    names = trajectory.joint_names
    frames = []
    if start_q_rad is not None:
        lead = lead_in_s(start_q_rad, q[0], trajectory.robot_type)
        if lead > 0:
            frames.append(Keyframe(lead, dict(zip(names, q[0], strict=True))))
    for k in range(1, len(t)):
        frames.append(Keyframe(float(t[k] - t[k - 1]), dict(zip(names, q[k], strict=True))))
    return KeyframeMotion(
        tuple(frames),
        robot_type=trajectory.robot_type,
        execution=Execution.REACH,
        name=name or "sampled",
        source=trajectory.source,
    )
