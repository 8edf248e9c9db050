"""T1Sim: what both T1 simulators share (the official one in-process and k2p's own world).

One T1 and one ball in a compiled MuJoCo scene of rcsssmj's files, stepped one 20 ms cycle
(``n_substeps`` = 4 MuJoCo steps of 0.005 s) at a time, with the server's PD actuation: per joint
``tau = kp (q* - q) + kd (dq* - dq) + tau_ff`` through the model's ``<name>_pos``, ``_vel`` and
``_tau`` actuators, clamped by the joint's ``actuatorfrcrange`` (what ``Simulation.ctrl_motor``
of rcsssmj 0.2.1 writes, here for all joints at once). ``Action.q_target_rad`` is q*,
``Action.joint_velocity_rad_s`` is dq*, the gains are the table's (``t1.table``), tau_ff = 0.

Frames (the KickSimulator contract): the robot starts at x = y = 0 facing +x (the kick
direction), y left, z up. A start: the torso is put at the model's spawn height with every joint
at 0 (what the server's beam does), then the PD servo holds the start pose for ``settle_s``; the
ball waits aside and is then placed in front of the kicking foot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from ..errors import ConfigError
from ..joints import CYCLE_S, joint_names
from ..policy import Action, Observation
from ..simulator import trial_ball_offset
from ..world.kick_world import tilt_rad
from ..world.stand import standing_pose_rad
from . import table
from .model import FOOT_GEOMS

BALL_RADIUS_M: float = 0.11
"""The server's ball (world.xml): radius 0.11 m, 0.41 kg."""
SPAWN_HEIGHT_M: float = 0.6735
"""The torso's height in T1/robot.xml (where beam drops it, joints at 0)."""
N_SUBSTEPS: int = 4
"""MuJoCo steps per cycle (rcsssmj's BaseSimulation default); timestep 0.005 s from world.xml."""
PARK_BALL_M: tuple[float, float] = (0.0, -4.0)
"""Where the ball waits while the robot settles."""


@dataclass(frozen=True)
class T1WorldConfig:
    """The start of a T1 trial; the physics is the package's files (not ours to choose)."""

    robot_type: str = table.ROBOT
    settle_s: float = 1.0
    """Time the robot holds its start pose (after the beam's straight-legged drop) before the kick."""
    ball_gap_m: float = 0.03
    """Nominal gap between the kicking foot's toe edge and the ball's surface [m]."""
    ball_lateral_m: float = 0.0
    """Nominal ball centre offset from the kicking foot's centre line (+ left for the right foot) [m]."""
    ball_offset_range_m: float = 0.02
    """Per-trial uniform random offset of the ball, ± this in x and y [m] (as the Nao's world)."""

    def __post_init__(self) -> None:
        if self.robot_type != table.ROBOT:
            raise ConfigError(f"T1WorldConfig robot_type must be {table.ROBOT!r}, got {self.robot_type!r}")
        for name in ("settle_s", "ball_gap_m", "ball_offset_range_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"{name} must be a number >= 0, got {value!r}")
        if not math.isfinite(self.ball_lateral_m):
            raise ConfigError(f"ball_lateral_m must be finite, got {self.ball_lateral_m!r}")


class T1Sim:
    """The shared stepping, actuation and reading of a T1 scene; subclasses build the scene
    (``_bind`` after every compile) and implement ``_start`` (a fresh robot at the origin)."""

    robot_type: str = table.ROBOT
    ball_radius_m: float = BALL_RADIUS_M

    def __init__(self, config: T1WorldConfig | None = None) -> None:
        self.config = config or T1WorldConfig()
        self.joint_names: tuple[str, ...] = joint_names(table.ROBOT)
        self.stand_pose_rad = standing_pose_rad(table.ROBOT)
        self.kp = np.array([j.kp for j in table.JOINTS])
        self.kd = np.array([j.kd for j in table.JOINTS])
        self.ball_start_world = np.zeros(3)
        self.ball_offset_m = (0.0, 0.0)
        self.step_count = 0

    # ---- binding to a compiled scene ----------------------------------------------------------

    def _bind(self, model: mujoco.MjModel, data: mujoco.MjData, prefix: str) -> None:
        self.model, self.data, self.prefix = model, data, prefix
        self._jq = np.array([model.joint(prefix + j.model_joint).qposadr[0] for j in table.JOINTS])
        self._jv = np.array([model.joint(prefix + j.model_joint).dofadr[0] for j in table.JOINTS])
        self._pos = np.array([model.actuator(f"{prefix}{n}_pos").id for n in self.joint_names])
        self._vel = np.array([model.actuator(f"{prefix}{n}_vel").id for n in self.joint_names])
        self._tau = np.array([model.actuator(f"{prefix}{n}_tau").id for n in self.joint_names])
        root = model.joint(prefix + "root")
        self._rq, self._rv = int(root.qposadr[0]), int(root.dofadr[0])
        ball = model.joint("ball-root")
        self._bq, self._bv = int(ball.qposadr[0]), int(ball.dofadr[0])
        self._feet = {side: model.geom(prefix + g).id for side, g in FOOT_GEOMS.items()}
        self._floor = np.flatnonzero(model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE)

    def set_pd(self, q_target_rad: np.ndarray, dq_target_rad_s: np.ndarray) -> None:
        """The PD command of every joint for the coming cycle (the server's ctrl_motor, vectorised)."""
        m, d = self.model, self.data
        m.actuator_gainprm[self._pos, 0] = self.kp
        m.actuator_biasprm[self._pos, 1] = -self.kp
        m.actuator_gainprm[self._vel, 0] = self.kd
        m.actuator_biasprm[self._vel, 2] = -self.kd
        d.ctrl[self._pos] = q_target_rad
        d.ctrl[self._vel] = dq_target_rad_s
        d.ctrl[self._tau] = 0.0

    # ---- episode control ----------------------------------------------------------------------

    def reset(
        self,
        seed: int | None = None,
        *,
        ball_offset_m: tuple[float, float] | None = None,
        foot: str = "right",
        start_pose_rad: np.ndarray | None = None,
    ) -> Observation:
        """See ``KickSimulator.reset``."""
        if foot not in ("left", "right"):
            raise ConfigError(f"foot {foot!r}; valid: left, right")
        if ball_offset_m is None:
            ball_offset_m = (0.0, 0.0) if seed is None else trial_ball_offset(seed, 0, self.config.ball_offset_range_m)
        pose = self.stand_pose_rad if start_pose_rad is None else np.asarray(start_pose_rad, dtype=float)
        self._start()
        zero = np.zeros(len(pose))
        for _ in range(round(self.config.settle_s / CYCLE_S)):
            self.set_pd(pose, zero)
            self._cycle()
        self._place_ball(ball_offset_m, foot)
        self.step_count = 0
        return self.observe()

    def _start(self) -> None:
        raise NotImplementedError

    def _cycle(self) -> None:
        """Advance one cycle with the commands set."""
        mujoco.mj_step(self.model, self.data, nstep=N_SUBSTEPS)

    def _ball_to(self, pos_world: np.ndarray) -> None:
        d = self.data
        d.qpos[self._bq : self._bq + 7] = [*pos_world, 1.0, 0.0, 0.0, 0.0]
        d.qvel[self._bv : self._bv + 6] = 0.0
        mujoco.mj_forward(self.model, d)

    def _place_ball(self, offset_m: tuple[float, float], foot: str) -> None:
        d = self.data
        geom = self._feet[foot]
        mirror = -1.0 if foot == "left" else 1.0
        rot = d.geom_xmat[geom].reshape(3, 3)
        half = self.model.geom_size[geom]
        corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
        toe_x = float((d.geom_xpos[geom] + corners @ rot.T)[:, 0].max())
        pos = np.array(
            [
                toe_x + self.config.ball_gap_m + BALL_RADIUS_M + offset_m[0],
                float(d.geom_xpos[geom][1]) + mirror * (self.config.ball_lateral_m + offset_m[1]),
                BALL_RADIUS_M,
            ]
        )
        self._ball_to(pos)
        self.ball_start_world = pos
        self.ball_offset_m = (float(offset_m[0]), float(offset_m[1]))

    def step(self, action: Action | np.ndarray) -> Observation:
        """One cycle of PD commands: ``Action.q_target_rad`` (q*) and ``joint_velocity_rad_s`` (dq*);
        a bare array is q* with dq* = 0."""
        if isinstance(action, Action):
            self.set_pd(np.asarray(action.q_target_rad, float), np.asarray(action.joint_velocity_rad_s, float))
        else:
            self.set_pd(np.asarray(action, float), np.zeros(len(self.joint_names)))
        self._cycle()
        self.step_count += 1
        return self.observe()

    # ---- reading the state --------------------------------------------------------------------

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(q, dq) as the agent perceives them."""
        return self.data.qpos[self._jq].copy(), self.data.qvel[self._jv].copy()

    def observe(self) -> Observation:
        d = self.data
        q, qd = self.joint_state()
        return Observation(
            time_s=self.step_count * CYCLE_S,
            step=self.step_count,
            q_rad=q,
            qd_rad_s=qd,
            torso_pos_world=d.qpos[self._rq : self._rq + 3].copy(),
            torso_quat_wxyz=d.qpos[self._rq + 3 : self._rq + 7].copy(),
            torso_angvel_local_rad_s=d.qvel[self._rv + 3 : self._rv + 6].copy(),
            ball_pos_world=d.qpos[self._bq : self._bq + 3].copy(),
            ball_vel_world=d.qvel[self._bv : self._bv + 3].copy(),
        )

    def torso_tilt_rad(self) -> float:
        return tilt_rad(self.data.qpos[self._rq + 3 : self._rq + 7])

    def torso_height_m(self) -> float:
        return float(self.data.qpos[self._rq + 2])

    def foot_contacts(self) -> np.ndarray:
        """(left, right): does a sole box touch the field plane?"""
        d = self.data
        out = np.zeros(2, dtype=bool)
        pairs = d.contact.geom[: d.ncon]
        for k, side in enumerate(("left", "right")):
            foot = self._feet[side]
            hit = ((pairs[:, 0] == foot) & np.isin(pairs[:, 1], self._floor)) | (
                (pairs[:, 1] == foot) & np.isin(pairs[:, 0], self._floor)
            )
            out[k] = bool(hit.any())
        return out

    def foot_geom_id(self, side: str) -> int:
        """The model geom id of the ``left`` or ``right`` foot's sole box."""
        return int(self._feet[side])

    def foot_body_id(self, side: str) -> int:
        """The model body id of the ``left`` or ``right`` foot (its sole box's body)."""
        return int(self.model.geom_bodyid[self._feet[side]])

    def ball_angvel_world(self) -> np.ndarray:
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, self.data.qpos[self._bq + 3 : self._bq + 7])
        return rot.reshape(3, 3) @ self.data.qvel[self._bv + 3 : self._bv + 6]

    def close(self) -> None:
        """Nothing to release (the KickSimulator contract)."""
