"""Retarget a joint trajectory from one robot model to another with Pinocchio.

World frame: the source's support sole, flat on the ground (z = 0) and still for the whole
motion; the target's support sole is held at the same place. Per sample the target solves
(weights in `RetargetConfig`, box-constrained damped least squares, `solve.py`):

* support sole pose = identity (flat, still, on the ground);
* kicking sole relative to the support sole = the source's, its position displacement from the
  zero-pose stance scaled by the leg-length ratio: ``p0_t + s (p_src - p0_s)``;
* torso orientation in the world = the source's;
* CoM over the support foot (x, y) = the source's times ``com_scale``, or (None) the target's standing
  CoM plus the source's CoM displacement times the path scale;
* the kicking foot's contact points stay above the ground (one-sided);
* posture = the source angles mapped by the `JointCorrespondence` (arms, head, and whatever the
  tasks leave free);
* inside the joint ranges and within one sample's reach at the speed limit of the previous pose.

The support foot is the one that keeps the other foot above the ground when held flat (least
mean penetration of the other foot, then the higher other foot; ``support_foot="auto"``), or
the one given.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import ConfigError
from ..joints import RobotId
from ..trajectory import Trajectory
from .correspondence import JointCorrespondence
from .model import SIDES, RobotModelAdapter
from .report import RetargetReport, RetargetResult
from .solve import Box, PoseSolution, joint_box, solve_pose
from .tasks import ComTask, FrameOrientationTask, FramePoseTask, GroundTask, PostureTask, RelativePoseTask

SUPPORT_CHOICES: tuple[str, ...] = ("auto", "left", "right")
COM_MODES: tuple[str, ...] = ("source", "stance")


@dataclass(frozen=True)
class RetargetConfig:
    """Task weights [cost per m or per rad], solver settings and the support foot."""

    support_foot: str = "auto"
    support_position_cost: float = 1000.0
    support_orientation_cost: float = 300.0
    kick_position_cost: float = 200.0
    kick_orientation_cost: float = 10.0
    torso_orientation_cost: float = 10.0
    com_cost: float = 20.0
    ground_cost: float = 3000.0
    posture_cost: float = 0.3
    damping: float = 1e-6
    max_iterations: int = 30
    enforce_speed_limit: bool = True
    path_scale: float | None = None
    """Scale of the kicking sole's displacement; None: target leg length / source leg length."""
    com_mode: str = "source"
    """Where the CoM goes over the support foot: ``source``, the source's position relative to the
    support sole (Nao to Nao); ``stance``, for a robot of other proportions (the T1: feet twice as
    far apart, CoM ahead of its sole centre when it stands): sideways, the target's own standing
    CoM (its neutral pose) plus the source's sideways CoM displacement times the path scale;
    forwards, the target's standing CoM plus ``com_forward_offset_m``, held."""
    com_forward_offset_m: float = 0.0
    """``com_mode = "stance"``: the CoM's forward offset from the target's standing CoM [m]."""
    reach_tolerance_m: float = 0.001
    """A sample is out of reach when the kicking sole is more than this off its path [m] and the
    speed limit, the ground or a joint range held the leg back."""

    def __post_init__(self) -> None:
        if self.support_foot not in SUPPORT_CHOICES:
            raise ConfigError(f"support foot {self.support_foot!r}; valid: {', '.join(SUPPORT_CHOICES)}")
        for name in (
            "support_position_cost",
            "support_orientation_cost",
            "kick_position_cost",
            "kick_orientation_cost",
            "torso_orientation_cost",
            "com_cost",
            "ground_cost",
            "posture_cost",
            "damping",
            "reach_tolerance_m",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"{name} must be a finite number >= 0, got {value!r}")
        if self.path_scale is not None and not (math.isfinite(self.path_scale) and self.path_scale > 0):
            raise ConfigError(
                f"path_scale must be a positive number or None (leg-length ratio), got {self.path_scale!r}"
            )
        if self.com_mode not in COM_MODES:
            raise ConfigError(f"com_mode {self.com_mode!r}; valid: {', '.join(COM_MODES)}")
        if not math.isfinite(self.com_forward_offset_m):
            raise ConfigError(f"com_forward_offset_m must be finite, got {self.com_forward_offset_m!r}")
        if not self.max_iterations >= 1:
            raise ConfigError(f"max_iterations must be >= 1, got {self.max_iterations!r}")


@dataclass(frozen=True)
class SupportWorld:
    """A motion seen from its support sole: poses (T,) and CoM (T, 3) in that world."""

    support: str
    torso: tuple[pin.SE3, ...]
    kick_rel: tuple[pin.SE3, ...]
    """Kicking sole relative to the support sole."""
    com_m: np.ndarray
    contact_points_m: dict[str, np.ndarray]
    """(T, P, 3) per side."""


def support_world(robot: RobotModelAdapter, q_rad: np.ndarray, support: str = "auto") -> SupportWorld:
    """Express a joint trajectory (T, J) in the world of its support sole (auto-detected or given)."""
    feats = [robot.features_in_torso(q) for q in q_rad]

    def world(side: str) -> SupportWorld:
        other = SIDES[1 - SIDES.index(side)]
        inv = [f.sole_pose[side].inverse() for f in feats]
        return SupportWorld(
            support=side,
            torso=tuple(inv),
            kick_rel=tuple(w * f.sole_pose[other] for w, f in zip(inv, feats, strict=True)),
            com_m=np.array([w.act(f.com_m) for w, f in zip(inv, feats, strict=True)]),
            contact_points_m={
                s: np.array(
                    [(w.rotation @ f.contact_points_m[s].T).T + w.translation for w, f in zip(inv, feats, strict=True)]
                )
                for s in SIDES
            },
        )

    if support != "auto":
        return world(support)
    candidates = [world(s) for s in SIDES]
    # the true support keeps the other foot above the ground: least mean penetration of the
    # other foot wins, then the higher mean lowest point (the foot that lifts)
    scores = []
    for i, c in enumerate(candidates):
        lowest = c.contact_points_m[SIDES[1 - i]][..., 2].min(axis=1)
        scores.append((float(np.mean(np.minimum(lowest, 0.0))), float(np.mean(lowest))))
    return candidates[max(range(len(SIDES)), key=lambda i: scores[i])]


def _kick_chain(robot: RobotModelAdapter) -> np.ndarray:
    """(J,) bool: joints between the two soles (both legs)."""
    model = robot.model
    chain = set()
    for side in SIDES:
        parent = model.frames[robot.sole_frame_id[side]].parentJoint
        chain |= set(model.supports[parent])
    ids = {int(model.idx_qs[j]) for j in chain if j > 1}
    return np.array([int(i) in ids for i in robot.q_index])


def retarget(
    trajectory: Trajectory,
    source: RobotModelAdapter,
    target: RobotModelAdapter,
    config: RetargetConfig | None = None,
    correspondence: JointCorrespondence | None = None,
    progress: Callable[[int], None] | None = None,
) -> RetargetResult:
    """Retarget ``trajectory`` (joint angles of ``source``) onto ``target``; see the module.
    ``progress(1)`` is called after each sample."""
    config = config or RetargetConfig()
    if tuple(trajectory.joint_names) != source.joint_names:
        raise ConfigError(
            f"trajectory joints ({len(trajectory.joint_names)}) are not the joints of {source.name} "
            f"({len(source.joint_names)}): {' '.join(source.joint_names)}"
        )
    correspondence = correspondence or JointCorrespondence.by_name(source, target)
    correspondence.check(source, target)
    q_src = np.asarray(trajectory.q_rad)
    n = len(q_src)
    dt_s = trajectory.dt_s if n > 1 else None

    src_world = support_world(source, q_src, config.support_foot)
    side = src_world.support
    scale = target.leg_length_m / source.leg_length_m if config.path_scale is None else config.path_scale
    p0_src = _zero_stance(source, side)
    p0_tgt = _zero_stance(target, side)
    posture = np.clip(correspondence.map(q_src, source, target), target.lower_rad, target.upper_rad)
    com_target = src_world.com_m.copy()
    if config.com_mode == "stance":
        neutral = support_world(target, target.neutral_q_rad[None], side).com_m[0]
        com_target[:, 0] = neutral[0] + config.com_forward_offset_m
        com_target[:, 1] = neutral[1] + scale * (src_world.com_m[:, 1] - src_world.com_m[0, 1])

    q_out = np.empty((n, len(target.joint_names)))
    q_full = []
    limited = np.zeros((n, 3), dtype=bool)  # speed, ground, range
    chain = _kick_chain(target)
    iterations = []
    for k in range(n):
        rel_src = src_world.kick_rel[k]
        rel_target = pin.SE3(rel_src.rotation, p0_tgt + scale * (rel_src.translation - p0_src))
        tasks = _tasks(target, config, side, rel_target, src_world.torso[k].rotation, com_target[k], posture[k])
        previous = q_out[k - 1] if k > 0 and config.enforce_speed_limit else None
        box = joint_box(target, previous, dt_s)
        warm = np.clip(posture[k], box.lower_rad, box.upper_rad)
        base = target.features_in_torso(warm).sole_pose[side].inverse()
        sol = solve_pose(
            target,
            target.configuration(warm, base),
            tasks,
            box,
            damping=config.damping,
            max_iterations=config.max_iterations,
        )
        iterations.append(sol.iterations)
        speed_limited = False
        if previous is not None and np.any(chain & _at_speed_bound(target, box, sol.q)):
            sol, speed_limited = _unless_speed_binds(target, config, tasks, box, sol)
        q_out[k] = target.joints_of(sol.q)
        q_full.append(sol.q)
        # out of reach: off the path by more than the tolerance, and something held the leg back
        off_path = _path_error_m(target, sol.q, side, rel_target) > config.reach_tolerance_m
        at_range = bool(np.any(chain & _at_range_bound(target, sol.q)))
        limited[k] = (off_path and speed_limited, off_path and sol.on_ground, off_path and at_range)
        if progress is not None:
            progress(1)

    out = Trajectory(
        time_s=trajectory.time_s,
        q_rad=q_out,
        joint_names=target.joint_names,
        robot_type=_trajectory_type(target),
        q_target_rad=np.vstack([q_out[1:], q_out[-1:]]),
        interpolation=f"{trajectory.interpolation}+retarget" if trajectory.interpolation else "retarget",
        source=trajectory.source,
        unreached=trajectory.unreached,
    )
    report = _report(source, target, src_world, q_full, q_out, limited, scale, p0_src, p0_tgt, dt_s, iterations)
    return RetargetResult(out, report)


def _tasks(
    robot: RobotModelAdapter,
    config: RetargetConfig,
    support: str,
    kick_rel: pin.SE3,
    torso_rotation: np.ndarray,
    com_m: np.ndarray,
    posture_rad: np.ndarray,
) -> tuple:
    """The IK tasks of one sample (see the module docstring)."""
    kick = SIDES[1 - SIDES.index(support)]
    s_id, k_id = robot.sole_frame_id[support], robot.sole_frame_id[kick]
    return (
        FramePoseTask(s_id, pin.SE3.Identity(), config.support_position_cost, config.support_orientation_cost),
        RelativePoseTask(k_id, s_id, kick_rel, config.kick_position_cost, config.kick_orientation_cost),
        FrameOrientationTask(robot.torso_frame_id, torso_rotation, config.torso_orientation_cost),
        ComTask(com_m, config.com_cost),
        PostureTask(posture_rad, config.posture_cost),
        GroundTask(robot.contact_points[kick], config.ground_cost),
    )


def _unless_speed_binds(
    robot: RobotModelAdapter, config: RetargetConfig, tasks: tuple, box: Box, sol: PoseSolution
) -> tuple[PoseSolution, bool]:
    """The speed box held a joint back: solve with the joint ranges alone. If that pose is
    inside the speed box too, the sample was reachable (keep the better of the two poses);
    otherwise the speed limit really bound (keep ``sol``)."""
    free = solve_pose(
        robot, sol.q, tasks, joint_box(robot, None, None), damping=config.damping, max_iterations=config.max_iterations
    )
    fq = robot.joints_of(free.q)
    if np.all((fq >= box.lower_rad - 1e-9) & (fq <= box.upper_rad + 1e-9)):
        return (free if free.cost <= sol.cost else sol), False
    return sol, True


def _at_speed_bound(robot: RobotModelAdapter, box: Box, q: np.ndarray) -> np.ndarray:
    """(J,) bool: the joint sits on a side of the box that the speed limit made tighter than its range."""
    qj = robot.joints_of(q)
    low = (qj <= box.lower_rad + 1e-7) & (box.lower_rad > robot.lower_rad + 1e-12)
    high = (qj >= box.upper_rad - 1e-7) & (box.upper_rad < robot.upper_rad - 1e-12)
    return low | high


def _at_range_bound(robot: RobotModelAdapter, q: np.ndarray) -> np.ndarray:
    qj = robot.joints_of(q)
    return (qj <= robot.lower_rad + 1e-7) | (qj >= robot.upper_rad - 1e-7)


def _path_error_m(robot: RobotModelAdapter, q: np.ndarray, support: str, want: pin.SE3) -> float:
    """Distance of the kicking sole from where ``want`` (relative to the support sole) puts it."""
    kick = SIDES[1 - SIDES.index(support)]
    f = robot.features(q)
    return float(np.linalg.norm(f.sole_pose[support].actInv(f.sole_pose[kick]).translation - want.translation))


def _trajectory_type(robot: RobotModelAdapter) -> RobotId:
    if robot.robot_type is None:
        raise ConfigError(f"robot {robot.name} has no robot id; a Trajectory needs one (a Nao type 0-4 or t1)")
    return robot.robot_type


def _zero_stance(robot: RobotModelAdapter, support: str) -> np.ndarray:
    """Kicking sole position relative to the support sole at the zero pose."""
    f = robot.features_in_torso(np.zeros(len(robot.joint_names)))
    other = SIDES[1 - SIDES.index(support)]
    return f.sole_pose[support].actInv(f.sole_pose[other]).translation


def _report(
    source: RobotModelAdapter,
    target: RobotModelAdapter,
    src_world: SupportWorld,
    q_full: list,
    q_out: np.ndarray,
    limited: np.ndarray,
    scale: float,
    p0_src: np.ndarray,
    p0_tgt: np.ndarray,
    dt_s: float | None,
    iterations: list[int],
) -> RetargetReport:
    """The report's figures, from the solved configurations (``q_full``, model q per sample)."""
    side = src_world.support
    kick = SIDES[1 - SIDES.index(side)]
    path_err, rot_err, torso_err = [], [], []
    support_pts, all_pts = [], []
    for k, q in enumerate(q_full):
        f = target.features(q)
        rel = f.sole_pose[side].actInv(f.sole_pose[kick])
        rel_src = src_world.kick_rel[k]
        want = p0_tgt + scale * (rel_src.translation - p0_src)
        path_err.append(np.linalg.norm(rel.translation - want))
        rot_err.append(np.linalg.norm(pin.log3(rel_src.rotation.T @ rel.rotation)))
        torso_err.append(np.linalg.norm(pin.log3(src_world.torso[k].rotation.T @ f.torso_pose.rotation)))
        support_pts.append(f.contact_points_m[side])
        all_pts.append(np.vstack([f.contact_points_m[s] for s in SIDES]))
    path_mm = np.array(path_err) * 1000
    support = np.array(support_pts)
    slide = np.linalg.norm(support[:, :, :2] - support[:1, :, :2], axis=-1)
    every_pt = np.array(all_pts)
    src_pts = np.concatenate([src_world.contact_points_m[s] for s in SIDES], axis=1)
    lo, hi = target.lower_rad, target.upper_rad
    limit_viol = int(np.sum((q_out < lo - 1e-9) | (q_out > hi + 1e-9)))
    speed_viol = 0
    if dt_s is not None and len(q_out) > 1:
        speed_viol = int(np.sum(np.abs(np.diff(q_out, axis=0)) > target.max_speed_rad_s * dt_s + 1e-9))
    free = path_mm[~limited.any(axis=1)]
    return RetargetReport(
        source=source.name,
        target=target.name,
        samples=len(q_out),
        support_foot=side,
        scale=float(scale),
        path_error_max_mm=float(path_mm.max()),
        path_error_rms_mm=float(np.sqrt(np.mean(path_mm**2))),
        path_error_reachable_max_mm=float(free.max()) if len(free) else None,
        limited_samples=int(limited.any(axis=1).sum()),
        speed_limited_samples=int(limited[:, 0].sum()),
        ground_limited_samples=int(limited[:, 1].sum()),
        range_limited_samples=int(limited[:, 2].sum()),
        kick_orientation_error_max_deg=float(np.degrees(max(rot_err))),
        torso_orientation_error_max_deg=float(np.degrees(max(torso_err))),
        support_slide_max_mm=float(slide.max() * 1000),
        support_lift_max_mm=float(max(0.0, support[..., 2].max()) * 1000),
        penetration_max_mm=float(max(0.0, -every_pt[..., 2].min()) * 1000),
        source_penetration_max_mm=float(max(0.0, -src_pts[..., 2].min()) * 1000),
        limit_violations=limit_viol,
        speed_violations=speed_viol,
        iterations_mean=float(np.mean(iterations)),
    )
