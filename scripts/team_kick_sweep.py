"""Why does UT Austin Villa's kick go 5.8 m in our world and 2.05 m in SimSpark? A sweep.

Plays a team kick (default UT's ``kick.skl``, right leg, ``defaultParams.txt`` +
``defaultParams_t0.txt``; ``--kick`` also takes UT types 1-4, FC Portugal r0/r4 and DreamWing)
under the evaluation protocol (``run_trial``: same ball offsets, same end rule) in a series of
worlds or set-ups that each change one thing (the team's own ball spot, going back to the start
pose after the kick, start pose, foot–ball contact, friction, servo, armature, substeps, ball
drag law, SimSpark's self-collision freeze), and prints per variant: launch speed (peak ball speed), launch
elevation, the right foot's speed just before it meets the ball, the ball's travel in the air
and on the ground, the final distance and lateral offset, falls. docs/team_kicks.md gives the
results and what they mean.

    .venv/bin/python scripts/team_kick_sweep.py                 # every variant, 20 trials each
    .venv/bin/python scripts/team_kick_sweep.py --trials 5 --only base team_spot
    .venv/bin/python scripts/team_kick_sweep.py --kick fcp_r0 --only base team_spot return_stand
    .venv/bin/python scripts/team_kick_sweep.py --list
    .venv/bin/python scripts/team_kick_sweep.py --json out.json

Seeded: the ball offsets are the protocol's (``trial_ball_offset(seed, i)``); the same options
give the same numbers. One core; about 2 s per variant at 20 trials on a quiet machine.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

import mujoco
import numpy as np

from k2p.motion.evaluate import Protocol, run_trial, trial_ball_offset
from k2p.motion.fileio import write_atomic
from k2p.motion.formats import load_motion
from k2p.motion.player import KeyframePlayer
from k2p.motion.world import WorldConfig
from k2p.motion.world.ball import BALL_MASS_KG, BALL_RADIUS_M
from k2p.motion.world.kick_world import KickWorld
from k2p.motion.world.scene import BALL_GEOM

REPO = Path(__file__).resolve().parents[1]
EXTERNAL = REPO.parent / "shared" / "external-keyframes"
UT = EXTERNAL / "utaustinvilla"

# UT's fixed-kick optimisation (optimizationbehaviors.cc, OptimizationBehaviorFixedKick::beam)
# beams the agent to (kick_xoffset, kick_yoffset) with the ball at the origin, stands 3 s, kicks
# with the LEFT leg. Mirrored for the right leg (type 0): the ball 0.1876 m ahead of the torso
# centre and 0.0813 m to its right; ``_ut_spot`` reads the offsets of each type's parameter files.
# FC Portugal's Basic_Kick walks until the ball, in the torso frame, is inside ball_x_limits ×
# ball_y_limits (per robot type), with the torso turned bias_dir = 22° (type 0/4) LEFT of the
# kick direction: the kick is meant to go 22° to the right of the torso heading. Centres:
FCP_BALL_REL_TORSO_M = {0: (0.2025, -0.1075), 4: (0.2075, -0.075)}
FCP_BIAS_DIR_DEG = {0: 22.0, 4: 22.0}
# DreamWing3D's motion editor (FCP-based) plays recorded kicks once the ball is inside its
# kickable_area (0.2, 0.22, -0.125, 0.095); read as y in [-0.125, -0.095]: centre (0.21, -0.11).
DW_BALL_REL_TORSO_M = (0.21, -0.11)


@dataclass(frozen=True)
class Kick:
    name: str
    path: Path
    robot_type: int
    params: tuple[Path, ...] = ()
    skill: str | None = None
    spot_rel_torso_m: tuple[float, float] = (math.nan, math.nan)
    """The ball centre relative to the torso centre the team's agent kicks from (x fwd, y left)."""


def _ut_spot(t: int) -> tuple[float, float]:
    vals = {}
    for f in (UT / "paramfiles" / "defaultParams.txt", UT / "paramfiles" / f"defaultParams_t{t}.txt"):
        for line in f.read_text().splitlines():
            parts = line.split()
            if len(parts) >= 2 and parts[0] in ("kick_xoffset", "kick_yoffset"):
                vals[parts[0]] = float(parts[1])
    # left-leg optimisation: agent at (xoffset, yoffset), ball at 0 -> ball at (-x, -y) from the
    # torso; mirrored for the right leg: (-x, +y)
    return -vals["kick_xoffset"], vals["kick_yoffset"]


def kicks() -> dict[str, Kick]:
    out = {}
    for t in range(5):
        out[f"ut{t}"] = Kick(
            f"ut{t}",
            UT / "skills" / "kick.skl",
            t,
            (UT / "paramfiles" / "defaultParams.txt", UT / "paramfiles" / f"defaultParams_t{t}.txt"),
            "SKILL_KICK_RIGHT_LEG",
            _ut_spot(t),
        )
    out["fcp_r0"] = Kick(
        "fcp_r0",
        EXTERNAL / "fcportugal" / "slot" / "r0" / "Kick_Motion.xml",
        0,
        spot_rel_torso_m=FCP_BALL_REL_TORSO_M[0],
    )
    out["fcp_r4"] = Kick(
        "fcp_r4",
        EXTERNAL / "fcportugal" / "slot" / "r4" / "Kick_Motion.xml",
        4,
        spot_rel_torso_m=FCP_BALL_REL_TORSO_M[4],
    )
    out["dw"] = Kick(
        "dw",
        EXTERNAL / "dreamwing3d" / "Apollo_Open_Motion" / "Kick_15M_t0_Right.txt",
        0,
        spot_rel_torso_m=DW_BALL_REL_TORSO_M,
    )
    return out


# SimSpark's foot–ball contact (nao-model-facts §1.4, mixed pair): ERP 0.55, CFM 0.02505, one
# ODE step h = 0.02 s. ODE's spring/damper equivalent: kp = ERP/(h·CFM), kd = (1 − ERP)/CFM.
ODE_H_S = 0.02
ODE_ERP, ODE_CFM = 0.55, 0.02505
ODE_KP = ODE_ERP / (ODE_H_S * ODE_CFM)  # 1097.8 N/m
ODE_KD = (1.0 - ODE_ERP) / ODE_CFM  # 17.96 N·s/m
# SimSpark's ball (ball.rsg): linear drag force −0.01·v, angular drag torque −5e-5·ω.
SIMSPARK_BALL_LIN_DRAG = 0.01
SIMSPARK_BALL_ANG_DRAG = 5e-5


@dataclass(frozen=True)
class Variant:
    name: str
    what: str
    config: dict = field(default_factory=dict)
    """WorldConfig overrides."""
    team_spot: bool = False
    """Place the ball where the team's agent kicks it from (relative to the torso)."""
    return_to_stand: bool = False
    """After the kick says done, P-control back to the start pose (what the teams' agents do:
    UT's kick ends with a reset state, FCP/DreamWing hand over to the walk) instead of holding
    the kick's last pose."""
    stand_legs_deg: tuple[float, float, float] | None = None
    """Start pose hip pitch / knee / ankle pitch of both legs instead of ours (20/−40/20)."""
    foot_ball_solref: tuple[float, float] | None = None
    """MuJoCo solref of the ball–robot pairs only (the ball–field pair keeps ball_solref)."""
    simspark_ball_drag: bool = False
    """SimSpark's ball drag (ball.rsg) instead of our law; roll extrapolation off."""
    extrapolate_roll: bool = True
    freeze_clearance_m: float | None = None
    """Emulate SimSpark's self-collision freeze (≥ 0.7.2): when two non-adjacent robot boxes
    come closer than this (negative: penetrate deeper than −this), the joints of both limbs are
    held for 1.0 s, then may not freeze again for 2.0 s."""


VARIANTS: tuple[Variant, ...] = (
    Variant("base", "WorldConfig() defaults"),
    Variant("no_extrap", "defaults, roll simulated to the end", extrapolate_roll=False),
    Variant(
        "team_spot",
        "ball where the team's agent kicks from (UT: optimiser beam; FCP/DW: kick area centre)",
        team_spot=True,
    ),
    Variant(
        "team_spot_fixed",
        "team spot, no random offset (UT's fixed-kick protocol)",
        team_spot=True,
        config={"ball_offset_range_m": 0.0},
    ),
    Variant(
        "return_stand",
        "after done, P-control back to the start pose instead of holding the last pose",
        return_to_stand=True,
    ),
    Variant("team_spot_return", "team spot + return to the start pose", team_spot=True, return_to_stand=True),
    Variant("freeze_pen_4cm", "self-collision freeze when boxes penetrate > 4 cm", freeze_clearance_m=-0.04),
    Variant("freeze_touch", "self-collision freeze when boxes touch", freeze_clearance_m=0.0),
    Variant(
        "freeze_clear_4cm", "self-collision freeze when boxes come within 4 cm (legs only)", freeze_clearance_m=0.04
    ),
    Variant("gap_0", "ball touching the toe (gap 0 instead of 3 cm)", config={"ball_gap_m": 0.0}),
    Variant("gap_6", "ball gap 6 cm", config={"ball_gap_m": 0.06}),
    Variant("lat_-2", "ball 2 cm right of the foot centre line", config={"ball_lateral_m": -0.02}),
    Variant("lat_-4", "ball 4 cm right of the foot centre line", config={"ball_lateral_m": -0.04}),
    Variant(
        "stand_18_30", "start pose = the kick's own first leg targets 18/-30/18", stand_legs_deg=(18.0, -30.0, 18.0)
    ),
    Variant("stand_30_60", "deeper start crouch 30/-60/30", stand_legs_deg=(30.0, -60.0, 30.0)),
    Variant(
        "ball_crit", "foot-ball contact critically damped, solref (0.062, 1): no bounce", foot_ball_solref=(0.062, 1.0)
    ),
    Variant(
        "ball_ode",
        "foot-ball contact = ODE's ERP/CFM spring-damper, mass-normalised (overdamped)",
        foot_ball_solref=(-ODE_KP / BALL_MASS_KG, -ODE_KD / BALL_MASS_KG),
    ),
    Variant("ball_mu_1", "ball friction 1.0", config={"ball_friction": 1.0}),
    Variant("ball_mu_2", "ball friction 2.0", config={"ball_friction": 2.0}),
    Variant("ball_mu_0.2", "ball friction 0.2", config={"ball_friction": 0.2}),
    Variant("robot_mu_3", "robot-field friction 3.0", config={"robot_friction": 3.0}),
    Variant("servo_mujoco", "plain MuJoCo clamped servo (no shaping)", config={"servo": "mujoco"}),
    Variant("arm_0.003", "joint armature 0.003", config={"joint_armature": 0.003}),
    Variant("arm_0.001", "joint armature 0.001", config={"joint_armature": 0.001}),
    Variant("kv_60", "servo gain kv 60", config={"actuator_kv": 60.0}),
    Variant("substeps_6", "6 substeps (3.3 ms)", config={"substeps": 6}),
    Variant("substeps_8", "8 substeps (2.5 ms)", config={"substeps": 8}),
    Variant("substeps_12", "12 substeps (1.7 ms)", config={"substeps": 12}),
    Variant("substeps_16", "16 substeps (1.25 ms)", config={"substeps": 16}),
    Variant(
        "simspark_drag",
        "SimSpark ball drag (lin 0.01, ang 5e-5) instead of our law",
        simspark_ball_drag=True,
        extrapolate_roll=False,
    ),
    Variant(
        "team_spot_simspark_drag",
        "team spot + SimSpark ball drag",
        team_spot=True,
        simspark_ball_drag=True,
        extrapolate_roll=False,
    ),
    Variant(
        "team_spot_fixed_simspark_drag",
        "team spot, no offset, SimSpark ball drag",
        team_spot=True,
        simspark_ball_drag=True,
        extrapolate_roll=False,
        config={"ball_offset_range_m": 0.0},
    ),
)


class ProbeWorld(KickWorld):
    """The kick world plus what the sweep measures: the right foot's speed in the cycle before
    it first touches the ball, where the ball first lands, and the variant's model edits."""

    def __init__(self, config: WorldConfig, variant: Variant) -> None:
        super().__init__(config)
        m = self.model
        if variant.stand_legs_deg is not None:
            hip, knee, ankle = np.radians(variant.stand_legs_deg)
            for side in "lr":
                for j, value in ((3, hip), (4, knee), (5, ankle)):
                    self.stand_pose_rad[self.joint_names.index(f"{side}lj{j}")] = value
        robot_pairs = [p for p in range(m.npair) if p != self._floor_pair]
        if variant.foot_ball_solref is not None:
            m.pair_solref[robot_pairs] = variant.foot_ball_solref
        if variant.simspark_ball_drag:
            m.dof_damping[self._bv : self._bv + 3] = SIMSPARK_BALL_LIN_DRAG
            m.dof_damping[self._bv + 3 : self._bv + 6] = SIMSPARK_BALL_ANG_DRAG
        self._ball_geom = m.geom(BALL_GEOM).id
        self._robot_pair_geoms = {int(m.pair_geom1[p]) for p in robot_pairs} | {
            int(m.pair_geom2[p]) for p in robot_pairs
        }
        self._robot_pair_geoms.discard(self._ball_geom)
        self._foot_ids = [m.geom(n).id for n in ("rfoot_geom", "rtoe_geom") if _geom(m, n)]
        self._vel6 = np.zeros(6)

    def reset_probe(self) -> None:
        self.foot_speed_before_m_s = math.nan
        self.first_touch_geom: str | None = None
        self.landing_x_m = math.nan
        self._prev_foot_v = np.zeros(3)
        self._touched = False
        self._airborne = False

    def _foot_velocity(self) -> np.ndarray:
        """Linear velocity of the right foot's front-face centre, world frame [m/s]."""
        g = self._rfoot_geom
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_GEOM, g, self._vel6, 0)
        rot = self.data.geom_xmat[g].reshape(3, 3)
        front = rot @ np.array([self.model.geom_size[g][0], 0.0, 0.0])
        return self._vel6[3:] + np.cross(self._vel6[:3], front)

    def step(self, action):
        foot_v = self._foot_velocity()
        obs = super().step(action)
        d = self.data
        # The first touch is the first cycle after which the (resting) ball moves; a contact that
        # starts and ends inside one cycle's substeps is not in d.contact at the cycle's end.
        if not self._touched and float(np.linalg.norm(obs.ball_vel_world)) > 0.05:
            self._touched = True
            self.foot_speed_before_m_s = float(np.linalg.norm(foot_v))
            self.first_touch_geom = "?"
            for c in d.contact[: d.ncon]:
                pair = {int(c.geom1), int(c.geom2)}
                if self._ball_geom in pair and pair & self._robot_pair_geoms:
                    other = (pair - {self._ball_geom}).pop()
                    self.first_touch_geom = mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, other)
                    break
        height = float(obs.ball_pos_world[2]) - BALL_RADIUS_M
        if self._touched and height > 0.005:
            self._airborne = True
        elif self._airborne and math.isnan(self.landing_x_m) and height < 0.001:
            self.landing_x_m = float(obs.ball_pos_world[0] - self.ball_start_world[0])
        return obs


def _geom(model: mujoco.MjModel, name: str) -> bool:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name) >= 0


class LaunchProbe:
    """Wraps the world's step to keep the ball velocity at its peak speed (the launch)."""

    def __init__(self, world: ProbeWorld) -> None:
        self.world = world
        self.peak = 0.0
        self.launch_vel = np.zeros(3)
        self.launch_spin = np.zeros(3)
        inner = world.step

        def step(action):
            obs = inner(action)
            speed = float(np.linalg.norm(obs.ball_vel_world))
            if speed > self.peak:
                self.peak = speed
                self.launch_vel = obs.ball_vel_world.copy()
                self.launch_spin = world.ball_angvel_world()
            return obs

        world.step = step


class ReturnToStand:
    """A kick source that, once the kick says done, P-controls back to the start pose."""

    def __init__(self, inner, stand_pose_rad: np.ndarray) -> None:
        self.inner, self.stand = inner, stand_pose_rad
        self.robot_type = inner.robot_type
        self._done = False

    def reset(self, obs) -> None:
        self.inner.reset(obs)
        self._done = False

    def act(self, obs):
        from k2p.motion.policy import Action
        from k2p.motion.world.stand import hold_velocity_rad_s

        if not self._done:
            action = self.inner.act(obs)
            if not action.done:
                return action
            self._done = True
        return Action(hold_velocity_rad_s(self.stand, obs.q_rad), self.stand.copy(), done=True)


SC_EXEMPT = {
    frozenset(p)
    for p in (
        ("torso", "lthigh"),
        ("torso", "rthigh"),
        ("lthigh", "lshank"),
        ("rthigh", "rshank"),
        ("lshank", "lfoot"),
        ("rshank", "rfoot"),
        ("lfoot", "ltoe"),
        ("rfoot", "rtoe"),
    )
}
"""Pairs SimSpark's self-collision check skips (nao-model-facts §1.3)."""


def box_separation_m(pa, Ra, ha, pb, Rb, hb) -> float:
    """Separating-axis distance of two oriented boxes (largest gap over the 15 axes; negative:
    they overlap by at least that much)."""
    T = pb - pa
    axes = [Ra[:, i] for i in range(3)] + [Rb[:, j] for j in range(3)]
    for i in range(3):
        for j in range(3):
            c = np.cross(Ra[:, i], Rb[:, j])
            n = np.linalg.norm(c)
            if n > 1e-6:
                axes.append(c / n)
    A = np.array(axes)
    ra = np.abs(A @ Ra) @ ha
    rb = np.abs(A @ Rb) @ hb
    return float(np.max(np.abs(A @ T) - ra - rb))


class SelfCollisionFreeze:
    """Wraps a kick source: SimSpark's self-collision rule, emulated on our boxes."""

    def __init__(self, inner, world: KickWorld, clearance_m: float) -> None:
        self.inner, self.world, self.clearance = inner, world, clearance_m
        self.robot_type = inner.robot_type
        m = world.model
        torso = m.body("torso").id
        boxes = [
            g
            for g in range(m.ngeom)
            if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX
            and m.body_rootid[m.geom_bodyid[g]] == torso
            and (m.geom_contype[g] or m.geom_conaffinity[g])
        ]
        name = {g: mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g).removesuffix("_geom") for g in boxes}
        legs_only = clearance_m > 0  # a positive clearance would flag the arms' own standing pose
        self.pairs = [
            (a, b)
            for i, a in enumerate(boxes)
            for b in boxes[i + 1 :]
            if frozenset((name[a], name[b])) not in SC_EXEMPT
            and not (legs_only and ("arm" in name[a] or "arm" in name[b]))
        ]
        self.limb = {g: self._limb_joints(name[g]) for g in boxes}
        self.frozen_until = np.full(len(world.joint_names), -1)
        self.thaw_until = np.full(len(world.joint_names), -1)
        self.events: list[tuple[int, str, str]] = []
        self._name = name

    def _limb_joints(self, box: str) -> np.ndarray:
        names = self.world.joint_names
        if box == "torso":
            return np.zeros(len(names), dtype=bool)
        prefix = box[0] + ("l" if any(k in box for k in ("thigh", "shank", "foot", "toe")) else "a") + "j"
        return np.array([n.startswith(prefix) for n in names])

    def reset(self, obs) -> None:
        self.inner.reset(obs)
        self.frozen_until[:] = -1
        self.thaw_until[:] = -1
        self.events = []

    def act(self, obs):
        from k2p.motion.policy import Action

        action = self.inner.act(obs)
        n = obs.step
        m, d = self.world.model, self.world.data
        for a, b in self.pairs:
            sep = box_separation_m(
                d.geom_xpos[a],
                d.geom_xmat[a].reshape(3, 3),
                m.geom_size[a],
                d.geom_xpos[b],
                d.geom_xmat[b].reshape(3, 3),
                m.geom_size[b],
            )
            if sep < self.clearance:
                limb = self.limb[a] | self.limb[b]
                can = limb & (self.frozen_until < n) & (self.thaw_until < n)
                if can.any():
                    self.frozen_until[can] = n + 50
                    self.thaw_until[can] = n + 150
                    self.events.append((n, self._name[a], self._name[b]))
        v = action.joint_velocity_rad_s.copy()
        v[self.frozen_until >= n] = 0.0
        return Action(v, action.q_target_rad, action.done)


def ball_gap_for_spot(config: WorldConfig, variant: Variant, spot: tuple[float, float]) -> tuple[float, float]:
    """ball_gap_m and ball_lateral_m that put the ball centre at ``spot`` relative to the
    torso centre of the settled start (measured in a world of this config)."""
    world = ProbeWorld(config, replace(variant, team_spot=False))
    world.reset()
    torso = world.data.qpos[0:3]
    g = world._rfoot_geom
    foot = world.data.geom_xpos[g]
    toe_x = foot[0] + world.model.geom_size[g][0]
    gap = torso[0] + spot[0] - toe_x - BALL_RADIUS_M
    lateral = torso[1] + spot[1] - foot[1]
    return float(gap), float(lateral)


def run_variant(variant: Variant, kick: Kick, motion, trials: int, seed: int) -> dict:
    config = WorldConfig(robot_type=kick.robot_type, **variant.config)
    extra: dict = {}
    if variant.team_spot:
        gap, lateral = ball_gap_for_spot(config, variant, kick.spot_rel_torso_m)
        config = replace(config, ball_gap_m=gap, ball_lateral_m=lateral)
        extra = {"ball_gap_m": gap, "ball_lateral_m": lateral}
    if variant.simspark_ball_drag:
        config = replace(config, ball_drag=False)
    world = ProbeWorld(config, variant)
    probe = LaunchProbe(world)
    protocol = Protocol(extrapolate_roll=variant.extrapolate_roll)
    rows = []
    t0 = time.perf_counter()
    for i in range(trials):
        world.reset_probe()
        probe.peak = 0.0
        policy = KeyframePlayer(motion)
        if variant.return_to_stand:
            policy = ReturnToStand(policy, world.stand_pose_rad)
        if variant.freeze_clearance_m is not None:
            policy = SelfCollisionFreeze(policy, world, variant.freeze_clearance_m)
        offset = trial_ball_offset(seed, i, config.ball_offset_range_m)
        r = run_trial(world, policy, offset, protocol)
        v = probe.launch_vel
        rows.append(
            {
                "distance_m": r.distance_m,
                "lateral_m": r.lateral_m,
                "fell": r.fell,
                "launch_m_s": r.launch_speed_m_s,
                "launch_elev_deg": math.degrees(math.atan2(v[2], math.hypot(v[0], v[1]))),
                "launch_dir_deg": math.degrees(math.atan2(v[1], v[0])),
                "spin_y_rad_s": float(probe.launch_spin[1]),
                "foot_m_s": world.foot_speed_before_m_s,
                "first_landing_m": world.landing_x_m,
                "height_m": r.height_max_m,
                "touch": world.first_touch_geom,
                "freezes": list(getattr(policy, "events", [])),
            }
        )

    def stat(key: str) -> tuple[float, float]:
        a = np.array([row[key] for row in rows], dtype=float)
        a = a[np.isfinite(a)]
        return (float(a.mean()), float(a.std())) if len(a) else (math.nan, math.nan)

    summary = {
        k: stat(k)
        for k in (
            "distance_m",
            "lateral_m",
            "launch_m_s",
            "launch_elev_deg",
            "launch_dir_deg",
            "spin_y_rad_s",
            "foot_m_s",
            "first_landing_m",
            "height_m",
        )
    }
    summary["fall_rate"] = float(np.mean([row["fell"] for row in rows]))
    summary["ratio_ball_foot"] = summary["launch_m_s"][0] / summary["foot_m_s"][0]
    return {
        "name": variant.name,
        "what": variant.what,
        "trials": trials,
        "seed": seed,
        **extra,
        "summary": summary,
        "wall_s": time.perf_counter() - t0,
        "rows": rows,
    }


def load_kick(kick: Kick):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_motion(kick.path, robot_type=kick.robot_type, params=kick.params, skill=kick.skill)


def load_ut_kick(robot_type: int = 0):
    return load_kick(kicks()[f"ut{robot_type}"])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--kick", default="ut0", help="ut0..ut4, fcp_r0, fcp_r4, dw (default ut0)")
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--only", nargs="*", help="variant names (default: all)")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--json", type=Path, help="write every result (with trials) to this file")
    args = ap.parse_args(argv)
    if args.list:
        for v in VARIANTS:
            print(f"{v.name:28s} {v.what}")
        return 0
    names = {v.name for v in VARIANTS}
    unknown = set(args.only or ()) - names
    if unknown:
        print(
            f"team_kick_sweep: unknown variant(s) {sorted(unknown)}; valid: {', '.join(sorted(names))}", file=sys.stderr
        )
        return 2
    table = kicks()
    if args.kick not in table:
        print(f"team_kick_sweep: unknown kick {args.kick!r}; valid: {', '.join(table)}", file=sys.stderr)
        return 2
    kick = table[args.kick]
    motion = load_kick(kick)
    print(
        f"kick {kick.name}: {kick.path.name} type {kick.robot_type}, team ball spot rel. torso "
        f"{kick.spot_rel_torso_m}, {args.trials} trials, seed {args.seed}"
    )
    out = []
    header = (
        f"{'variant':28s} {'dist m':>13s} {'lat m':>6s} {'launch m/s':>12s} {'elev°':>6s} "
        f"{'foot m/s':>9s} {'ball/foot':>9s} {'1st land m':>10s} {'spin_y':>7s} {'falls':>5s}"
    )
    print(header)
    for v in VARIANTS:
        if args.only and v.name not in args.only:
            continue
        res = run_variant(v, kick, motion, args.trials, args.seed)
        s = res["summary"]
        print(
            f"{v.name:28s} {s['distance_m'][0]:6.2f} ± {s['distance_m'][1]:4.2f} {s['lateral_m'][0]:+6.2f} "
            f"{s['launch_m_s'][0]:5.2f} ± {s['launch_m_s'][1]:4.2f} {s['launch_elev_deg'][0]:6.1f} "
            f"{s['foot_m_s'][0]:9.2f} {s['ratio_ball_foot']:9.2f} {s['first_landing_m'][0]:10.2f} "
            f"{s['spin_y_rad_s'][0]:7.1f} {100 * s['fall_rate']:4.0f}%",
            flush=True,
        )
        out.append(res)
    if args.json:
        write_atomic(args.json, json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
