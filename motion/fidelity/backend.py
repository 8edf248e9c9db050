"""The one interface a simulator offers the paired experiments, and its MuJoCo implementation.

Each method is one primitive run from a standing start, reported per 20 ms cycle; the
experiments (experiments.py) turn the traces into figures. A SimSpark implementation offers the
same methods over the server's agent and trainer connections (simspark_backend.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np

from ..evaluate import Protocol as EvalProtocol
from ..evaluate import run_trial
from ..joints import CYCLE_S
from ..policy import Policy
from ..report import TrialResult
from ..simulator import KickSimulator
from ..world.config import WorldConfig
from ..world.kick_world import KickWorld
from ..world.stand import hold_velocity_rad_s

AIR_TORSO_HEIGHT_M: float = 5.0
"""Where the in-the-air joint responses start: the robot is put there upright, at rest, and the
probe runs while it falls (5 m: 1 s of free fall, 50 cycles, more than the probe's 30 and the
settling cycles). Free fall unloads every joint in both simulators alike; in the server, moving
the robot with the trainer every cycle instead (to hold it up) drops a joint's motion for one
cycle now and then (seen at cycles 3 and 13 of a 30-cycle probe)."""
AIR_SETTLE_CYCLES: int = 2
"""Cycles held after the robot is put in the air, before the probe starts."""


@dataclass(frozen=True)
class StandTrace:
    torso_pos_world: np.ndarray
    """(cycles, 3) torso centre."""
    tilt_rad: np.ndarray
    """(cycles,) angle of the torso's z axis from vertical."""


@dataclass(frozen=True)
class KickTrial:
    result: TrialResult
    launch_vel_world: np.ndarray
    """Ball velocity (3,) in the cycle of its peak speed [m/s]."""


class Simulator(Protocol):
    """What an experiment may ask of a simulator (robot type 0 unless a kick says otherwise)."""

    name: str

    def ball_track(self, pos_world: np.ndarray, vel_world: np.ndarray, cycles: int) -> np.ndarray:
        """Put the ball at ``pos_world`` with ``vel_world`` and no spin (as the trainer does)
        while the robot stands at the origin; the ball centre per cycle, (cycles, 3)."""
        ...

    def joint_trace(self, joint: str, command_rad_s: np.ndarray, in_air: bool) -> np.ndarray:
        """Command ``joint`` with ``command_rad_s`` (one per cycle) while every other joint holds
        the standing pose; the torso held in the air or the robot standing. The joint's angle at
        the end of each cycle, (cycles,) [rad]."""
        ...

    def stand(self, cycles: int) -> StandTrace:
        """Hold the standing pose."""
        ...

    def kick(self, make_policy, robot_type: int, ball_offset_m: tuple[float, float]) -> KickTrial:
        """One kick under the evaluation protocol."""
        ...


class _LaunchRecorder:
    """Wraps a policy: remembers the ball velocity at its peak speed (the launch)."""

    def __init__(self, policy: Policy) -> None:
        self.policy = policy
        self.robot_type = policy.robot_type
        self.joint_names = policy.joint_names
        self.peak_speed = 0.0
        self.launch_vel_world = np.zeros(3)

    def reset(self, obs) -> None:
        self.peak_speed, self.launch_vel_world = 0.0, np.zeros(3)
        self.policy.reset(obs)

    def act(self, obs):
        speed = float(np.linalg.norm(obs.ball_vel_world))
        if speed > self.peak_speed:
            self.peak_speed, self.launch_vel_world = speed, obs.ball_vel_world.copy()
        return self.policy.act(obs)


def record_launch(policy: Policy) -> _LaunchRecorder:
    return _LaunchRecorder(policy)


class MujocoSimulator:
    """The experiments in our kick world, ``config`` for every run (its robot type is replaced
    by the kick's)."""

    name = "mujoco"

    def __init__(self, config: WorldConfig | None = None) -> None:
        self.config = config or WorldConfig()
        self._worlds: dict[int, KickWorld] = {}

    def world(self, robot_type: int = 0) -> KickWorld:
        if robot_type not in self._worlds:
            config = WorldConfig(**{**self.config.__dict__, "robot_type": robot_type})
            self._worlds[robot_type] = KickWorld(config)
        return self._worlds[robot_type]

    def ball_track(self, pos_world: np.ndarray, vel_world: np.ndarray, cycles: int) -> np.ndarray:
        world = self.world()
        obs = world.reset()
        world.set_ball(pos_world, vel_world)
        out = np.empty((cycles, 3))
        for n in range(cycles):
            obs = world.step(hold_velocity_rad_s(world.stand_pose_rad, obs.q_rad))
            out[n] = obs.ball_pos_world
        return out

    def joint_trace(self, joint: str, command_rad_s: np.ndarray, in_air: bool) -> np.ndarray:
        world = self.world()
        obs = world.reset()
        if in_air:
            d = world.data
            d.qpos[2] += AIR_TORSO_HEIGHT_M - float(obs.torso_pos_world[2])
            d.qvel[:] = 0.0
            mujoco.mj_forward(world.model, d)
            obs = world.observe()
            for _ in range(AIR_SETTLE_CYCLES):
                obs = world.step(hold_velocity_rad_s(world.stand_pose_rad, obs.q_rad))
        return probe_trace(world, obs, world.joint_names.index(joint), command_rad_s, world.step)

    def stand(self, cycles: int) -> StandTrace:
        return stand_trace(self.world(), cycles)

    def kick(self, make_policy, robot_type: int, ball_offset_m: tuple[float, float]) -> KickTrial:
        return kick_trial(self.world(robot_type), make_policy, ball_offset_m)


def probe_trace(world: KickSimulator, obs, j: int, command_rad_s: np.ndarray, step) -> np.ndarray:
    """Joint ``j`` commanded with ``command_rad_s``, the others held, through ``step(command)
    -> Observation``; the joint's angle after each cycle."""
    out = np.empty(len(command_rad_s))
    for n, v in enumerate(command_rad_s):
        cmd = hold_velocity_rad_s(world.stand_pose_rad, obs.q_rad)
        cmd[j] = v
        obs = step(cmd)
        out[n] = obs.q_rad[j]
    return out


def stand_trace(world: KickSimulator, cycles: int) -> StandTrace:
    """The standing start held for ``cycles`` (either simulator)."""
    obs = world.reset()
    pos, tilt = np.empty((cycles, 3)), np.empty(cycles)
    for n in range(cycles):
        obs = world.step(hold_velocity_rad_s(world.stand_pose_rad, obs.q_rad))
        pos[n], tilt[n] = obs.torso_pos_world, world.torso_tilt_rad()
    return StandTrace(pos, tilt)


def kick_trial(world: KickSimulator, make_policy, ball_offset_m: tuple[float, float]) -> KickTrial:
    """One kick under the evaluation protocol, with its launch velocity (either simulator)."""
    policy = record_launch(make_policy())
    result = run_trial(world, policy, ball_offset_m, EvalProtocol())
    return KickTrial(result, policy.launch_vel_world)


CYCLES_PER_S: int = round(1.0 / CYCLE_S)
