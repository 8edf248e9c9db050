"""The standing start: the pose and the hold controller (numpy only; placing the robot on the
field, which needs MuJoCo, is ``placement.py``).

The pose is a slight crouch (hip pitch +θ, knee −2θ, ankle pitch +θ with θ = 20°, which keeps
the torso upright and the soles flat; MAN's example stance reads 19.7 / −41 / 20.3) with UT
Austin Villa's default arms (raw angles, nao-model-facts.md §6.1; UT skill files use raw
angles). The robot is placed with its torso upright at the origin and its lowest sole point
on the ground (``placement.place_on_ground``), then holds the pose for ``WorldConfig.settle_s`` under UT's P-controller
(0.15 per degree), through the same one-cycle-late actuation as the kick itself.
"""

from __future__ import annotations

import math

import numpy as np

from ..command import UT_P
from ..joints import UT_ARMS_DEG, RobotId, is_nao, joint_names
from ..t1 import table as t1_table

CROUCH_DEG: float = 20.0
HOLD_GAIN_PER_S: float = UT_P * 180.0 / math.pi
"""UT's P = 0.15 (rad/s per degree of error) in rad/s per rad: 8.59 /s."""


def standing_pose_rad(robot_type: RobotId) -> np.ndarray:
    """The standing start pose, canonical order [rad] (the T1's: ``t1.table.STAND_DEG``)."""
    names = joint_names(robot_type)
    if not is_nao(robot_type):
        return np.radians([t1_table.STAND_DEG.get(n, 0.0) for n in names])
    pose_deg = dict.fromkeys(names, 0.0)
    pose_deg.update(UT_ARMS_DEG)
    for side in "lr":
        pose_deg[f"{side}lj3"] = CROUCH_DEG
        pose_deg[f"{side}lj4"] = -2.0 * CROUCH_DEG
        pose_deg[f"{side}lj5"] = CROUCH_DEG
    return np.radians([pose_deg[n] for n in names])


def hold_velocity_rad_s(q_target_rad: np.ndarray, q_rad: np.ndarray) -> np.ndarray:
    """UT's P-controller on the angle error (no D term: the pose does not change)."""
    return HOLD_GAIN_PER_S * (q_target_rad - q_rad)
