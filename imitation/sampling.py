"""Sampling a time (or phase) clone on the control grid: its joint path, flag and speeds."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from k2p.motion.errors import ConfigError
from k2p.motion.joints import max_speed_rad_s

from .network import CloneNet


@dataclass(frozen=True)
class CloneSamplesOnGrid:
    """The net at t = 0, dt, 2 dt, ... up to the first sample that ends the motion."""

    time_s: np.ndarray
    """(K,) [s]."""
    q_rad: np.ndarray
    """(K, J) [rad]."""
    end_flag: np.ndarray
    """(K,) raw flag output."""
    end_index: int
    """Index of that sample (K - 1)."""


def net_input(net: CloneNet, time_s: np.ndarray) -> torch.Tensor:
    """Input rows for a time or phase net at the given times [s]."""
    config = net.config
    t = np.asarray(time_s, dtype=float)
    if config.input == "state":
        raise ConfigError("a state clone depends on the measured joints; sample it in the world instead")
    x = t / config.duration_s if config.input == "phase" else t
    return torch.as_tensor(x[:, None], dtype=torch.float32)


def sample_on_grid(net: CloneNet, dt_s: float | None = None) -> CloneSamplesOnGrid:
    """Sample ``net`` every ``dt_s`` (default: its control cycle) from 0, cut at the first sample
    that ends the motion: its flag is > 0.5, or it lies beyond the trained duration (the policy
    applies the same rule)."""
    dt = net.config.cycle_s if dt_s is None else dt_s
    n = int(np.ceil(net.config.duration_s / dt - 1e-9)) + 1
    t = np.arange(n + 1) * dt
    with torch.no_grad():
        y = net(net_input(net, t)).double().numpy()
    j = net.config.n_joints
    ended = np.flatnonzero((y[:, j] > 0.5) | (t > net.config.duration_s + 1e-9))
    end = int(ended[0])
    return CloneSamplesOnGrid(t[: end + 1], y[: end + 1, :j], y[: end + 1, j], end)


def speed_ratio(net: CloneNet) -> float:
    """Largest |Δq| / dt over the control grid, as a fraction of each joint's speed limit
    (≤ 1: every step of the path can be commanded)."""
    grid = sample_on_grid(net)
    if len(grid.time_s) < 2:
        return 0.0
    speed = np.abs(np.diff(grid.q_rad, axis=0)) / np.diff(grid.time_s)[:, None]
    return float((speed / max_speed_rad_s(net.config.robot_type)).max())
