"""The policy's observation vector, built from a ``k2p.motion.policy.Observation``.

Element 0 is always the time the action aims at, so the clone inside a hybrid actor reads it
unchanged: for a Nao t + 2 cycles [s] (the clone's input under its reach law: a command sent
after the percept of cycle n acts in cycle n + 1 and the pose is reached at its end), for a PD
robot (the T1) t + 1 cycle (the PD target is the clone's pose at the end of this cycle).

* ``phase`` (as published): that time alone, 1 value;
* ``ball``: that time and where the ball lay when the kick began: its position relative to the
  torso in the torso frame at the episode's first percept, 4 values. The phase plus the one thing
  a kick must adapt to, held for the kick: no feedback of the joint state, and nothing that
  changes once the ball is struck;
* ``state``: that time, the joint angles (J) and velocities (J), gravity in the torso frame (3),
  the torso's angular velocity (gyro, 3), and the ball's position and velocity relative to the
  torso in the torso frame (3 + 3), which is what the agent perceives (vision sees the ball
  from the body). 2J + 13 values.

Only what ``Observation`` carries enters, so the env and the evaluated policy build the same
vector from the same percept.
"""

from __future__ import annotations

import numpy as np

from k2p.motion.joints import CYCLE_S, actuation_kind
from k2p.motion.policy import Observation

AIM_CYCLES: dict[str, int] = {"velocity": 2, "pd": 1}
"""Cycles from the percept to the pose the action aims at, per actuation kind."""


def obs_size(kind: str, n_joints: int) -> int:
    return {"phase": 1, "ball": 4}.get(kind, 2 * n_joints + 13)


def aim_cycles(robot_type) -> int:
    return AIM_CYCLES[actuation_kind(robot_type)]


def aim_time_s(time_s: float, cycles: int = AIM_CYCLES["velocity"]) -> float:
    return time_s + cycles * CYCLE_S


def torso_rotation(quat_wxyz: np.ndarray) -> np.ndarray:
    """World-from-torso rotation matrix of a unit quaternion (wxyz)."""
    w, x, y, z = np.asarray(quat_wxyz, dtype=float) / np.linalg.norm(quat_wxyz)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def ball_in_torso(obs: Observation, r_wt: np.ndarray | None = None) -> np.ndarray:
    """The ball's position relative to the torso in the torso frame [m] (``r_wt``: the torso's
    world-from-torso rotation, if already computed)."""
    r_wt = torso_rotation(obs.torso_quat_wxyz) if r_wt is None else r_wt
    return r_wt.T @ (np.asarray(obs.ball_pos_world) - np.asarray(obs.torso_pos_world))


def observation_vector(
    kind: str, obs: Observation, aim: int = AIM_CYCLES["velocity"], start_ball: np.ndarray | None = None
) -> np.ndarray:
    """The float32 vector of ``kind`` for one percept, aiming ``aim`` cycles ahead; ``ball`` takes
    ``start_ball``, the ball in the torso frame at the episode's first percept (default: this
    percept's). See the module docstring."""
    t = np.array([aim_time_s(obs.time_s, aim)])
    if kind == "phase":
        return t.astype(np.float32)
    if kind == "ball":
        return np.concatenate([t, ball_in_torso(obs) if start_ball is None else start_ball]).astype(np.float32)
    r_wt = torso_rotation(obs.torso_quat_wxyz)
    ball_torso = ball_in_torso(obs, r_wt)
    gravity_torso = r_wt.T @ np.array([0.0, 0.0, -1.0])
    ball_vel_torso = r_wt.T @ np.asarray(obs.ball_vel_world)
    return np.concatenate(
        [
            t,
            obs.q_rad,
            obs.qd_rad_s,
            gravity_torso,
            obs.torso_angvel_local_rad_s,
            ball_torso,
            ball_vel_torso,
        ]
    ).astype(np.float32)


class Observer:
    """The observation vectors of one episode after another for a robot, as the env and the
    evaluated policy build them: ``reset(first percept)``, then ``vector(percept)`` each cycle
    (the ``ball`` kind keeps the first percept's ball)."""

    def __init__(self, kind: str, robot_type) -> None:
        self.kind = kind
        self.aim = aim_cycles(robot_type)
        self._start_ball: np.ndarray | None = None

    def reset(self, obs: Observation) -> np.ndarray:
        self._start_ball = ball_in_torso(obs) if self.kind == "ball" else None
        return self.vector(obs)

    def vector(self, obs: Observation) -> np.ndarray:
        return observation_vector(self.kind, obs, self.aim, self._start_ball)
