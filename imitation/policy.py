"""The cloned kick as a ``Policy``: the net's joint path, commanded as angular velocities.

The server applies a command one cycle after the percept it answers, for one cycle. So at time t
the policy aims at the pose of t + 2 cycles and, like the keyframe player's ``reach`` runtime
for a one-cycle frame, commands the velocity that gets there from where the joint will be once
the command already in flight has acted:

    v(t) = (q_net(t + 2·dt) − (q_measured + v(t − dt)·dt)) / dt,   clamped to the speed limit.

With ideal servos this reproduces the cloned path exactly; in the world, a clone of the
world-command path (targets.py) sends the keyframe player's own commands; and a clone exported
as 20 ms ``reach`` keyframes (keyframe_export.py) plays identically to the network. Both laws
(reach, and UT's P-controller for the hold) are the keyframe player's own, from
``k2p.motion.command``. The motion ends when the net's flag for the next cycle exceeds 0.5 (or
that cycle lies beyond the trained time range); from then on the policy holds its last target
with UT's P-controller, exactly as the keyframe player does after a motion's last frame.

The net is evaluated by a small callable (rows of inputs -> rows of outputs), so one class
serves a torch checkpoint and an ONNX file alike.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from k2p.motion.command import UTHold, reach_velocity
from k2p.motion.errors import FormatError, exception_reason
from k2p.motion.joints import actuation_kind, limits_rad, max_speed_rad_s
from k2p.motion.policy import Action, Observation

from .network import CloneConfig

Evaluator = Callable[[np.ndarray], np.ndarray]


def reach_velocity_rad_s(
    target_rad: np.ndarray, q_rad: np.ndarray, previous_rad_s: np.ndarray, dt_s: float
) -> np.ndarray:
    """The ``reach`` law: the velocity that takes the joint from where it will be once the
    command in flight has acted (q + v_previous·dt) to ``target_rad`` in one cycle (unclamped)."""
    return (target_rad - (q_rad + previous_rad_s * dt_s)) / dt_s


class ClonePolicy:
    """A clone network as a kick source (``k2p.motion.policy.Policy``)."""

    def __init__(self, config: CloneConfig, evaluate: Evaluator, name: str = "clone") -> None:
        self.config = config
        self.robot_type = config.robot_type
        self.joint_names = config.joint_names
        self.name = name
        self._evaluate = evaluate
        self._max_speed = max_speed_rad_s(config.robot_type)
        self._lower, self._upper = limits_rad(config.robot_type)
        self._previous = np.zeros(config.n_joints)
        self._last_target: np.ndarray | None = None
        self._hold = UTHold()
        self._done = False
        self._pd = actuation_kind(config.robot_type) == "pd"

    def reset(self, obs: Observation) -> None:
        self._previous = np.zeros(self.config.n_joints)
        self._last_target = None
        self._hold.reset()
        self._done = False

    def _input(self, time_s: float, obs: Observation) -> np.ndarray:
        c = self.config
        if c.input == "time":
            return np.array([time_s])
        if c.input == "phase":
            return np.array([time_s / c.duration_s])
        return np.concatenate([[time_s], obs.q_rad, obs.qd_rad_s])

    def _query(self, times_s: list[float], obs: Observation) -> np.ndarray:
        rows = np.stack([self._input(t, obs) for t in times_s]).astype(np.float32)
        return np.asarray(self._evaluate(rows), dtype=float)

    def act(self, obs: Observation) -> Action:
        if self._pd:
            return self._act_pd(obs)
        c = self.config
        j, dt, t = c.n_joints, c.cycle_s, obs.time_s
        q = np.asarray(obs.q_rad, dtype=float)
        if not self._done:
            if c.input == "state":
                # The state net's output already is the pose STATE_LOOKAHEAD_CYCLES ahead.
                y = self._query([t], obs)
                ahead, flag = y[0, :j], y[0, j]
            else:
                y = self._query([t + 2 * dt, t + dt], obs)
                ahead, flag = y[0, :j], y[1, j]
            # Ended once the pose one cycle ahead is flagged: the last command aimed at it.
            self._done = bool(flag > 0.5) or t + dt > c.duration_s + 1e-9
        if self._done:
            # Hold the last target with UT's P-controller, as the keyframe player does.
            target = q.copy() if self._last_target is None else self._last_target
            v = self._hold.velocity(target, q)
        else:
            target = np.clip(ahead, self._lower, self._upper)
            v = reach_velocity(target, q, self._previous, 1, dt)
            self._last_target = target
            self._hold.track(target, q)
        v = np.clip(v, -self._max_speed, self._max_speed)
        self._previous = v
        return Action(joint_velocity_rad_s=v, q_target_rad=np.array(target), done=self._done)

    def _act_pd(self, obs: Observation) -> Action:
        """For a PD robot (the T1): q* = the net's pose at the end of this cycle, dq* = the slope
        from its pose now; after the end flag, hold the last target (dq* = 0)."""
        c = self.config
        j, dt, t = c.n_joints, c.cycle_s, obs.time_s
        if not self._done:
            if c.input == "state":
                y = self._query([t], obs)
                target, flag = y[0, :j], y[0, j]
                now = self._last_target if self._last_target is not None else np.asarray(obs.q_rad, dtype=float)
            else:
                y = self._query([t + dt, t], obs)
                target, flag, now = y[0, :j], y[0, j], y[1, :j]
            self._done = bool(flag > 0.5) or t + dt > c.duration_s + 1e-9
            if not self._done:
                target = np.clip(target, self._lower, self._upper)
                self._last_target = target
                return Action(joint_velocity_rad_s=(target - now) / dt, q_target_rad=np.array(target), done=False)
        held = np.asarray(obs.q_rad, dtype=float) if self._last_target is None else self._last_target
        return Action(joint_velocity_rad_s=np.zeros(j), q_target_rad=np.array(held), done=True)


def torch_evaluator(net) -> Evaluator:
    import torch

    net = net.eval()

    def evaluate(rows: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return net(torch.from_numpy(rows)).numpy()

    return evaluate


def onnx_evaluator(path: str | Path) -> Evaluator:
    import onnxruntime as ort

    from .onnx_export import INPUT_NAME

    options = ort.SessionOptions()
    options.intra_op_num_threads = 1
    options.inter_op_num_threads = 1
    try:
        session = ort.InferenceSession(str(path), options, providers=["CPUExecutionProvider"])
    except Exception as exc:
        raise FormatError(
            path, None, f"onnxruntime cannot load it ({exception_reason(exc)})", "an ONNX file from `k2p export`"
        ) from None

    def evaluate(rows: np.ndarray) -> np.ndarray:
        return session.run(None, {INPUT_NAME: rows})[0]

    return evaluate


def load_clone_policy(path: str | Path) -> ClonePolicy:
    """A ``.pt`` checkpoint or an exported ``.onnx`` file as a policy."""
    from .sources import clone_net

    path = Path(path)
    config, evaluate = clone_net(path)
    return ClonePolicy(config, evaluate, name=path.name)
