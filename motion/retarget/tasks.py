"""IK tasks: a residual e(q) and its Jacobian J = de/dv, so that e(q ⊕ dv) ≈ e(q) + J dv.

``q ⊕ dv`` is ``pin.integrate(model, q, dv)`` (the free flyer's velocity in its local frame).
Each task is a frozen dataclass with ``compute(ctx) -> TaskTerm``; ``ctx`` is a `Kinematics`
holding one configuration's forward kinematics and frame Jacobians, so every task reads the
same computation. Pose errors are SE(3) logs, linear part first [m, rad], as in pink.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .model import RobotModelAdapter


@dataclass(frozen=True)
class TaskTerm:
    """A weighted residual block: ``weight * (error + jacobian @ dv)`` enters the least squares."""

    error: np.ndarray
    """(k,) residual."""
    jacobian: np.ndarray
    """(k, nv)."""
    weight: np.ndarray
    """(k,) cost per unit of residual [1/m, 1/rad]."""


class Kinematics:
    """Forward kinematics, frame Jacobians (local) and CoM Jacobian of one configuration."""

    def __init__(self, robot: RobotModelAdapter, q: np.ndarray, data: pin.Data | None = None) -> None:
        self.robot = robot
        self.q = q
        self.data = data or robot.model.createData()
        pin.computeJointJacobians(robot.model, self.data, q)
        pin.updateFramePlacements(robot.model, self.data)
        self._com_jac: np.ndarray | None = None

    def pose(self, frame_id: int) -> pin.SE3:
        return self.data.oMf[frame_id]

    def jacobian_local(self, frame_id: int) -> np.ndarray:
        """(6, nv) body Jacobian of a frame (linear, angular) in its own axes."""
        return pin.getFrameJacobian(self.robot.model, self.data, frame_id, pin.LOCAL)

    def com(self) -> np.ndarray:
        self._com_jacobian()
        return np.array(self.data.com[0])

    def com_jacobian(self) -> np.ndarray:
        return self._com_jacobian()

    def _com_jacobian(self) -> np.ndarray:
        if self._com_jac is None:
            self._com_jac = np.array(pin.jacobianCenterOfMass(self.robot.model, self.data, self.q, False))
        return self._com_jac


def _weights(position: float, orientation: float) -> np.ndarray:
    return np.array([position] * 3 + [orientation] * 3, dtype=float)


@dataclass(frozen=True)
class FramePoseTask:
    """A frame's world pose equals ``target``."""

    frame_id: int
    target: pin.SE3
    position_cost: float
    orientation_cost: float

    def compute(self, ctx: Kinematics) -> TaskTerm:
        err_se3 = self.target.actInv(ctx.pose(self.frame_id))
        error = pin.log6(err_se3).vector
        jac = pin.Jlog6(err_se3) @ ctx.jacobian_local(self.frame_id)
        return TaskTerm(error, jac, _weights(self.position_cost, self.orientation_cost))


@dataclass(frozen=True)
class RelativePoseTask:
    """The pose of ``frame_id`` seen from ``reference_id`` equals ``target``."""

    frame_id: int
    reference_id: int
    target: pin.SE3
    position_cost: float
    orientation_cost: float

    def compute(self, ctx: Kinematics) -> TaskTerm:
        oMr, oMf = ctx.pose(self.reference_id), ctx.pose(self.frame_id)
        rMf = oMr.actInv(oMf)
        err_se3 = self.target.actInv(rMf)
        # body twist of rMf: V_f - Ad(fMr) V_r
        jac_rel = ctx.jacobian_local(self.frame_id) - oMf.actInv(oMr).action @ ctx.jacobian_local(self.reference_id)
        error = pin.log6(err_se3).vector
        return TaskTerm(error, pin.Jlog6(err_se3) @ jac_rel, _weights(self.position_cost, self.orientation_cost))


@dataclass(frozen=True)
class FrameOrientationTask:
    """A frame's world orientation equals ``target_rotation``."""

    frame_id: int
    target_rotation: np.ndarray
    cost: float

    def compute(self, ctx: Kinematics) -> TaskTerm:
        R_err = self.target_rotation.T @ ctx.pose(self.frame_id).rotation
        error = pin.log3(R_err)
        jac = pin.Jlog3(R_err) @ ctx.jacobian_local(self.frame_id)[3:]
        return TaskTerm(np.asarray(error), jac, np.full(3, self.cost))


@dataclass(frozen=True)
class ComTask:
    """The CoM's world coordinates ``axes`` (e.g. (0, 1): x and y) equal ``target_m``."""

    target_m: np.ndarray
    cost: float
    axes: tuple[int, ...] = (0, 1)

    def compute(self, ctx: Kinematics) -> TaskTerm:
        ax = list(self.axes)
        error = ctx.com()[ax] - np.asarray(self.target_m)[ax]
        return TaskTerm(error, ctx.com_jacobian()[ax], np.full(len(ax), self.cost))


@dataclass(frozen=True)
class PostureTask:
    """The joint angles equal ``target_rad`` (robot joint order)."""

    target_rad: np.ndarray
    cost: float

    def compute(self, ctx: Kinematics) -> TaskTerm:
        robot = ctx.robot
        error = ctx.q[robot.q_index] - self.target_rad
        jac = np.zeros((len(robot.joint_names), robot.nv))
        jac[np.arange(len(robot.joint_names)), robot.v_index] = 1.0
        return TaskTerm(error, jac, np.full(len(error), self.cost))


@dataclass(frozen=True)
class GroundTask:
    """Contact points stay above the ground plane z = 0: an inequality, handled as a one-sided
    task. Rows (error z) exist for the points below the ground and for the ``held`` ones;
    `solve_pose` holds a point while the other tasks still push it down (its row's predicted
    height after the step is <= 0) and releases it when they lift it (an active set)."""

    points: tuple[tuple[int, np.ndarray], ...]
    """(frame id, offset in that frame) of every point to keep above the ground."""
    cost: float

    def heights(self, ctx: Kinematics) -> tuple[np.ndarray, np.ndarray]:
        """Height of every point (P,) [m] and its Jacobian (P, nv)."""
        z, rows = [], []
        for frame_id, offset in self.points:
            oMf = ctx.pose(frame_id)
            z.append(float(oMf.act(offset)[2]))
            # world velocity of a point fixed to the frame: R (v + w x p), body twist (v, w)
            jac = ctx.jacobian_local(frame_id)
            rows.append((oMf.rotation @ (jac[:3] - _skew(offset) @ jac[3:]))[2])
        return np.array(z), np.array(rows).reshape(len(self.points), ctx.robot.nv)

    def active(self, ctx: Kinematics, held: np.ndarray | None = None) -> np.ndarray:
        z, _ = self.heights(ctx)
        return (z < 0.0) if held is None else ((z < 0.0) | held)

    def compute(self, ctx: Kinematics, held: np.ndarray | None = None) -> TaskTerm:
        z, jac = self.heights(ctx)
        on = (z < 0.0) if held is None else ((z < 0.0) | held)
        return TaskTerm(z[on], jac[on], np.full(int(on.sum()), self.cost))


def _skew(p: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])
