"""PDKeyframePlayer: a KeyframeMotion played as PD commands, for robots whose server takes a PD
servo command per joint (``joints.actuation_kind(robot) == "pd"``: RCSSServerMJ's T1).

Each cycle the player sends the pose on the straight line from the previous frame's targets (the
start pose for the first frame) to the current frame's, at the cycle's end, as
``Action.q_target_rad``, and the line's slope as ``Action.joint_velocity_rad_s`` (the servo's
velocity target): the frame's targets are reached at its end, as the Nao's ``reach`` runtime
reaches them. A frame lasts the same number of cycles as in ``player.frame_cycles``. After the
last frame the player holds the last targets (velocity target 0) and reports ``done``. The gains
are the robot's (``t1.table``), sent by the world or agent with every command.
"""

from __future__ import annotations

import numpy as np

from .errors import ConfigError
from .joints import CYCLE_S, actuation_kind, limits_rad
from .keyframe import KeyframeMotion
from .player import frame_cycles
from .policy import Action, Observation


class PDKeyframePlayer:
    """Policy that plays one KeyframeMotion as PD targets (see the module docstring)."""

    def __init__(self, motion: KeyframeMotion) -> None:
        if actuation_kind(motion.robot_type) != "pd":
            raise ConfigError(f"robot {motion.robot_type!r} takes velocity commands: use the KeyframePlayer")
        self.motion = motion
        self.robot_type = motion.robot_type
        self.joint_names = motion.joint_names
        self._lower, self._upper = limits_rad(self.robot_type)
        self._cycles = np.array([frame_cycles(f.duration_s, motion.execution) for f in motion.frames])
        self._starts = np.concatenate([[0], np.cumsum(self._cycles)])
        self.total_cycles = int(self._starts[-1])
        self._targets: np.ndarray | None = None
        self._from: np.ndarray | None = None
        self._n = 0

    def reset(self, obs: Observation) -> None:
        """Start the motion from the pose in ``obs`` (unset joints keep their angle there)."""
        q0 = np.clip(np.asarray(obs.q_rad, dtype=float), self._lower, self._upper)
        self._targets = np.clip(self.motion.target_table_rad(q0), self._lower, self._upper)
        self._from = np.vstack([q0, self._targets[:-1]])
        self._n = 0

    def act(self, obs: Observation) -> Action:
        if self._targets is None or self._from is None:
            self.reset(obs)
        assert self._targets is not None and self._from is not None
        n = self._n
        self._n += 1
        if n >= self.total_cycles:
            return Action(np.zeros(len(self.joint_names)), self._targets[-1].copy(), done=True)
        f = int(np.searchsorted(self._starts, n, side="right") - 1)
        cycles = int(self._cycles[f])
        step = (self._targets[f] - self._from[f]) / cycles
        k = n - int(self._starts[f]) + 1  # cycles of the frame done at this cycle's end
        return Action(step / CYCLE_S, self._from[f] + k * step, done=False)
