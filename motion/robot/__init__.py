"""The simulated Nao, body types 0-4, for MuJoCo and Pinocchio, generated from one table.

`robot_spec` (bodies and joints in our frame, x forward, y left, z up), `robot_mjcf` (the MJCF
string, robot only) and `pinocchio_model` (built from that MJCF), plus the configuration
converters between the two engines. See docs/robot.md.
"""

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
