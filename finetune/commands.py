"""From an action to the server's velocity command, and the hold after the kick.

One ``Commander`` per kick is shared by the training env and the evaluated policy, so both
turn actions into commands identically. The laws are the project's own (not copies):

* ``reach``: the clone's law (``k2p.motion.command.reach_velocity`` over one cycle): the action is
  the pose to reach one cycle after the command arrives; the hybrid start sends the clone's commands;
* ``pcontrol``: the keyframe player's UT P-control (``k2p.motion.command.UTHold``);
* ``angle_speed``: the team paper's form, per joint a desired angle and a maximum speed as a
  fraction of the joint's limit: v = clip((target − q)/dt, ±fraction·limit).

Every command is clamped to the joint's speed limit. After ``kick_cycles`` the kick has ended:
the last target is held with UT's P-controller, as the clone and the keyframe player do.

A PD robot (``joints.actuation_kind`` ``pd``, the T1) takes ``reach`` only, as its clone sends it:
the action is the PD target q* (the pose at the end of the cycle), the velocity target dq* the
slope from the previous cycle's q* (at the first cycle from ``start_rad``, the clone's pose at 0,
else the measured pose); after the kick the last q* is held with dq* = 0.
"""

from __future__ import annotations

import numpy as np

from k2p.motion.command import UTHold, reach_velocity
from k2p.motion.joints import CYCLE_S, actuation_kind, limits_rad, max_speed_rad_s


def action_size(kind: str, n_joints: int) -> int:
    return 2 * n_joints if kind == "angle_speed" else n_joints


class Commander:
    """Command law state for one kick (see the module docstring)."""

    def __init__(self, kind: str, robot_type, kick_cycles: int, start_rad: np.ndarray | None = None) -> None:
        self.kind = kind
        self.kick_cycles = kick_cycles
        self.pd = actuation_kind(robot_type) == "pd"
        if self.pd and kind != "reach":
            from k2p.motion.errors import ConfigError

            raise ConfigError(f"action {kind!r}: robot {robot_type!r} takes PD commands; valid: reach")
        self.start_rad = None if start_rad is None else np.asarray(start_rad, dtype=float)
        self.lower_rad, self.upper_rad = limits_rad(robot_type)
        self.max_speed_rad_s = max_speed_rad_s(robot_type)
        self.n_joints = len(self.lower_rad)
        self.reset()

    def reset(self) -> None:
        self.previous_rad_s = np.zeros(self.n_joints)
        self.last_target_rad: np.ndarray | None = None
        self.hold = UTHold()

    def done(self, step: int) -> bool:
        return step >= self.kick_cycles

    def command(self, step: int, action: np.ndarray | None, q_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(velocity command [rad/s], target [rad]) for cycle ``step`` (a PD robot's: dq* and q*);
        ``action`` is ignored once the kick has ended."""
        if self.pd:
            return self._pd_command(step, action, q_rad)
        j = self.n_joints
        if self.done(step):
            target = q_rad.copy() if self.last_target_rad is None else self.last_target_rad
            v = self.hold.velocity(target, q_rad)
        else:
            a = np.asarray(action, dtype=float)
            target = np.clip(a[:j], self.lower_rad, self.upper_rad)
            if self.kind == "reach":
                v = reach_velocity(target, q_rad, self.previous_rad_s, 1, CYCLE_S)
                self.hold.track(target, q_rad)
            elif self.kind == "pcontrol":
                v = self.hold.velocity(target, q_rad)
            else:
                limit = np.clip(a[j:], 0.0, 1.0) * self.max_speed_rad_s
                v = np.clip((target - q_rad) / CYCLE_S, -limit, limit)
                self.hold.track(target, q_rad)
            self.last_target_rad = target
        v = np.clip(v, -self.max_speed_rad_s, self.max_speed_rad_s)
        self.previous_rad_s = v
        return v, target

    def _pd_command(self, step: int, action: np.ndarray | None, q_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if self.done(step):
            held = q_rad.copy() if self.last_target_rad is None else self.last_target_rad
            return np.zeros(self.n_joints), held
        target = np.clip(np.asarray(action, dtype=float)[: self.n_joints], self.lower_rad, self.upper_rad)
        start = self.last_target_rad
        if start is None:
            start = self.start_rad if self.start_rad is not None else q_rad
        dq = np.clip((target - start) / CYCLE_S, -self.max_speed_rad_s, self.max_speed_rad_s)
        self.last_target_rad = target
        return dq, target
