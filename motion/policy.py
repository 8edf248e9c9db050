"""The Policy contract: anything that can kick (keyframe player, clone, fine-tuned network).

Every 20 ms cycle the world hands the policy an ``Observation`` (what the agent perceives after
cycle n) and the policy returns an ``Action``: one angular velocity command per joint, as the
server takes it, plus the joint targets it is tracking (for plots, datasets and cloning). The
world applies the command one cycle late and clamps it to the speed limit, as the server does.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from .joints import RobotId


@dataclass(frozen=True)
class Observation:
    """What the agent knows at the start of a control cycle. Frames: world x forward (the kick
    direction), y left, z up. Quaternions are wxyz."""

    time_s: float
    """Time since the motion started [s] (0 at the first cycle)."""
    step: int
    """Control cycle index since the motion started."""
    q_rad: np.ndarray
    """Measured joint angles, canonical order (n_joints,)."""
    qd_rad_s: np.ndarray
    """Measured joint velocities (n_joints,)."""
    torso_pos_world: np.ndarray
    """Torso centre position (3,) [m]."""
    torso_quat_wxyz: np.ndarray
    """Torso orientation (4,)."""
    torso_angvel_local_rad_s: np.ndarray
    """Gyro: torso angular velocity in the torso frame (3,) [rad/s]."""
    ball_pos_world: np.ndarray
    """Ball centre (3,) [m]."""
    ball_vel_world: np.ndarray
    """Ball velocity (3,) [m/s]."""


@dataclass(frozen=True)
class Action:
    """One cycle's command."""

    joint_velocity_rad_s: np.ndarray
    """Angular velocity command per joint, canonical order (n_joints,) [rad/s]; the world clamps
    it to the server's limit."""
    q_target_rad: np.ndarray
    """The joint targets being tracked (n_joints,) [rad]."""
    done: bool = False
    """The motion has ended (the network's "ended" flag, the last keyframe's end)."""


@runtime_checkable
class Policy(Protocol):
    """A kick source. ``reset`` is called with the first observation of every episode."""

    @property
    def robot_type(self) -> RobotId:
        """A Nao body type 0-4 or ``"t1"`` (read-only here: an ``int`` attribute satisfies it)."""
        ...

    joint_names: tuple[str, ...]

    def reset(self, obs: Observation) -> None: ...

    def act(self, obs: Observation) -> Action: ...
