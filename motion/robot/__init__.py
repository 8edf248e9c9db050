"""The simulated Nao, body types 0-4, for MuJoCo and Pinocchio, generated from one table.

`robot_spec` (bodies and joints in our frame, x forward, y left, z up), `robot_mjcf` (the MJCF
string, robot only) and `pinocchio_model` (built from that MJCF), plus the configuration
converters between the two engines. See docs/robot.md.

The names are imported lazily (``motion/_lazy.py``): importing ``motion.robot.spec`` or
``motion.robot.nao_tables`` does not load MuJoCo or Pinocchio.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .mjcf import COLLISION_CLASS, ROOT_JOINT, VISUAL_CLASS, collision_geom_name, robot_mjcf
    from .nao_tables import HETERO, HeteroParams, NaoTable, nao_table
    from .pinocchio_model import (
        body_positions_mujoco,
        body_positions_pin,
        body_rotations_mujoco,
        body_rotations_pin,
        com_mujoco,
        com_pin,
        mujoco_model,
        mujoco_qpos_address,
        mujoco_qpos_to_pin,
        pin_q_index,
        pin_q_to_mujoco,
        pinocchio_model,
        standing_qpos,
    )
    from .spec import BodySpec, JointSpec, RobotSpec, robot_spec, ss_to_ours, uniform_inertia

__all__ = [
    "BodySpec",
    "COLLISION_CLASS",
    "HETERO",
    "HeteroParams",
    "JointSpec",
    "NaoTable",
    "ROOT_JOINT",
    "RobotSpec",
    "VISUAL_CLASS",
    "body_positions_mujoco",
    "body_positions_pin",
    "body_rotations_mujoco",
    "body_rotations_pin",
    "collision_geom_name",
    "com_mujoco",
    "com_pin",
    "mujoco_model",
    "mujoco_qpos_address",
    "mujoco_qpos_to_pin",
    "nao_table",
    "pin_q_index",
    "pin_q_to_mujoco",
    "pinocchio_model",
    "robot_mjcf",
    "robot_spec",
    "ss_to_ours",
    "standing_qpos",
    "uniform_inertia",
]

_EXPORTS = {
    "BodySpec": ".spec",
    "COLLISION_CLASS": ".mjcf",
    "HETERO": ".nao_tables",
    "HeteroParams": ".nao_tables",
    "JointSpec": ".spec",
    "NaoTable": ".nao_tables",
    "ROOT_JOINT": ".mjcf",
    "RobotSpec": ".spec",
    "VISUAL_CLASS": ".mjcf",
    "body_positions_mujoco": ".pinocchio_model",
    "body_positions_pin": ".pinocchio_model",
    "body_rotations_mujoco": ".pinocchio_model",
    "body_rotations_pin": ".pinocchio_model",
    "collision_geom_name": ".mjcf",
    "com_mujoco": ".pinocchio_model",
    "com_pin": ".pinocchio_model",
    "mujoco_model": ".pinocchio_model",
    "mujoco_qpos_address": ".pinocchio_model",
    "mujoco_qpos_to_pin": ".pinocchio_model",
    "nao_table": ".nao_tables",
    "pin_q_index": ".pinocchio_model",
    "pin_q_to_mujoco": ".pinocchio_model",
    "pinocchio_model": ".pinocchio_model",
    "robot_mjcf": ".mjcf",
    "robot_spec": ".spec",
    "ss_to_ours": ".spec",
    "standing_qpos": ".pinocchio_model",
    "uniform_inertia": ".spec",
}

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
