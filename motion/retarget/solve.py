"""Differential IK: damped least squares in a box (joint ranges and the per-cycle speed limit).

One step solves

    min_dv  sum_i |W_i (e_i + J_i dv)|^2 + damping |dv|^2    s.t.  lo <= dv <= hi

a convex QP with box constraints only, solved exactly by ``scipy.optimize.lsq_linear``
(bounded-variable least squares). Joint ranges and the speed limit are both boxes on the joint
part of dv; the free flyer's part is unbounded. `solve_pose` repeats steps (Gauss-Newton) until
the step is negligible; every iterate stays inside the box, so the result never violates a
limit.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.optimize import lsq_linear

from .model import RobotModelAdapter
from .tasks import GroundTask, Kinematics


@dataclass(frozen=True)
class Box:
    """Bounds on the joint angles (robot order) for one solve [rad]."""

    lower_rad: np.ndarray
    upper_rad: np.ndarray


@dataclass(frozen=True)
class PoseSolution:
    q: np.ndarray
    iterations: int
    at_bound: np.ndarray
    """(J,) bool: the joint ended at a bound of the box (speed or range)."""
    cost: float
    on_ground: bool = False
    """A ground inequality was active at the end (the tasks pushed a point into the ground)."""


def joint_box(robot: RobotModelAdapter, previous_q_rad: np.ndarray | None, dt_s: float | None) -> Box:
    """Joint ranges, intersected with the reach of one step of ``dt_s`` from ``previous_q_rad``."""
    lo, hi = robot.lower_rad.copy(), robot.upper_rad.copy()
    if previous_q_rad is not None and dt_s is not None:
        step = robot.max_speed_rad_s * dt_s
        lo = np.maximum(lo, previous_q_rad - step)
        hi = np.minimum(hi, previous_q_rad + step)
        # a previous pose outside the range (never produced here) must not make the box empty
        lo = np.minimum(lo, hi)
    return Box(lo, hi)


def ik_step(
    robot: RobotModelAdapter,
    q: np.ndarray,
    tasks: Sequence,
    box: Box,
    damping: float,
    data: pin.Data | None = None,
    held: dict[int, np.ndarray] | None = None,
) -> tuple[np.ndarray, float, dict[int, np.ndarray]]:
    """The box-constrained damped least-squares step dv at q, the cost before the step, and the
    ground points to hold in the next step (``held``: task position -> (P,) bool)."""
    ctx = Kinematics(robot, q, data)
    held = held or {}
    rows, rhs, cost, ground = [], [], 0.0, {}
    for i, task in enumerate(tasks):
        if isinstance(task, GroundTask):
            on = task.active(ctx, held.get(i))
            term = task.compute(ctx, on)
            ground[i] = (on, term)
        else:
            term = task.compute(ctx)
        rows.append(term.weight[:, None] * term.jacobian)
        rhs.append(-term.weight * term.error)
        cost += float(np.sum((term.weight * term.error) ** 2))
    rows.append(np.sqrt(damping) * np.eye(robot.nv))
    rhs.append(np.zeros(robot.nv))
    A, b = np.vstack(rows), np.concatenate(rhs)
    lo = np.full(robot.nv, -np.inf)
    hi = np.full(robot.nv, np.inf)
    qj = q[robot.q_index]
    lo[robot.v_index] = np.minimum(box.lower_rad - qj, 0.0)
    hi[robot.v_index] = np.maximum(box.upper_rad - qj, 0.0)
    dv = lsq_linear(A, b, bounds=(lo, hi), method="bvls", tol=1e-12).x
    next_held = {}
    for i, (on, term) in ground.items():
        keep = np.zeros_like(on)
        # hold a point while the other tasks still push it down through the plane
        keep[on] = term.error + term.jacobian @ dv <= 0.0
        next_held[i] = keep
    return dv, cost, next_held


def solve_pose(
    robot: RobotModelAdapter,
    q_start: np.ndarray,
    tasks: Sequence,
    box: Box,
    *,
    damping: float = 1e-6,
    max_iterations: int = 30,
    step_tolerance: float = 1e-9,
) -> PoseSolution:
    """Gauss-Newton iterations of `ik_step` from ``q_start`` (whose joints must lie in the box)."""
    q = np.array(q_start, dtype=float)
    data = robot.model.createData()
    cost = np.inf
    held: dict[int, np.ndarray] = {}
    it = 0
    for _ in range(max_iterations):
        it += 1
        dv, cost, held = ik_step(robot, q, tasks, box, damping, data, held)
        q = pin.integrate(robot.model, q, dv)
        # integrate is exact on the 1-dof joints; clip off rounding so q stays in the box
        q[robot.q_index] = np.clip(q[robot.q_index], box.lower_rad, box.upper_rad)
        if np.linalg.norm(dv) < step_tolerance:
            break
    qj = q[robot.q_index]
    at_bound = (qj <= box.lower_rad + 1e-7) | (qj >= box.upper_rad - 1e-7)
    on_ground = any(bool(h.any()) for h in held.values())
    return PoseSolution(q, it, at_bound, cost, on_ground)
