"""The standing start: the pose, how the robot is put on the field, and the hold controller.

The pose is a slight crouch (hip pitch +θ, knee −2θ, ankle pitch +θ with θ = 20°, which keeps
the torso upright and the soles flat; MAN's example stance reads 19.7 / −41 / 20.3) with UT
Austin Villa's default arms (raw angles, nao-model-facts.md §6.1; UT skill files use raw
angles). The robot is placed with its torso upright at the origin and its lowest sole point
on the ground, then holds the pose for ``WorldConfig.settle_s`` under UT's P-controller
(0.15 per degree), through the same one-cycle-late actuation as the kick itself.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ..command import UT_P
from ..joints import UT_ARMS_DEG, joint_names

CROUCH_DEG: float = 20.0
HOLD_GAIN_PER_S: float = UT_P * 180.0 / math.pi
"""UT's P = 0.15 (rad/s per degree of error) in rad/s per rad: 8.59 /s."""


def standing_pose_rad(robot_type: int) -> np.ndarray:
    """The standing start pose, canonical order [rad]."""
    names = joint_names(robot_type)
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


def place_on_ground(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    q_rad: np.ndarray,
    joint_qpos_adr: np.ndarray,
    sole_geom_ids: np.ndarray,
    clearance_m: float = 0.0005,
) -> None:
    """Set the joints to ``q_rad``, the torso upright at x = y = 0 and zero velocities, and lift
    the robot so that the lowest corner of its sole geoms is ``clearance_m`` above z = 0."""
    data.qvel[:] = 0.0
    data.qpos[joint_qpos_adr] = q_rad
    data.qpos[0:7] = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    mujoco.mj_kinematics(model, data)
    lowest = min(lowest_point_z(model, data, g) for g in sole_geom_ids)
    data.qpos[2] += clearance_m - lowest
    mujoco.mj_forward(model, data)


_UNIT_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)


def box_corners_world(model: mujoco.MjModel, data: mujoco.MjData, geom_id: int) -> np.ndarray:
    """The 8 corners of a box geom in the world frame, (8, 3) [m], from the current kinematics."""
    rot = data.geom_xmat[geom_id].reshape(3, 3)
    return data.geom_xpos[geom_id] + (_UNIT_CORNERS * model.geom_size[geom_id]) @ rot.T


def lowest_point_z(model: mujoco.MjModel, data: mujoco.MjData, geom_id: int) -> float:
    """Lowest world z of a geom: its lowest corner for a box, its bounding sphere otherwise."""
    if model.geom_type[geom_id] == mujoco.mjtGeom.mjGEOM_BOX:
        return float(box_corners_world(model, data, geom_id)[:, 2].min())
    return float(data.geom_xpos[geom_id][2] - model.geom_rbound[geom_id])
