"""The reference kick: the clone's actions cycle by cycle, and where it ends.

The clone (``k2p.imitation.policy.ClonePolicy`` under its reach law) aims at cycle n at its net's
pose for t_n + 2 cycles (a PD robot's clone: t_n + 1 cycle, its PD target) and ends at the first
cycle n whose next pose is flagged (flag > 0.5) or lies past the trained duration. A PD robot's
clone also sends the slope from its pose at t_n, so the reference keeps the net's pose at 0
(``start_rad``), where the first slope starts. ``Reference`` holds those targets as plain arrays, so the
kick worlds (in worker processes, without torch) can use them for RRR and RISD.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from k2p.imitation.network import CloneNet
from k2p.motion.joints import CYCLE_S, actuation_kind, limits_rad

from .observation import aim_cycles

MAX_KICK_S: float = 30.0


@dataclass(frozen=True)
class Reference:
    robot_type: int
    kick_cycles: int
    """Cycles the agent acts for; from then on the last target is held."""
    targets_rad: np.ndarray
    """(kick_cycles, J): the clone's action (pose to reach) at each cycle [rad]."""
    start_rad: np.ndarray | None = None
    """(J,) a PD robot's: the clone's pose at time 0, the start of its first PD slope [rad]."""

    def to_arrays(self) -> dict:
        return {
            "robot_type": self.robot_type,
            "kick_cycles": self.kick_cycles,
            "targets_rad": self.targets_rad,
            "start_rad": self.start_rad,
        }


@torch.no_grad()
def clone_reference(net: CloneNet) -> Reference:
    """The clone's kick as ``ClonePolicy`` plays it (same float32 inputs, same end rule)."""
    c = net.config
    j, dt, aim = c.n_joints, c.cycle_s, aim_cycles(c.robot_type)
    lower, upper = limits_rad(c.robot_type)
    net = net.eval()
    targets = []
    for n in range(round(MAX_KICK_S / CYCLE_S)):
        t = n * CYCLE_S
        y = net(torch.from_numpy(np.array([[t + aim * dt], [t + dt]], dtype=np.float32))).numpy().astype(float)
        if y[1, j] > 0.5 or t + dt > c.duration_s + 1e-9:
            break
        targets.append(np.clip(y[0, :j], lower, upper))
    start = None
    if actuation_kind(c.robot_type) == "pd":
        start = net(torch.zeros((2, 1), dtype=torch.float32)).numpy().astype(float)[0, :j]
    return Reference(c.robot_type, len(targets), np.array(targets).reshape(len(targets), j), start)


KICKS_PER_UPDATE: int = 2
"""An update's cycles per env by default: two of the reference's kicks, so every update ends
episodes and scores them."""


def default_steps_per_env(reference: Reference, kicks: int = KICKS_PER_UPDATE) -> int:
    return kicks * reference.kick_cycles


def fixed_length_reference(reference: Reference, duration_s: float) -> Reference:
    """A reference of another kick length (scratch actors): the targets are cut or their last
    row is repeated."""
    cycles = max(1, round(duration_s / CYCLE_S))
    rows = reference.targets_rad
    idx = np.minimum(np.arange(cycles), len(rows) - 1)
    return Reference(reference.robot_type, cycles, rows[idx], reference.start_rad)
