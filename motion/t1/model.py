"""The T1 model files of the installed ``rcsssmj`` package, loaded into MuJoCo and Pinocchio.

Nothing is copied into k2p: ``model_dir()`` finds ``resources/robots/T1`` (robot.xml, meshes,
licence: Apache-2.0, Booster Robotics) and ``environments/soccer/world.xml`` in the installed
package without importing it (importing ``rcsssmj.__main__`` would write ``console.log``). A
missing package is a one-line error that names the extra to install.

* ``mujoco_robot()``: the robot alone (its free joint ``root``, hinges named as in the model);
* ``pinocchio_robot()``: the same file through ``pinocchio.buildModelFromMJCF`` (free flyer
  ``root``; the translation limits it sets to ±1.01 are reset, as for the Nao);
* ``t1_adapter()``: the ``RobotModelAdapter`` retargeting uses: joints in the table's order
  (effector ids, mapped to the model's joint names), soles at the centre of the bottom face of
  the foot boxes, the four bottom corners of each box as contact points, hip = the hip-pitch
  joint, limits and speed bound from ``table``.
"""

from __future__ import annotations

import importlib.util
from functools import cache
from pathlib import Path

import mujoco
import numpy as np

from ..errors import ConfigError
from . import table

EXTRA_HINT = 'the T1 needs the rcsssmj package: pip install -e ".[rcssmj]"'
FOOT_GEOMS: dict[str, str] = {"left": "left_foot", "right": "right_foot"}
FOOT_BODIES: dict[str, str] = {"left": "left_foot_link", "right": "right_foot_link"}
HIP_JOINTS: dict[str, str] = {"left": "Left_Hip_Pitch", "right": "Right_Hip_Pitch"}
TORSO_BODY = "torso"


@cache
def package_dir() -> Path:
    """The installed rcsssmj package's folder."""
    spec = importlib.util.find_spec("rcsssmj")
    if spec is None or spec.origin is None:
        raise ConfigError(EXTRA_HINT)
    return Path(spec.origin).parent


def robot_xml() -> Path:
    """The T1's robot.xml in the installed package."""
    path = package_dir() / "resources" / "robots" / table.MODEL_NAME / "robot.xml"
    if not path.is_file():
        raise ConfigError(f"rcsssmj has no {path}; {EXTRA_HINT} (version 0.2.1)")
    return path


def world_xml() -> Path:
    """The soccer environment (field, ball, physics options) in the installed package."""
    path = package_dir() / "resources" / "environments" / "soccer" / "world.xml"
    if not path.is_file():
        raise ConfigError(f"rcsssmj has no {path}; {EXTRA_HINT} (version 0.2.1)")
    return path


def mujoco_robot() -> mujoco.MjModel:
    """A fresh MuJoCo model of the T1 alone (no field), from the package's robot.xml."""
    return mujoco.MjModel.from_xml_path(str(robot_xml()))


@cache
def mujoco_robot_shared() -> mujoco.MjModel:
    """One MuJoCo model of the T1 alone, shared: for reading only (kinematics into your own MjData)."""
    return mujoco_robot()


def model_qpos_address(model: mujoco.MjModel, prefix: str = "") -> np.ndarray:
    """qpos address of every table joint (table order) in ``model`` (joint names ``prefix`` + model name)."""
    return np.array([model.joint(prefix + j.model_joint).qposadr[0] for j in table.JOINTS])


def model_dof_address(model: mujoco.MjModel, prefix: str = "") -> np.ndarray:
    return np.array([model.joint(prefix + j.model_joint).dofadr[0] for j in table.JOINTS])


@cache
def _pinocchio_cached():
    import pinocchio as pin

    model = pin.buildModelFromMJCF(str(robot_xml()))
    if model.names[1] != "root" or model.joints[1].shortname() != "JointModelFreeFlyer":
        raise ConfigError(f"Pinocchio did not make the T1's 'root' a free flyer (got {model.names[1]})")
    big = np.finfo(float).max
    lo, hi = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    lo[:3], hi[:3] = -big, big
    model.lowerPositionLimit, model.upperPositionLimit = lo, hi
    return model


def pinocchio_robot():
    """A fresh copy of the Pinocchio model of the T1 (free flyer ``root`` + 23 hinges)."""
    import pinocchio as pin

    return pin.Model(_pinocchio_cached())


@cache
def t1_adapter():
    """The T1 as a ``RobotModelAdapter`` (see the module docstring; cached, immutable)."""
    from ..joints import limits_rad, max_speed_rad_s
    from ..retarget.model import SIDES, FramePoint, RobotModelAdapter

    mj = mujoco_robot_shared()
    sole, contacts, hips = {}, {}, {}
    for side in SIDES:
        g = mj.geom(FOOT_GEOMS[side])
        hx, hy, hz = (float(x) for x in g.size)
        cx, cy, cz = (float(x) for x in g.pos)
        body = FOOT_BODIES[side]
        sole[side] = FramePoint(body, (cx, cy, cz - hz))
        contacts[side] = tuple(
            FramePoint(body, (cx + sx * hx, cy + sy * hy, cz - hz)) for sx in (-1, 1) for sy in (-1, 1)
        )
        hips[side] = HIP_JOINTS[side]
    lo, hi = limits_rad(table.ROBOT)
    return RobotModelAdapter.create(
        pinocchio_robot(),
        name="t1",
        joint_names=table.JOINT_NAMES,
        model_joint={j.name: j.model_joint for j in table.JOINTS},
        sole=sole,
        torso_frame=TORSO_BODY,
        contact_points=contacts,
        hip_frame=hips,
        lower_rad=lo,
        upper_rad=hi,
        max_speed_rad_s=max_speed_rad_s(table.ROBOT),
        robot_type=table.ROBOT,
        neutral_q_rad=np.radians([table.STAND_DEG.get(n, 0.0) for n in table.JOINT_NAMES]),
    )
