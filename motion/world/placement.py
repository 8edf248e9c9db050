"""Putting the robot on the field: its lowest sole point on the ground, from the MuJoCo model."""

from __future__ import annotations

import mujoco
import numpy as np

_UNIT_CORNERS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)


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


def box_corners(pos: np.ndarray, rot: np.ndarray, half_sizes: np.ndarray) -> np.ndarray:
    """The 8 corners (8, 3) of a box of ``half_sizes`` at ``pos`` turned by ``rot`` (3, 3)."""
    return pos + (_UNIT_CORNERS * half_sizes) @ rot.T


def box_corners_world(model: mujoco.MjModel, data: mujoco.MjData, geom_id: int) -> np.ndarray:
    """The 8 corners of a box geom in the world frame, (8, 3) [m], from the current kinematics."""
    return box_corners(data.geom_xpos[geom_id], data.geom_xmat[geom_id].reshape(3, 3), model.geom_size[geom_id])


def lowest_point_z(model: mujoco.MjModel, data: mujoco.MjData, geom_id: int) -> float:
    """Lowest world z of a geom: its lowest corner for a box, its bounding sphere otherwise."""
    if model.geom_type[geom_id] == mujoco.mjtGeom.mjGEOM_BOX:
        return float(box_corners_world(model, data, geom_id)[:, 2].min())
    return float(data.geom_xpos[geom_id][2] - model.geom_rbound[geom_id])
