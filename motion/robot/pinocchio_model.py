"""The Pinocchio model of the simulated Nao, built from the same MJCF MuJoCo loads.

`pinocchio_model(robot_type)` parses `robot_mjcf(robot_type)` with
``pinocchio.buildModelFromMJCF``; the MJCF's free joint ``root`` becomes Pinocchio's free
flyer (joint 1). Quirks of the parser (pinocchio 4.1) handled here:

* it reads a file name only, not an XML string: the MJCF is written to a temporary file;
* it gives the free flyer position limits of +-1.01 on all 7 coordinates; the translation
  limits are reset to Pinocchio's own default (+-max double), the quaternion keeps +-1.01;
* the free flyer's placement is the identity (the MJCF torso ``pos`` becomes only MuJoCo's
  qpos0), so Pinocchio's neutral configuration has the torso at z = 0, not at the standing height.

Configuration layouts: MuJoCo qpos = [x y z, qw qx qy qz, hinges...], Pinocchio q =
[x y z, qx qy qz qw, hinges...]; both give the torso pose in the world frame. Hinges are
mapped by name (`pin_q_index`, `mujoco_qpos_address`), never by position.
"""

from __future__ import annotations

import os
import tempfile
from functools import cache

import mujoco
import numpy as np
import pinocchio as pin

from ..errors import ConfigError
from ..joints import check_robot_type, joint_names
from .mjcf import ROOT_JOINT, robot_mjcf
from .spec import robot_spec

FREE_NQ = 7


@cache
def _pinocchio_model_cached(robot_type: int) -> pin.Model:
    xml = robot_mjcf(robot_type)
    fd, path = tempfile.mkstemp(prefix=f"k2p_nao{robot_type}_", suffix=".xml")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(xml)
        model = pin.buildModelFromMJCF(path)
    finally:
        os.unlink(path)
    if model.names[1] != ROOT_JOINT or model.joints[1].shortname() != "JointModelFreeFlyer":
        raise ConfigError(f"Pinocchio did not make {ROOT_JOINT!r} a free flyer (got {model.names[1]})")
    big = np.finfo(float).max
    lo, hi = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    lo[:3], hi[:3] = -big, big
    model.lowerPositionLimit, model.upperPositionLimit = lo, hi
    spec = robot_spec(robot_type)
    vel, eff = model.velocityLimit.copy(), model.effortLimit.copy()
    for j in spec.joints:
        iv = model.idx_vs[model.getJointId(j.name)]
        vel[iv] = j.max_speed_rad_s
        eff[iv] = 10.0
    model.velocityLimit, model.effortLimit = vel, eff
    return model


def pinocchio_model(robot_type: int) -> pin.Model:
    """A fresh copy of the Pinocchio model of body type 0-4 (free flyer ``root`` + hinges).

    Parsing happens once per type; each call returns its own copy, so callers may change it.
    """
    return pin.Model(_pinocchio_model_cached(check_robot_type(robot_type)))


def mujoco_model(robot_type: int) -> mujoco.MjModel:
    """A fresh MuJoCo model of the robot alone (no floor), from `robot_mjcf`."""
    return mujoco.MjModel.from_xml_string(robot_mjcf(check_robot_type(robot_type)))


@cache
def _pin_index(robot_type: int) -> tuple[tuple[str, int], ...]:
    model = _pinocchio_model_cached(robot_type)
    out = []
    for name in joint_names(robot_type):
        jid = model.getJointId(name)
        if jid >= model.njoints:
            raise ConfigError(f"Pinocchio model of type {robot_type} has no joint {name!r}")
        out.append((name, int(model.idx_qs[jid])))
    return tuple(out)


def pin_q_index(robot_type: int) -> dict[str, int]:
    """Canonical joint id -> index of its angle in Pinocchio's q."""
    return dict(_pin_index(check_robot_type(robot_type)))


def mujoco_qpos_address(robot_type_or_model: int | mujoco.MjModel) -> dict[str, int]:
    """Canonical joint id -> qpos address in MuJoCo.

    Pass a body type for the robot-only model, or a compiled MjModel (e.g. the kick world,
    whose other free joints shift the addresses); only the robot's hinges are listed.
    """
    if isinstance(robot_type_or_model, mujoco.MjModel):
        model = robot_type_or_model
    else:
        model = _mujoco_model_cached(check_robot_type(robot_type_or_model))
    out = {}
    for i in range(model.njnt):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, i)
        if model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE and name is not None:
            out[name] = int(model.jnt_qposadr[i])
    return out


@cache
def _mujoco_model_cached(robot_type: int) -> mujoco.MjModel:
    return mujoco_model(robot_type)


def _type_for_nq(nq: int, robot_type: int | None) -> int:
    if robot_type is not None:
        return check_robot_type(robot_type)
    # Types 0-3 share the joint set and order; only type 4 (toes) differs.
    for t, n in ((0, FREE_NQ + 22), (4, FREE_NQ + 24)):
        if nq == n:
            return t
    raise ConfigError(f"a Nao configuration has {FREE_NQ + 22} or {FREE_NQ + 24} entries, got {nq}")


@cache
def _perm(robot_type: int) -> tuple[np.ndarray, np.ndarray]:
    """(mujoco addresses, pinocchio indices) of the hinges, canonical order."""
    mj = mujoco_qpos_address(robot_type)
    pq = pin_q_index(robot_type)
    names = joint_names(robot_type)
    return np.array([mj[n] for n in names]), np.array([pq[n] for n in names])


def mujoco_qpos_to_pin(qpos: np.ndarray, robot_type: int | None = None) -> np.ndarray:
    """MuJoCo robot qpos (..., nq) -> Pinocchio q (quaternion wxyz -> xyzw, hinges by name)."""
    qpos = np.asarray(qpos, dtype=float)
    t = _type_for_nq(qpos.shape[-1], robot_type)
    mj, pq = _perm(t)
    q = np.empty_like(qpos)
    q[..., :3] = qpos[..., :3]
    q[..., 3:6] = qpos[..., 4:7]
    q[..., 6] = qpos[..., 3]
    q[..., pq] = qpos[..., mj]
    return q


def pin_q_to_mujoco(q: np.ndarray, robot_type: int | None = None) -> np.ndarray:
    """Pinocchio q (..., nq) -> MuJoCo robot qpos (quaternion xyzw -> wxyz, hinges by name)."""
    q = np.asarray(q, dtype=float)
    t = _type_for_nq(q.shape[-1], robot_type)
    mj, pq = _perm(t)
    qpos = np.empty_like(q)
    qpos[..., :3] = q[..., :3]
    qpos[..., 3] = q[..., 6]
    qpos[..., 4:7] = q[..., 3:6]
    qpos[..., mj] = q[..., pq]
    return qpos


def body_positions_mujoco(model: mujoco.MjModel, qpos: np.ndarray) -> dict[str, np.ndarray]:
    """World position of every body's centre (mj_kinematics), by body name; world body left out."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    return {model.body(i).name: data.xpos[i].copy() for i in range(1, model.nbody)}


def body_positions_pin(model: pin.Model, q: np.ndarray) -> dict[str, np.ndarray]:
    """World position of every BODY frame (framesForwardKinematics), by body name."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.asarray(q, dtype=float))
    return {f.name: data.oMf[i].translation.copy() for i, f in enumerate(model.frames) if f.type == pin.FrameType.BODY}


def body_rotations_mujoco(model: mujoco.MjModel, qpos: np.ndarray) -> dict[str, np.ndarray]:
    """World rotation matrix of every body frame (mj_kinematics), by body name."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    return {model.body(i).name: data.xmat[i].reshape(3, 3).copy() for i in range(1, model.nbody)}


def body_rotations_pin(model: pin.Model, q: np.ndarray) -> dict[str, np.ndarray]:
    """World rotation matrix of every BODY frame (framesForwardKinematics), by body name."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.asarray(q, dtype=float))
    return {f.name: data.oMf[i].rotation.copy() for i, f in enumerate(model.frames) if f.type == pin.FrameType.BODY}


def com_mujoco(model: mujoco.MjModel, qpos: np.ndarray, root_body: str = "torso") -> np.ndarray:
    """World CoM of the subtree under ``root_body`` (the whole robot by default)."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    return data.subtree_com[model.body(root_body).id].copy()


def com_pin(model: pin.Model, q: np.ndarray) -> np.ndarray:
    """World CoM of the whole Pinocchio model."""
    return np.asarray(pin.centerOfMass(model, model.createData(), np.asarray(q, dtype=float))).copy()


def standing_qpos(robot_type: int) -> np.ndarray:
    """MuJoCo qpos of the zero pose standing on z = 0 (the MJCF's qpos0)."""
    return _mujoco_model_cached(check_robot_type(robot_type)).qpos0.copy()
