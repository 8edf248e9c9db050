"""KickWorld: the MuJoCo kick world, stepped one 20 ms server cycle at a time.

``reset`` puts the robot in its start pose (the standing pose unless told otherwise; settled
once per world and pose and cached, so every trial starts from the identical state) and the
ball in front of the kicking foot (right unless told otherwise) with the trial's offset;
``step(action)`` advances one cycle with SimSpark actuation (actuation.py), the ball's drag (the
damping of its free joint, ball.py) and body drag. Per-cycle work is a few numpy operations on
cached indices and views; per substep the capped motor sets the servo commands and force ranges
(a handful of vector operations, and the substep again when the set of saturated motors
changes) around ``mj_step``, which releases the GIL (with ``servo="mujoco"`` the substeps run in
one call). ``step_worlds`` steps many worlds a cycle at once, that vector work done once on
their stacked rows: the same physics, bit for bit, for less Python per world (how fine-tuning's
workers step their envs).

Each world owns its MjModel (the motor writes ``actuator_forcerange`` every substep, the bounce
switch ``pair_solref`` every cycle) and its MjData (fixed for the world's life: views of it are
cached), so worlds in different threads never share mutable state.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from ..joints import CYCLE_S, joint_names
from ..policy import Action, Observation
from ..simulator import trial_ball_offset
from .actuation import Actuation
from .ball import BALL_RADIUS_M
from .ball_contact import ServerBallContact, find_contacts
from .config import WorldConfig
from .foot_ground import TWIN_SUFFIX, GroundTwins, foot_colliders
from .placement import box_corners_world, place_on_ground
from .rows import cross_rows
from .scene import BALL_BODY, BALL_FLOOR_PAIR, BALL_GEOM, FLOOR_GEOM, TORSO_BODY, build_model
from .server_pose import ServerPose
from .stand import hold_velocity_rad_s, standing_pose_rad

MAX_ACTIVE_SET_PASSES: int = 4
"""Substep attempts while the set of saturated motors changes (rarely more than two)."""
SATURATING_ERROR_RAD_S: float = 1e4
"""Servo error that makes MuJoCo clamp a saturated motor to exactly ±cap."""
UNLIMITED_NM: float = 1e9
"""Force range of a motor below the cap (its torque is checked after the step)."""
BALL_AIRBORNE_M: float = 0.001
"""Ball bottom this far above the field counts as in the air (the resting ball sinks 0.02 mm)."""


class KickWorld:
    """One robot, one ball, one field. Frames: world x = kick direction, y left, z up."""

    def __init__(self, config: WorldConfig | None = None, *, model: mujoco.MjModel | None = None) -> None:
        """``model``: the compiled scene, by default ``build_model(config)``; an experiment may
        pass one compiled from an edited ``build_spec(config)`` (e.g. the torso welded in the air)."""
        self.config = config or WorldConfig()
        self.robot_type = self.config.robot_type
        self.joint_names: tuple[str, ...] = joint_names(self.robot_type)
        self.model = model if model is not None else build_model(self.config)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.substeps = self.config.substeps
        self._jq = np.array([m.joint(n).qposadr[0] for n in self.joint_names])
        self._jv = np.array([m.joint(n).dofadr[0] for n in self.joint_names])
        self._act = np.array([m.actuator(n).id for n in self.joint_names])
        ball_joint = m.joint(BALL_BODY)
        self._bq = int(ball_joint.qposadr[0])
        self._bv = int(ball_joint.dofadr[0])
        self._ball_body = m.body(BALL_BODY).id
        torso = m.body(TORSO_BODY).id
        self._robot_bodies = np.array([b for b in range(1, m.nbody) if m.body_rootid[b] == torso])
        self._robot_roots = m.body_rootid[self._robot_bodies]
        self._floor = m.geom(FLOOR_GEOM).id
        self._floor_pair = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_PAIR, BALL_FLOOR_PAIR)
        self._bounce_solref = np.array(self.config.ball_solref)
        self._rest_solref = np.array(self.config.ball_rest_solref)
        self._bounce_min_sq = self.config.ball_bounce_min_speed_m_s**2
        feet = [("lfoot", "ltoe"), ("rfoot", "rtoe")]
        self.foot_geoms = [
            np.array([m.geom(f"{b}_geom").id for b in side if _has_geom(m, f"{b}_geom")]) for side in feet
        ]
        """(left, right): each foot's collider geoms, its sole box and the toe box where the type has one."""
        self._sole_geoms = np.concatenate(self.foot_geoms)
        self._robot_colliders = np.array(
            [
                g
                for g in range(m.ngeom)
                if m.body_rootid[m.geom_bodyid[g]] == torso
                and m.geom_contype[g]
                and not m.geom(g).name.endswith(TWIN_SUFFIX)
            ]
        )
        self.ground_twins = GroundTwins(m) if self.config.foot_ground == "server" else None
        """Where the feet meet the field (foot_ground.py); None: on our joints' feet."""
        # the geoms that meet the field, per foot (the twins when there are twins)
        self._field_foot_geoms = (
            self.foot_geoms
            if self.ground_twins is None
            else [self.ground_twins.twins[np.isin(self.ground_twins.originals, side)] for side in self.foot_geoms]
        )
        self.ball_contact: ServerBallContact | None = None
        if self.config.ball_contact == "server":
            held = self._jv if self.config.ball_contact_motors == "hold" else None
            c = self.config
            pose = (
                ServerPose(m, torso, lead=c.ball_contact_lead, drift=c.ball_contact_drift)
                if c.ball_contact_lead or c.ball_contact_drift
                else None
            )
            self.ball_contact = ServerBallContact(
                m,
                self._ball_body,
                m.geom(BALL_GEOM).id,
                self._robot_colliders,
                held,
                c.ball_contact_field,
                pose,
                foot_colliders(m) if self.ground_twins is not None else None,  # where the twins go
            )
        self._sole_body_geoms = (m.geom("lfoot_geom").id, m.geom("rfoot_geom").id)
        self.stand_pose_rad = standing_pose_rad(self.robot_type)
        self._madr = m.dof_Madr[self._jv]
        self._jv_s = _as_slice(self._jv)  # plain slices where contiguous: cheaper than fancy indexing
        self._act_s = _as_slice(self._act)
        self._views()
        c = self.config  # what worlds stepped together share (step_worlds): substeps, motor, joint layout
        layout = (self._jv.tobytes(), self._act.tobytes())
        self._substep_key = (self.substeps, m.opt.timestep, c.actuator_kv, c.torque_limit_nm, c.torque_cap_rule, layout)
        self.actuation = Actuation(self.robot_type, self.config.stop_rule)
        self.servo_torque_max_nm = np.zeros(len(self.joint_names))
        self.step_count = 0
        self.ball_start_world = np.zeros(3)
        self.ball_offset_m = (0.0, 0.0)
        self._settled: dict[bytes, tuple[mujoco.MjData, np.ndarray, np.ndarray, float]] = {}
        self._ball_rest_z = BALL_RADIUS_M

    # ---- episode control -------------------------------------------------------------------

    def reset(
        self,
        seed: int | None = None,
        *,
        ball_offset_m: tuple[float, float] | None = None,
        foot: str = "right",
        start_pose_rad: np.ndarray | None = None,
    ) -> Observation:
        """The robot settled in ``start_pose_rad`` (default: the standing pose); the ball in
        front of ``foot`` ("right" or "left"), offset by ``ball_offset_m`` or, if not given, by
        ``trial_ball_offset(seed, 0, ball_offset_range_m)`` (trial 0 of the protocol under
        ``seed``; no offset without either). For the left foot the offset's y is mirrored (and
        so is ``ball_lateral_m``): a left kick meets the mirror image of the right kick's ball.
        Returns the first observation (time 0)."""
        if ball_offset_m is None:
            ball_offset_m = (0.0, 0.0) if seed is None else trial_ball_offset(seed, 0, self.config.ball_offset_range_m)
        pose = self.stand_pose_rad if start_pose_rad is None else np.asarray(start_pose_rad, dtype=float)
        key = pose.tobytes()
        if key not in self._settled:
            self._settled[key] = self._settle(pose)
        settled, motor, pending, self._ball_rest_z = self._settled[key]
        if self.ground_twins is not None:
            self.ground_twins.reset()  # the settled robot is at rest: no lead, no drift
        mujoco.mj_copyData(self.data, self.model, settled)
        self.actuation.motor_velocity_rad_s = motor.copy()
        self.actuation.pending_rad_s = pending.copy()
        self._place_ball(ball_offset_m, foot)
        self.step_count = 0
        return self.observe()

    def _settle(self, pose_rad: np.ndarray) -> tuple[mujoco.MjData, np.ndarray, np.ndarray, float]:
        """Place the robot and hold ``pose_rad`` for ``settle_s``; the ball waits aside."""
        mujoco.mj_resetData(self.model, self.data)
        if self.ground_twins is not None:
            self.ground_twins.reset()
        self.model.pair_solref[self._floor_pair] = self._rest_solref
        self._park_ball()
        place_on_ground(self.model, self.data, pose_rad, self._jq, self._sole_geoms)
        self.actuation.reset()
        for _ in range(round(self.config.settle_s / CYCLE_S)):
            q = self.data.qpos[self._jq]
            self._advance(hold_velocity_rad_s(pose_rad, q))
        snapshot = mujoco.MjData(self.model)
        mujoco.mj_copyData(snapshot, self.model, self.data)
        motor, pending = self.actuation.motor_velocity_rad_s.copy(), self.actuation.pending_rad_s.copy()
        return snapshot, motor, pending, float(self.data.qpos[self._bq + 2])

    def _park_ball(self) -> None:
        """Put the ball on the field out of the way; it settles into its (soft) contact while
        the robot settles, so its resting height is known when it is placed."""
        self.data.qpos[self._bq : self._bq + 7] = [0.0, -5.0, BALL_RADIUS_M, 1.0, 0.0, 0.0, 0.0]
        self.data.qvel[self._bv : self._bv + 6] = 0.0

    def _place_ball(self, offset_m: tuple[float, float], foot: str = "right") -> None:
        m, d = self.model, self.data
        if foot not in ("left", "right"):
            raise ValueError(f"foot {foot!r}; valid: left, right")
        side = 0 if foot == "left" else 1
        mirror = -1.0 if foot == "left" else 1.0  # the left foot's ball is the mirror image
        foot_y = d.geom_xpos[self._sole_body_geoms[side]][1]
        # The front of the foot: on type 4 the toe box continues the shorter foot box.
        toe_x = max(_front_x(m, d, g) for g in self.foot_geoms[side])
        pos = np.array(
            [
                toe_x + self.config.ball_gap_m + BALL_RADIUS_M + offset_m[0],
                foot_y + mirror * (self.config.ball_lateral_m + offset_m[1]),
                self._ball_rest_z,
            ]
        )
        d.qpos[self._bq : self._bq + 7] = [*pos, 1.0, 0.0, 0.0, 0.0]
        d.qvel[self._bv : self._bv + 6] = 0.0
        m.pair_solref[self._floor_pair] = self._rest_solref
        mujoco.mj_forward(m, d)
        self.ball_start_world = pos
        self.ball_offset_m = (float(offset_m[0]), float(offset_m[1]))

    def ball_inside_robot_m(self) -> float:
        """How deep the ball lies inside the robot's bodies now [m]; 0 when it is clear of them.
        An offset that brings the ball within the toe puts it inside the foot (``--ball-offset``
        beyond ``ball_gap_m``): the contact then pushes it out and it rolls away before the kick. The
        test is the server rule's own (``ball_contact.find_contacts``) in the present kinematics."""
        contacts = find_contacts(self.model, self.data, self.model.geom(BALL_GEOM).id, self._robot_colliders)
        return max((c.depth_m for c in contacts), default=0.0)

    def put_observed(
        self, obs: Observation, before: Observation | None = None, after: Observation | None = None
    ) -> None:
        """Put the world in an observed state (another simulator's, say): the torso pose, joint
        angles and ball position of ``obs``, the ball at rest; the robot moving with the joint and
        torso velocities of the cycle from ``before`` to ``after`` (their difference over one
        cycle; at rest without them). Positions and velocities of every body follow (mj_forward).
        The lead and drift (``ball_contact.pose``) are left as they are: step them after."""
        m, d = self.model, self.data
        d.qpos[0:3], d.qpos[3:7] = obs.torso_pos_world, obs.torso_quat_wxyz
        d.qpos[self._jq] = obs.q_rad
        d.qvel[:] = 0.0
        if before is not None and after is not None:
            d.qvel[self._jv] = (after.q_rad - before.q_rad) / CYCLE_S
            d.qvel[0:3] = (after.torso_pos_world - before.torso_pos_world) / CYCLE_S
        d.qpos[self._bq : self._bq + 3] = obs.ball_pos_world
        d.qpos[self._bq + 3 : self._bq + 7] = [1.0, 0.0, 0.0, 0.0]
        mujoco.mj_forward(m, d)

    def set_ball(
        self,
        pos_world: ArrayLike,
        vel_world: ArrayLike = (0.0, 0.0, 0.0),
        angvel_rad_s: ArrayLike = (0.0, 0.0, 0.0),
    ) -> None:
        """Put the ball somewhere with a given velocity and spin (world frame): for tests, tuning
        and approach scenarios. Rolling without slipping along +x at v: angvel (0, v/r, 0)."""
        d = self.data
        d.qpos[self._bq : self._bq + 7] = [*np.asarray(pos_world, dtype=float), 1.0, 0.0, 0.0, 0.0]
        d.qvel[self._bv : self._bv + 3] = vel_world
        d.qvel[self._bv + 3 : self._bv + 6] = angvel_rad_s
        mujoco.mj_forward(self.model, d)

    # ---- stepping ---------------------------------------------------------------------------

    def step(self, action: Action | np.ndarray) -> Observation:
        """One 20 ms cycle: ``action``'s command goes in flight, last cycle's reaches the motors."""
        self._advance(_command_rad_s(action))
        return self._end_cycle()

    def _end_cycle(self) -> Observation:
        self.step_count += 1
        return self.observe()

    def _advance(self, command_rad_s: np.ndarray) -> None:
        motor = self._begin_cycle(command_rad_s)
        if self.config.servo == "mujoco":
            mujoco.mj_step(self.model, self.data, nstep=self.substeps)
            self.servo_torque_max_nm = np.abs(self.data.actuator_force[self._act])
        else:
            self.servo_torque_max_nm = self._capped_cycle(motor)

    def _begin_cycle(self, command_rad_s: np.ndarray) -> np.ndarray:
        """Everything of a cycle before its substeps; returns the motor speeds of the cycle."""
        m, d = self.model, self.data
        motor = self.actuation.advance(command_rad_s, d.qpos[self._jq])
        d.ctrl[self._act] = motor
        # The ball bounces off the field only if it meets it faster than the minimum bounce
        # speed; decided while it is in the air, kept while it touches the field.
        height = float(d.qpos[self._bq + 2]) - BALL_RADIUS_M
        if height > BALL_AIRBORNE_M:
            vz = float(d.qvel[self._bv + 2])
            bouncy = vz * vz + 2.0 * 9.81 * height > self._bounce_min_sq
            m.pair_solref[self._floor_pair] = self._bounce_solref if bouncy else self._rest_solref
        if self.ball_contact is not None:
            self.ball_contact.apply(d)
            if self.ground_twins is not None:
                self.ground_twins.place(d, self.ball_contact.posed_xpos, self.ball_contact.posed_xmat)
        c = self.config.body_drag_coef
        if c > 0:
            ids = self._robot_bodies
            w = d.cvel[ids, :3]
            v = d.cvel[ids, 3:] + cross_rows(w, d.xipos[ids] - d.subtree_com[self._robot_roots])
            d.xfrc_applied[ids, :3] = -c * v
            d.xfrc_applied[ids, 3:] = -c * w
        return motor

    def _capped_cycle(self, motor: np.ndarray) -> np.ndarray:
        """The cycle's substeps of the server's capped motor; returns each joint's largest |torque|."""
        speed_per_nm = self.model.opt.timestep / self._qM[self._madr]  # joint speed change per N·m in one substep
        return _cycle_peak_torques(self, motor, speed_per_nm, self._capped_substep)

    def _capped_substep(self, motor: np.ndarray, cap: np.ndarray, reach: np.ndarray) -> np.ndarray:
        """One substep of the server's motor: the joint reaches ``motor`` unless that takes more
        than the cap, and then the motor pushes with exactly ±cap (ODE's velocity motor with
        FMax). A free joint is MuJoCo's implicit velocity servo (stiff gain kv, unclamped: its
        torque kv·(motor − qd) is the one it applies); a saturated joint gets the constant ±cap
        (MuJoCo clamps an actuator whose force is beyond its range and integrates it explicitly).
        Which joints saturate is found as an active set: the step is taken with a first guess of
        the set, and taken again from the saved state while a free joint's torque came out beyond the
        cap (it saturates) or a saturated joint passed its target (it is freed). Returns the
        applied torques. (``_capped_substeps`` takes many worlds' substeps together.)"""
        qd0 = self._qvel[self._jv_s].copy()
        self._save_substep()
        kv = self.config.actuator_kv
        saturated, sign = _first_guess(motor, qd0, reach)
        attempt = 0
        while True:
            qd = self._take_substep(*_servo_commands(saturated, sign, motor, cap, qd0))
            torque, over, passed = _substep_outcome(saturated, sign, motor, cap, qd, kv, attempt)
            if not (over.any() or passed.any()):
                return torque
            saturated, sign = _revise_set(saturated, sign, torque, over, passed)
            self._restore_substep()
            attempt += 1

    def _save_substep(self) -> None:
        d = self.data
        np.copyto(self._saved_qpos, d.qpos)
        np.copyto(self._saved_qvel, d.qvel)
        np.copyto(self._saved_warm, d.qacc_warmstart)
        self._saved_time = d.time

    def _take_substep(self, ctrl: np.ndarray, low_nm: np.ndarray, high_nm: np.ndarray) -> np.ndarray:
        """One ``mj_step`` with these servo speeds and force ranges; the joint speeds after it (a view)."""
        act = self._act_s
        self._ctrl[act] = ctrl
        self._forcerange[act, 0] = low_nm
        self._forcerange[act, 1] = high_nm
        mujoco.mj_step(self.model, self.data)
        return self._qvel[self._jv_s]

    def _restore_substep(self) -> None:
        d = self.data
        np.copyto(d.qpos, self._saved_qpos)
        np.copyto(d.qvel, self._saved_qvel)
        np.copyto(d.qacc_warmstart, self._saved_warm)
        d.time = self._saved_time

    def _views(self) -> None:
        """Cache the numpy views of MjData's arrays (each attribute access builds a new view)."""
        self._qvel, self._ctrl, self._qM = self.data.qvel, self.data.ctrl, self.data.qM
        self._forcerange = self.model.actuator_forcerange
        self._saved_qpos = np.empty_like(self.data.qpos)  # the substep's start, to take it again
        self._saved_qvel = np.empty_like(self.data.qvel)
        self._saved_warm = np.empty_like(self.data.qacc_warmstart)
        self._saved_time = 0.0

    def servo_torque_nm(self) -> np.ndarray:
        """The largest |servo torque| of each joint over the last cycle's substeps, canonical
        order [N·m]."""
        return self.servo_torque_max_nm.copy()

    # ---- reading the state ------------------------------------------------------------------

    def observe(self) -> Observation:
        d = self.data
        return Observation(
            time_s=self.step_count * CYCLE_S,
            step=self.step_count,
            q_rad=d.qpos[self._jq].copy(),
            qd_rad_s=d.qvel[self._jv].copy(),
            torso_pos_world=d.qpos[0:3].copy(),
            torso_quat_wxyz=d.qpos[3:7].copy(),
            torso_angvel_local_rad_s=d.qvel[3:6].copy(),
            ball_pos_world=d.qpos[self._bq : self._bq + 3].copy(),
            ball_vel_world=d.qvel[self._bv : self._bv + 3].copy(),
        )

    @property
    def time_s(self) -> float:
        return self.step_count * CYCLE_S

    def ball_speed_m_s(self) -> float:
        v = self.data.qvel[self._bv : self._bv + 3]
        return float(math.sqrt(float(v @ v)))

    def ball_angvel_world(self) -> np.ndarray:
        """The ball's angular velocity in the world frame [rad/s] (its free joint gives it in the
        ball's own frame)."""
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, self.data.qpos[self._bq + 3 : self._bq + 7])
        return rot.reshape(3, 3) @ self.data.qvel[self._bv + 3 : self._bv + 6]

    def torso_height_m(self) -> float:
        return float(self.data.qpos[2])

    def close(self) -> None:
        """Nothing to release (the KickSimulator contract)."""

    def torso_tilt_rad(self) -> float:
        """Angle between the torso's z axis and the world's."""
        return tilt_rad(self.data.qpos[3:7])

    def foot_contacts(self) -> np.ndarray:
        """(left, right): does a sole geom touch the field?"""
        d = self.data
        out = np.zeros(2, dtype=bool)
        if d.ncon == 0:
            return out
        pairs = d.contact.geom[: d.ncon]
        for side, geoms in enumerate(self._field_foot_geoms):
            hit = (np.isin(pairs[:, 0], geoms) & (pairs[:, 1] == self._floor)) | (
                np.isin(pairs[:, 1], geoms) & (pairs[:, 0] == self._floor)
            )
            out[side] = bool(hit.any())
        return out


def step_worlds(worlds: Sequence[KickWorld], actions: Sequence[Action | np.ndarray]) -> list[Observation]:
    """``world.step(action)`` for each world and its action, with the capped motor's per-substep
    vector work done once for all of them (``_capped_cycle``): the same physics, bit for bit, as
    stepping them in turn, for less Python per world. Worlds whose substep settings or joint
    layout differ from the first capped one's, worlds on MuJoCo's servo, and worlds that share
    one MjModel are stepped on their own."""
    capped = [w for w in worlds if w.config.servo != "mujoco"]
    key = capped[0]._substep_key if capped else None
    joins = [w.config.servo != "mujoco" and w._substep_key == key for w in worlds]
    if sum(joins) < 2 or len({id(w.model) for w in worlds}) < len(worlds):  # a model holds per-world state
        return [world.step(action) for world, action in zip(worlds, actions, strict=True)]
    batch, motors, out = [], [], list[Observation | None]()
    for world, action, join in zip(worlds, actions, joins, strict=True):
        if join:
            motors.append(world._begin_cycle(_command_rad_s(action)))
            batch.append(world)
        out.append(None if join else world.step(action))
    _capped_cycle(batch, np.stack(motors))
    return [o if o is not None else world._end_cycle() for world, o in zip(worlds, out, strict=True)]


def _command_rad_s(action: Action | np.ndarray) -> np.ndarray:
    """The joint velocity command of an action (an ``Action`` or the bare vector)."""
    return np.asarray(action.joint_velocity_rad_s if isinstance(action, Action) else action, dtype=float)


def _capped_cycle(worlds: Sequence[KickWorld], motor: np.ndarray) -> None:
    """``KickWorld._capped_cycle`` of each world, the substeps taken together (``motor``: one row
    per world; all with the same substep settings)."""
    speed_per_nm = np.empty(motor.shape)
    for i, w in enumerate(worlds):
        speed_per_nm[i] = w._qM[w._madr]
    np.divide(worlds[0].model.opt.timestep, speed_per_nm, out=speed_per_nm)
    peak = _cycle_peak_torques(worlds[0], motor, speed_per_nm, functools.partial(_capped_substeps, worlds))
    for world, row in zip(worlds, peak, strict=True):
        world.servo_torque_max_nm = row


def _cycle_peak_torques(world: KickWorld, motor: np.ndarray, speed_per_nm: np.ndarray, substep) -> np.ndarray:
    """Run ``world.substeps`` substeps, ``substep(motor, cap, reach)`` each, under the cap rule of
    ``world``'s config; returns the largest |torque| of each joint. ``speed_per_nm``: the joint
    speed change per N·m in one substep (a row per world, or one world's vector)."""
    cap_nm, dt = world.config.torque_limit_nm, world.model.opt.timestep
    cap = np.full(speed_per_nm.shape, cap_nm)
    reach = speed_per_nm * cap
    # "cycle": the impulse left this cycle [N·m·s], spent as early as the joint needs it
    budget = np.full(speed_per_nm.shape, cap_nm * CYCLE_S) if world.config.torque_cap_rule == "cycle" else None
    peak = np.zeros(speed_per_nm.shape)
    for _ in range(world.substeps):
        if budget is not None:
            cap = budget / dt
            reach = speed_per_nm * cap
        torque = np.abs(substep(motor, cap, reach))
        if budget is not None:
            budget = np.maximum(0.0, budget - torque * dt)
        peak = np.maximum(peak, torque)
    return peak


def _capped_substeps(worlds: Sequence[KickWorld], motor: np.ndarray, cap: np.ndarray, reach: np.ndarray) -> np.ndarray:
    """``KickWorld._capped_substep`` of each world (a row of ``motor``, ``cap``, ``reach`` each),
    the vector work done once on the stacked rows. Every operation on them is elementwise, so
    each world's result is the one it gets alone; a world retakes only its own substep."""
    qd0 = np.empty(motor.shape)
    for i, w in enumerate(worlds):
        qd0[i] = w._qvel[w._jv_s]
        w._save_substep()
    kv = worlds[0].config.actuator_kv
    saturated, sign = _first_guess(motor, qd0, reach)
    torque = np.empty(motor.shape)
    todo = np.arange(len(worlds))  # the worlds whose substep is not yet taken for good
    s, g, mo, c, q0 = saturated, sign, motor, cap, qd0
    attempt = 0
    while True:
        ctrl, low, high = _servo_commands(s, g, mo, c, q0)
        qd = np.empty(mo.shape)
        for i, k in enumerate(todo):
            qd[i] = worlds[int(k)]._take_substep(ctrl[i], low[i], high[i])
        t, over, passed = _substep_outcome(s, g, mo, c, qd, kv, attempt)
        torque[todo] = t
        again = over.any(axis=1) | passed.any(axis=1)
        if not again.any():
            return torque
        s, g = _revise_set(s[again], g[again], t[again], over[again], passed[again])
        todo = todo[again]
        mo, c, q0 = motor[todo], cap[todo], qd0[todo]
        for k in todo:
            worlds[int(k)]._restore_substep()
        attempt += 1


def _first_guess(motor: np.ndarray, qd0: np.ndarray, reach: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The first guess of the saturated set and the push's sign: a joint saturates when one
    substep at the cap does not reach its target (``reach``, the speed change dt·cap/M, M the
    joint's inertia at the cycle start)."""
    error = motor - qd0
    return np.abs(error) >= reach, np.sign(error)


def _servo_commands(
    saturated: np.ndarray, sign: np.ndarray, motor: np.ndarray, cap: np.ndarray, qd0: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Servo speeds and force ranges for a saturated set: a saturated joint is driven far past
    its target (so MuJoCo clamps it to exactly ±cap), a free one towards ``motor``, unlimited."""
    ctrl = np.where(saturated, qd0 + sign * SATURATING_ERROR_RAD_S, motor)
    return ctrl, np.where(saturated, -cap, -UNLIMITED_NM), np.where(saturated, cap, UNLIMITED_NM)


def _substep_outcome(
    saturated: np.ndarray, sign: np.ndarray, motor: np.ndarray, cap: np.ndarray, qd: np.ndarray, kv: float, attempt: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The torques a substep applied (joint speeds ``qd`` after it), the free joints whose torque
    came out beyond the cap, and the saturated ones that passed their target. After
    MAX_ACTIVE_SET_PASSES attempts joints are only saturated, never freed, so the retakes end
    (each adds one) and the cap holds in every substep."""
    torque = np.where(saturated, sign * cap, kv * (motor - qd))
    over = ~saturated & (np.abs(torque) > cap)
    passed = saturated & (sign * (qd - motor) > 0) if attempt < MAX_ACTIVE_SET_PASSES else over & False
    return torque, over, passed


def _revise_set(
    saturated: np.ndarray, sign: np.ndarray, torque: np.ndarray, over: np.ndarray, passed: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The next guess: saturate the joints beyond the cap (pushing the way their torque did);
    free the passed ones only when none is (per row)."""
    any_over = over.any(axis=-1, keepdims=True)
    return np.where(any_over, saturated | over, saturated & ~passed), np.where(over, np.sign(torque), sign)


def tilt_rad(quat_wxyz: np.ndarray) -> float:
    """Angle between a body's z axis and the world's, for its orientation ``quat_wxyz`` (any norm)."""
    _w, x, y, _z = quat_wxyz
    cos_tilt = 1.0 - 2.0 * (x * x + y * y) / float(np.dot(quat_wxyz, quat_wxyz))
    return float(math.acos(max(-1.0, min(1.0, cos_tilt))))


def _as_slice(index: np.ndarray) -> slice | np.ndarray:
    if len(index) and np.array_equal(index, np.arange(index[0], index[0] + len(index))):
        return slice(int(index[0]), int(index[0]) + len(index))
    return index


def _front_x(model: mujoco.MjModel, data: mujoco.MjData, geom_id: int) -> float:
    """Largest world x of a box geom's corners (its front edge for a foot)."""
    return float(box_corners_world(model, data, geom_id)[:, 0].max())


def _has_geom(model: mujoco.MjModel, name: str) -> bool:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name) >= 0
