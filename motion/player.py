"""KeyframePlayer: a KeyframeMotion played the way its team's runtime plays it, as a Policy.

Each cycle the player turns the frame targets into one velocity command per joint
(keyframe-formats.md §1.3, §2.2, §4), clipped to the server's speed limit:

* ``pcontrol`` (UT Austin Villa): v[rad/s] = scale·(0.15·e + 0.01·(e − e_prev)), e = target −
  measured in degrees. A frame's targets and scales apply from its first cycle; a frame lasts
  max(1, ceil(d/0.02 − 0.005)) cycles (UT leaves a state at the first cycle where elapsed ≥ d −
  1e-4); scales stay until a later frame changes them.
* ``reach`` (FC Portugal): v = (target − q_pred) / (remaining cycles · 0.02), where q_pred = q +
  v_prev·0.02 is where the joint will be once the command already in flight has acted (FCP's
  predicted lag), so the target is reached at the frame's end; same frame length as UT.
* ``linear`` (RoboNewbie): a frame lasts int(ms/20) cycles; with c cycles left the command is
  (target − q_pred) / ((c − 1)·0.02), and 0 in the frame's last cycle.

The laws themselves live in ``motion/command.py`` (the cloned policy uses the same ones). After
the last frame the player holds the last targets with the P-controller (scale 1: UT resets the
scales when a skill ends) and reports ``done``. ``execute_kinematic`` runs the
player without physics: q += motor velocity · 0.02 with the world's one-cycle lag, clamp and
stop rule, the joint ranges as hard stops.
"""

from __future__ import annotations

import math

import numpy as np

from .command import UTHold, reach_velocity
from .joints import CYCLE_S, RobotId, limits_rad, max_speed_rad_s
from .keyframe import Execution, KeyframeMotion
from .policy import Action, Observation, Policy
from .trajectory import Trajectory
from .world.actuation import Actuation


def frame_cycles(duration_s: float, execution: Execution) -> int:
    """Number of 20 ms cycles a frame of ``duration_s`` lasts under ``execution``."""
    if execution is Execution.LINEAR:
        return max(1, int(duration_s / CYCLE_S + 1e-9))
    return max(1, math.ceil(duration_s / CYCLE_S - 0.005))


class KeyframePlayer:
    """Policy that plays one KeyframeMotion (see the module docstring)."""

    def __init__(self, motion: KeyframeMotion) -> None:
        self.motion = motion
        self.robot_type = motion.robot_type
        self.joint_names = motion.joint_names
        self.execution = motion.execution
        self._lower, self._upper = limits_rad(self.robot_type)
        self._max_speed = max_speed_rad_s(self.robot_type)
        index = {n: i for i, n in enumerate(self.joint_names)}
        scales, rows = np.ones(len(self.joint_names)), []
        for frame in motion.frames:
            for name, value in frame.scales.items():
                scales[index[name]] = value
            rows.append(scales.copy())
        self._scale_table = np.array(rows)
        self._cycles = np.array([frame_cycles(f.duration_s, self.execution) for f in motion.frames])
        self._starts = np.concatenate([[0], np.cumsum(self._cycles)])
        self.total_cycles = int(self._starts[-1])
        self._targets: np.ndarray | None = None
        self._n = 0
        self._hold = UTHold()
        self._v_prev = np.zeros(len(self.joint_names))

    def reset(self, obs: Observation) -> None:
        """Start the motion from the pose in ``obs`` (unset joints keep their angle there)."""
        table = self.motion.target_table_rad(np.asarray(obs.q_rad, dtype=float))
        self._targets = np.clip(table, self._lower, self._upper)
        self._n = 0
        self._hold.reset()
        self._v_prev = np.zeros(len(self.joint_names))

    def act(self, obs: Observation) -> Action:
        if self._targets is None:
            self.reset(obs)
        assert self._targets is not None  # set by reset
        q = np.asarray(obs.q_rad, dtype=float)
        n = self._n
        if n >= self.total_cycles:
            target = self._targets[-1]
            v = self._hold.velocity(target, q)
            done = True
        else:
            f = int(np.searchsorted(self._starts, n, side="right") - 1)
            target = self._targets[f]
            left = int(self._starts[f + 1] - n)  # cycles left in the frame, this one included
            if self.execution is Execution.PCONTROL:
                v = self._hold.velocity(target, q, self._scale_table[f])
            else:
                if self.execution is Execution.REACH:
                    v = reach_velocity(target, q, self._v_prev, left)
                else:  # linear: the frame's last cycle commands 0
                    v = reach_velocity(target, q, self._v_prev, left - 1) if left > 1 else np.zeros_like(q)
                self._hold.track(target, q)
            done = False
        v = np.clip(v, -self._max_speed, self._max_speed)
        self._v_prev = v
        self._n += 1
        return Action(joint_velocity_rad_s=v, q_target_rad=target.copy(), done=done)


def _kinematic_obs(step: int, q: np.ndarray, qd: np.ndarray) -> Observation:
    zeros = np.zeros(3)
    return Observation(
        time_s=step * CYCLE_S,
        step=step,
        q_rad=q.copy(),
        qd_rad_s=qd.copy(),
        torso_pos_world=zeros,
        torso_quat_wxyz=np.array([1.0, 0.0, 0.0, 0.0]),
        torso_angvel_local_rad_s=zeros,
        ball_pos_world=zeros,
        ball_vel_world=zeros,
    )


def execute_kinematic(
    motion: KeyframeMotion,
    start_q_rad: np.ndarray,
    *,
    hold_s: float = 0.0,
    stop_rule: str = "server",
) -> Trajectory:
    """The player's commands integrated without physics: q += motor velocity · 0.02, with the
    one-cycle lag, the speed clamp and the stop rule of the kick world; joint ranges are hard
    stops. Samples at every cycle start from 0 to the motion's end plus ``hold_s``."""
    player = KeyframePlayer(motion)
    n_cycles = player.total_cycles + round(hold_s / CYCLE_S)
    q, targets = _integrate(player, motion.robot_type, start_q_rad, n_cycles, stop_rule, until_done=False)
    return Trajectory(
        time_s=np.arange(len(q)) * CYCLE_S,
        q_rad=q,
        joint_names=motion.joint_names,
        robot_type=motion.robot_type,
        q_target_rad=targets,
        interpolation=f"executed:{motion.execution.value}",
        source=motion.source or motion.name,
    )


def execute_policy_kinematic(
    policy: Policy, start_q_rad: np.ndarray, *, max_s: float = 12.0, stop_rule: str = "server"
) -> tuple[np.ndarray, np.ndarray]:
    """(q_rad, q_target_rad) of any Policy played as ``execute_kinematic`` plays a motion, from
    ``start_q_rad`` until the policy says done (or ``max_s``), one row per cycle start."""
    return _integrate(policy, policy.robot_type, start_q_rad, round(max_s / CYCLE_S), stop_rule, until_done=True)


def _integrate(
    policy: Policy, robot_type: RobotId, start_q_rad: np.ndarray, n_cycles: int, stop_rule: str, *, until_done: bool
) -> tuple[np.ndarray, np.ndarray]:
    actuation = Actuation(robot_type, stop_rule)
    lower, upper = limits_rad(robot_type)
    q = np.clip(np.asarray(start_q_rad, dtype=float), lower, upper)
    qd = np.zeros_like(q)
    qs, targets = [q.copy()], []
    obs = _kinematic_obs(0, q, qd)
    policy.reset(obs)
    for step in range(n_cycles):
        action = policy.act(obs)
        targets.append(action.q_target_rad)
        if until_done and action.done:
            return np.array(qs), np.array(targets)
        qd = actuation.advance(action.joint_velocity_rad_s, q).copy()
        q = np.clip(q + qd * CYCLE_S, lower, upper)
        qs.append(q.copy())
        obs = _kinematic_obs(step + 1, q, qd)
    targets.append(policy.act(obs).q_target_rad)
    return np.array(qs), np.array(targets)
