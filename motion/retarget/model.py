"""RobotModelAdapter: a Pinocchio model seen as a legged robot (joints, soles, torso, contacts).

Retargeting needs only a few things from a robot: which configuration entries are its named
joints, where its soles and torso are, which points of each foot can touch the ground, its leg
length, and its joint ranges and speed limits. This wrapper holds them beside a private copy of
the ``pin.Model`` (frames for the soles are added to that copy; the caller's model is never
changed). Any model with a free-flyer root works: a Nao type (`nao_adapter`), or an MJCF / URDF
file (`RobotModelAdapter.from_file`) with the frame names and contact points given.

Frames: the model's world frame; the free flyer is the torso's pose in it. "Sole" frames sit at
the centre of the sole at the zero pose, axes parallel to the torso's there (x forward, z up).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import ConfigError
from ..joints import RobotId

SIDES: tuple[str, ...] = ("left", "right")


@dataclass(frozen=True)
class FramePoint:
    """A point fixed to a model frame: ``offset_m`` in that frame's coordinates."""

    frame: str
    offset_m: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Features:
    """Forward-kinematics features of one configuration, in the frame the caller asked for."""

    sole_pose: Mapping[str, pin.SE3]
    """Sole pose per side ("left", "right")."""
    torso_pose: pin.SE3
    com_m: np.ndarray
    contact_points_m: Mapping[str, np.ndarray]
    """(P, 3) contact points per side."""


@dataclass(frozen=True, eq=False)
class RobotModelAdapter:
    """A legged robot for retargeting; build with `create` (or `nao_adapter`, `from_file`).

    ``joint_names`` is the robot's joint order (the order of a Trajectory's columns);
    ``model_joint`` maps each to the model's joint name.
    """

    name: str
    model: pin.Model
    joint_names: tuple[str, ...]
    q_index: np.ndarray
    """(J,) index of each joint's angle in the model's q."""
    v_index: np.ndarray
    """(J,) index of each joint's velocity in the model's v."""
    sole_frame_id: Mapping[str, int]
    torso_frame_id: int
    contact_points: Mapping[str, tuple[tuple[int, np.ndarray], ...]]
    """Per side: (frame id, offset) of every point that may touch the ground."""
    leg_length_m: float
    lower_rad: np.ndarray
    upper_rad: np.ndarray
    max_speed_rad_s: np.ndarray
    neutral_q_rad: np.ndarray
    """(J,) joint angles used for joints the source robot does not have (default zeros)."""
    robot_type: RobotId | None = None
    """The robot id (a Nao body type 0-4, ``"t1"``), when k2p knows the robot (a Trajectory needs one)."""

    @classmethod
    def create(
        cls,
        model: pin.Model,
        *,
        name: str,
        joint_names: Sequence[str],
        sole: Mapping[str, FramePoint],
        torso_frame: str,
        contact_points: Mapping[str, Sequence[FramePoint]],
        hip_frame: Mapping[str, str],
        model_joint: Mapping[str, str] | None = None,
        robot_type: RobotId | None = None,
        lower_rad: np.ndarray | None = None,
        upper_rad: np.ndarray | None = None,
        max_speed_rad_s: np.ndarray | None = None,
        neutral_q_rad: np.ndarray | None = None,
    ) -> RobotModelAdapter:
        """Wrap a copy of ``model`` (free-flyer root required).

        ``sole[side]`` places the sole frame (point + the parent frame's orientation at the
        zero pose, re-aligned to the torso's axes); ``hip_frame[side]`` names the frame whose
        origin is the hip centre (leg length = mean hip-to-sole distance at the zero pose).
        Limits default to the model's position and velocity limits.
        """
        model = pin.Model(model)
        if model.njoints < 2 or model.joints[1].shortname() != "JointModelFreeFlyer":
            raise ConfigError(f"robot {name}: the model's root joint must be a free flyer")
        model_joint = dict(model_joint or {})
        q_list: list[int] = []
        v_list: list[int] = []
        for j in joint_names:
            mj = model_joint.get(j, j)
            jid = model.getJointId(mj)
            if jid >= model.njoints:
                valid = " ".join(model.names[i] for i in range(2, model.njoints))
                raise ConfigError(f"robot {name}: no joint {mj!r} in the model; valid: {valid}")
            if model.joints[jid].nq != 1:
                raise ConfigError(f"robot {name}: joint {mj!r} is not a 1-dof joint")
            q_list.append(model.idx_qs[jid])
            v_list.append(model.idx_vs[jid])
        q_idx, v_idx = np.array(q_list), np.array(v_list)

        data = model.createData()
        q0 = _zero_q(model)
        pin.framesForwardKinematics(model, data, q0)
        torso_id = _frame_id(model, torso_frame, name)
        R_torso = data.oMf[torso_id].rotation
        sole_ids = {}
        for side in SIDES:
            point = sole[side]
            parent = _frame_id(model, point.frame, name)
            oMp = data.oMf[parent]
            placement = pin.SE3(oMp.rotation.T @ R_torso, np.asarray(point.offset_m, float))
            frame = pin.Frame(
                f"k2p_{side}_sole",
                model.frames[parent].parentJoint,
                parent,
                model.frames[parent].placement * placement,
                pin.FrameType.OP_FRAME,
            )
            sole_ids[side] = model.addFrame(frame)
        data = model.createData()
        pin.framesForwardKinematics(model, data, q0)
        legs = [
            np.linalg.norm(
                data.oMf[_frame_id(model, hip_frame[s], name)].translation - data.oMf[sole_ids[s]].translation
            )
            for s in SIDES
        ]
        contacts = {
            s: tuple((_frame_id(model, p.frame, name), np.asarray(p.offset_m, float)) for p in contact_points[s])
            for s in SIDES
        }
        lo = model.lowerPositionLimit[q_idx] if lower_rad is None else np.asarray(lower_rad, float)
        hi = model.upperPositionLimit[q_idx] if upper_rad is None else np.asarray(upper_rad, float)
        vmax = model.velocityLimit[v_idx] if max_speed_rad_s is None else np.asarray(max_speed_rad_s, float)
        neutral = np.zeros(len(joint_names)) if neutral_q_rad is None else np.asarray(neutral_q_rad, float)
        checks = ((lo, "lower limits"), (hi, "upper limits"), (vmax, "speed limits"), (neutral, "neutral pose"))
        for arr, what in checks:
            if arr.shape != (len(joint_names),):
                raise ConfigError(f"robot {name}: {what} need {len(joint_names)} values, got shape {arr.shape}")
        if not np.all(vmax > 0):
            raise ConfigError(f"robot {name}: every joint needs a positive speed limit")
        for arr in (lo, hi, vmax, neutral):
            arr.setflags(write=False)
        return cls(
            name=name,
            model=model,
            joint_names=tuple(joint_names),
            q_index=q_idx,
            v_index=v_idx,
            sole_frame_id=sole_ids,
            torso_frame_id=torso_id,
            contact_points=contacts,
            leg_length_m=float(np.mean(legs)),
            lower_rad=lo,
            upper_rad=hi,
            max_speed_rad_s=vmax,
            robot_type=robot_type,
            neutral_q_rad=neutral,
        )

    @classmethod
    def from_file(cls, path: str | Path, **kwargs) -> RobotModelAdapter:
        """An MJCF (``.xml``) or URDF (``.urdf``) robot; keywords as for `create`. A URDF gets a
        free-flyer root; an MJCF must have a free joint on its root body."""
        path = Path(path)
        if path.suffix == ".urdf":
            model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
        else:
            model = pin.buildModelFromMJCF(str(path))
        kwargs.setdefault("name", path.stem)
        return cls.create(model, **kwargs)

    # -- configurations -------------------------------------------------------------------

    @property
    def nq(self) -> int:
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        return int(self.model.nv)

    def configuration(self, q_joints_rad: np.ndarray, base: pin.SE3 | None = None) -> np.ndarray:
        """Full model q from joint angles (robot order) and a torso pose (default identity)."""
        q = _zero_q(self.model)
        q[self.q_index] = q_joints_rad
        if base is not None:
            q[:7] = pin.SE3ToXYZQUAT(base)
        return q

    def joints_of(self, q: np.ndarray) -> np.ndarray:
        return np.asarray(q)[self.q_index].copy()

    def features(self, q: np.ndarray, data: pin.Data | None = None) -> Features:
        """Sole and torso poses, CoM and contact points in the world frame for full config q."""
        data = data or self.model.createData()
        pin.framesForwardKinematics(self.model, data, q)
        com = pin.centerOfMass(self.model, data, q, False)
        points = {
            s: np.array([data.oMf[f].act(off) for f, off in self.contact_points[s]]).reshape(-1, 3) for s in SIDES
        }
        return Features(
            sole_pose={s: pin.SE3(data.oMf[self.sole_frame_id[s]]) for s in SIDES},
            torso_pose=pin.SE3(data.oMf[self.torso_frame_id]),
            com_m=np.array(com),
            contact_points_m=points,
        )

    def features_in_torso(self, q_joints_rad: np.ndarray) -> Features:
        """Features with the torso at the origin (torso frame)."""
        return self.features(self.configuration(q_joints_rad))


def _zero_q(model: pin.Model) -> np.ndarray:
    """All joints at 0, the free flyer at the identity."""
    return pin.neutral(model)


def _frame_id(model: pin.Model, name: str, robot: str) -> int:
    if not model.existFrame(name):
        valid = " ".join(f.name for f in model.frames if f.type == pin.FrameType.BODY)
        raise ConfigError(f"robot {robot}: no frame {name!r} in the model; bodies: {valid}")
    # A body and a site may share a name (the T1's "torso"): the body wins.
    if model.existFrame(name, pin.FrameType.BODY):
        return int(model.getFrameId(name, pin.FrameType.BODY))
    return int(model.getFrameId(name))
