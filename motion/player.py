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

After the last frame the player holds the last targets with the P-controller (scale 1: UT
resets the scales when a skill ends) and reports ``done``. ``execute_kinematic`` runs the
player without physics: q += motor velocity · 0.02 with the world's one-cycle lag, clamp and
stop rule, the joint ranges as hard stops.
"""

from __future__ import annotations

import math

import numpy as np

from .joints import CYCLE_S, limits_rad, max_speed_rad_s
from .keyframe import Execution, KeyframeMotion
from .policy import Action, Observation
from .trajectory import Trajectory
from .world.actuation import Actuation

UT_P: float = 0.15
UT_D: float = 0.01
_DEG = 180.0 / math.pi


def ut_pcontrol_rad_s(
    target_rad: np.ndarray, q_rad: np.ndarray, e_prev_deg: np.ndarray | None, scale: np.ndarray | float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """UT Austin Villa's P-control law: v = scale·(0.15·e + 0.01·(e − e_prev)), e = target −
    measured in degrees (no derivative term on the first cycle). Returns (v [rad/s], e [deg]);
    the caller clamps v to the speed limit and keeps e for the next cycle."""
    e = (target_rad - q_rad) * _DEG
    de = np.zeros_like(e) if e_prev_deg is None else e - e_prev_deg
    return scale * (UT_P * e + UT_D * de), e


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
        self._e_prev_deg: np.ndarray | None = None
        self._v_prev = np.zeros(len(self.joint_names))

    def reset(self, obs: Observation) -> None:
        """Start the motion from the pose in ``obs`` (unset joints keep their angle there)."""
        table = self.motion.target_table_rad(np.asarray(obs.q_rad, dtype=float))
        self._targets = np.clip(table, self._lower, self._upper)
        self._n = 0
        self._e_prev_deg = None
        self._v_prev = np.zeros(len(self.joint_names))

    def act(self, obs: Observation) -> Action:
        if self._targets is None:
            self.reset(obs)
        q = np.asarray(obs.q_rad, dtype=float)
        n = self._n
        if n >= self.total_cycles:
            target = self._targets[-1]
            v = self._pcontrol(target, q, np.ones_like(q))
            done = True
        else:
            f = int(np.searchsorted(self._starts, n, side="right") - 1)
            target = self._targets[f]
            left = int(self._starts[f + 1] - n)  # cycles left in the frame, this one included
            if self.execution is Execution.PCONTROL:
                v = self._pcontrol(target, q, self._scale_table[f])
            else:
                q_pred = q + self._v_prev * CYCLE_S
                if self.execution is Execution.REACH:
                    v = (target - q_pred) / (left * CYCLE_S)
                else:
                    v = (target - q_pred) / ((left - 1) * CYCLE_S) if left > 1 else np.zeros_like(q)
                self._e_prev_deg = (target - q) * _DEG
            done = False
        v = np.clip(v, -self._max_speed, self._max_speed)
        self._v_prev = v
        self._n += 1
        return Action(joint_velocity_rad_s=v, q_target_rad=target.copy(), done=done)

    def _pcontrol(self, target: np.ndarray, q: np.ndarray, scale: np.ndarray) -> np.ndarray:
        v, self._e_prev_deg = ut_pcontrol_rad_s(target, q, self._e_prev_deg, scale)
        return v


def _kinematic_obs(step: int, q: np.ndarray, qd: np.ndarray) -> Observation:
    zeros = np.zeros(3)
    return Observation(
        time_s=step * CYCLE_S, step=step, q_rad=q.copy(), qd_rad_s=qd.copy(),
        torso_pos_world=zeros, torso_quat_wxyz=np.array([1.0, 0.0, 0.0, 0.0]),
        torso_angvel_local_rad_s=zeros, ball_pos_world=zeros, ball_vel_world=zeros,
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
    actuation = Actuation(motion.robot_type, stop_rule)
    lower, upper = limits_rad(motion.robot_type)
    q = np.clip(np.asarray(start_q_rad, dtype=float), lower, upper)
    qd = np.zeros_like(q)
    n_cycles = player.total_cycles + round(hold_s / CYCLE_S)
    qs, targets = [q.copy()], []
    obs = _kinematic_obs(0, q, qd)
    player.reset(obs)
    for step in range(n_cycles):
        action = player.act(obs)
        targets.append(action.q_target_rad)
        qd = actuation.advance(action.joint_velocity_rad_s, q).copy()
        q = np.clip(q + qd * CYCLE_S, lower, upper)
        qs.append(q.copy())
        obs = _kinematic_obs(step + 1, q, qd)
    targets.append(player.act(obs).q_target_rad)
    return Trajectory(
        time_s=np.arange(n_cycles + 1) * CYCLE_S,
        q_rad=np.array(qs),
        joint_names=motion.joint_names,
        robot_type=motion.robot_type,
        q_target_rad=np.array(targets),
        interpolation=f"executed:{motion.execution.value}",
        source=motion.source or motion.name,
    )
