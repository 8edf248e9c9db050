"""SimSpark actuation: one velocity command per joint and cycle, realised one cycle late,
clamped to the speed limit, and not taken by a joint that sits at a stop.

The server writes each command into the ODE hinge motor (dParamVel) in the cycle after the
percept it answers; the motor keeps it until a new one arrives (nao-model-facts.md §1.3).
Since SimSpark 0.3.2 a new velocity is not applied while the joint is at or beyond its range,
so the previous motor velocity stays. In the server the stop is elastic (Bounce 1, StopERP
0.8): a joint driven into a stop is thrown back inside, where the next command is taken. Our
MuJoCo stops are soft, so a joint pushed into one stays just beyond it; the literal rule would
then lock it there for ever. We keep the rule for commands that push further into the stop and
let a command that moves the joint back into range through (``stop_rule="server"``), which is
what the elastic stop achieves in the server.

The state is a pair of arrays, no MuJoCo: the kick world feeds ``motor_velocity`` to the
velocity actuators; the kinematic execution uses the same object.
"""

from __future__ import annotations

import numpy as np

from ..joints import RobotId, limits_rad, max_speed_rad_s

STOP_TOLERANCE_RAD: float = 1e-6
"""A joint within this of its range's end counts as at the stop."""


class Actuation:
    """Per-robot actuation state: the command in flight and the motor velocity in force."""

    def __init__(self, robot_type: RobotId, stop_rule: str = "server") -> None:
        self.lower_rad, self.upper_rad = limits_rad(robot_type)
        self.max_speed_rad_s = max_speed_rad_s(robot_type)
        self.stop_rule = stop_rule
        n = len(self.lower_rad)
        self.pending_rad_s = np.zeros(n)
        """The command received this cycle; it reaches the motor next cycle."""
        self.motor_velocity_rad_s = np.zeros(n)
        """The velocity the motors track during the current cycle."""

    def reset(self, motor_velocity_rad_s: np.ndarray | None = None) -> None:
        n = len(self.lower_rad)
        self.pending_rad_s = np.zeros(n)
        self.motor_velocity_rad_s = np.zeros(n) if motor_velocity_rad_s is None else np.array(motor_velocity_rad_s)

    def clamp(self, command_rad_s: np.ndarray) -> np.ndarray:
        """The server's clamp to ± the joint's speed limit."""
        return np.clip(command_rad_s, -self.max_speed_rad_s, self.max_speed_rad_s)

    def at_stop(self, q_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(at the lower stop, at the upper stop) per joint."""
        return q_rad <= self.lower_rad + STOP_TOLERANCE_RAD, q_rad >= self.upper_rad - STOP_TOLERANCE_RAD

    def advance(self, command_rad_s: np.ndarray, q_rad: np.ndarray) -> np.ndarray:
        """Start a cycle: the command received last cycle reaches the motors (unless the stop
        rule blocks it), ``command_rad_s`` (this cycle's) goes in flight. ``q_rad`` is the
        measured angle at the start of the cycle. Returns the motor velocities for the cycle."""
        arriving = self.pending_rad_s
        if self.stop_rule == "server":
            low, high = self.at_stop(q_rad)
            blocked = (low & (arriving < 0)) | (high & (arriving > 0))
            self.motor_velocity_rad_s = np.where(blocked, self.motor_velocity_rad_s, arriving)
        else:
            self.motor_velocity_rad_s = arriving.copy()
        self.pending_rad_s = self.clamp(np.asarray(command_rad_s, dtype=float))
        return self.motor_velocity_rad_s
