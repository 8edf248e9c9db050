"""KickEnv: the kick world as a Gymnasium environment (``k2p/Kick-v0``), the world of the config's
robot (worlds.py: the Nao's kick world, or the T1's).

One episode is one kick: the ball is placed with a random offset (± the world's
``ball_offset_range_m`` in x and y, drawn from the env's seeded generator), the agent chooses
an action every cycle for the kick's ``kick_cycles`` (observation.py, commands.py), then the
robot holds its last target for ``hold_s`` inside the last step (simulated, not sampled) and the
episode ends. With RET it ends earlier, on a fall or once the ball is gone (1 m or more from the
torso and moving away); with RISD it starts from a random state of the reference kick before the
ball is touched. Rewards: rewards.py, summed with the run's weights; ``info`` carries each term's
sum (``reward_terms``) and, at the end, the predicted kick (``kick``: distance along +x and
lateral miss including the rest of the roll, fell).

The env needs no torch: the reference kick comes in as arrays (reference.py).
"""

from __future__ import annotations

import math

import gymnasium as gym
import mujoco
import numpy as np

from k2p.motion.joints import CYCLE_S, joint_names, limits_rad
from k2p.motion.policy import Action
from k2p.motion.world.ball import rolling_stop_distance_m

from . import ENV_ID, register  # noqa: F401 (re-exported: the id and its registration live in the package)
from .commands import Commander, action_size
from .config import FinetuneConfig
from .observation import Observer, obs_size
from .reference import Reference
from .rewards import TERMS, StepState
from .worlds import robot_world, world_config

FALL_TILT_RAD: float = math.radians(45.0)
FALL_TORSO_HEIGHT_M: float = 0.2
BALL_GONE_M: float = 1.0
TOUCH_M: float = 0.003
_ROLL_SPEEDS = np.linspace(0.0, 20.0, 81)
_TARGET_DIR = np.array([1.0, 0.0])
_NO_ROLL = np.zeros(2)


def joint_weights(robot_type: int) -> np.ndarray:
    """RRR's per-joint weights: legs (and the T1's waist) 1, arms 0.2, head 0.1, times 2 (so a
    0.1 rad error on every leg joint gives exp(−0.24))."""
    w = {"h": 0.1, "l": 1.0, "r": 1.0, "t": 1.0}
    names = joint_names(robot_type)
    return 2.0 * np.array([0.2 if n[1] == "a" else w[n[0]] for n in names])


class KickEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(
        self,
        config: FinetuneConfig,
        reference: Reference,
        *,
        curriculum_progress: float = 0.0,
        sim: str | None = None,
    ) -> None:
        self.config = config
        self.reference = reference
        rt = config.world.robot_type
        robot = robot_world(rt, config.sim if sim is None else sim)
        self.world = robot.make(config.world)
        self.n_joints = len(self.world.joint_names)
        self._observer = Observer(config.env_obs, rt)
        self.commander = Commander(config.action, rt, reference.kick_cycles, reference.start_rad)
        lower, upper = limits_rad(rt)
        if config.action == "angle_speed":
            lower, upper = np.concatenate([lower, np.zeros_like(lower)]), np.concatenate([upper, np.ones_like(upper)])
        self.action_space = gym.spaces.Box(lower.astype(np.float32), upper.astype(np.float32), dtype=np.float32)
        assert self.action_space.shape == (action_size(config.action, self.n_joints),)
        n = obs_size(config.env_obs, self.n_joints)
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (n,), dtype=np.float32)
        self.weights = dict(zip(config.reward.terms, config.reward.weights, strict=True))
        if config.actor == "curriculum":
            from .rewards import curriculum_weights

            self.weights.update(curriculum_weights(curriculum_progress))
        self._joint_weights = joint_weights(rt)
        self._foot = robot.right_foot(self.world)
        self._sole_z = robot.right_sole_z(self.world)
        self._roll_table = np.array([rolling_stop_distance_m(v) for v in _ROLL_SPEEDS])
        self.world.reset()
        self._stand_height_m = self.world.torso_height_m()
        self._snapshots: list | None = None
        self._hold_cycles = round(config.hold_s / CYCLE_S)
        self._step = 0

    # ---- episode ----------------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        r = self.config.world.ball_offset_range_m
        offset = tuple(float(x) for x in self.np_random.uniform(-r, r, size=2))
        if options and "ball_offset_m" in options:
            offset = tuple(options["ball_offset_m"])
        obs = self.world.reset(ball_offset_m=offset)
        self.commander.reset()
        self._step = 0
        if self.config.reward.risd:
            obs = self._reference_state_start()
        self._obs = obs
        self._ball_start = self.world.ball_start_world.copy()
        self._touched = False
        self._foot_prev = self._foot().copy()
        self._terms = dict.fromkeys(self.weights, 0.0)
        self._return = 0.0
        return self._observer.reset(obs), {}

    def _reference_state_start(self):
        """Jump to a random cycle of the reference kick before its ball contact (RISD)."""
        if self._snapshots is None:
            self._snapshots = self._record_reference()
        k = int(self.np_random.integers(0, len(self._snapshots)))
        start = self.world.ball_start_world.copy()
        data, motor, pending, commander = self._snapshots[k]
        mujoco.mj_copyData(self.world.data, self.world.model, data)
        self.world.actuation.motor_velocity_rad_s = motor.copy()
        self.world.actuation.pending_rad_s = pending.copy()
        self.world.step_count = k
        self.world.set_ball(start)
        self.commander.previous_rad_s, last, e_prev = (x.copy() if x is not None else None for x in commander)
        self.commander.last_target_rad, self.commander.hold.e_prev_deg = last, e_prev
        self._step = k
        return self.world.observe()

    def _record_reference(self) -> list:
        """States at the start of each reference cycle until the ball is first touched."""
        world, ref = self.world, self.reference
        obs = world.reset(ball_offset_m=(0.0, 0.0))
        start = world.ball_start_world.copy()
        commander = Commander(
            self.config.action if self.config.action != "angle_speed" else "reach", ref.robot_type, ref.kick_cycles
        )
        out = []
        for n in range(ref.kick_cycles):
            if np.linalg.norm(obs.ball_pos_world - start) > TOUCH_M:
                break
            snap = mujoco.MjData(world.model)
            mujoco.mj_copyData(snap, world.model, world.data)
            state = (commander.previous_rad_s.copy(), commander.last_target_rad, commander.hold.e_prev_deg)
            out.append(
                (
                    snap,
                    world.actuation.motor_velocity_rad_s.copy(),
                    world.actuation.pending_rad_s.copy(),
                    tuple(None if x is None else np.array(x) for x in state),
                )
            )
            v, _ = commander.command(n, ref.targets_rad[n], obs.q_rad)
            obs = world.step(v)
        return out[: max(1, len(out) - 5)]  # not the last few cycles before contact

    def close(self) -> None:
        """Release the world (the server of a SimSpark env; our world holds nothing to release)."""
        close = getattr(self.world, "close", None)
        if close is not None:
            close()

    def step(self, action):
        cycles = self.step_cycles(action)
        world_action = next(cycles)
        while True:
            try:
                world_action = cycles.send(self.world.step(world_action))
            except StopIteration as done:
                return done.value

    def step_cycles(self, action):
        """``step`` as a generator of the world's cycles: it yields each cycle's world action and
        is sent the percept the world returns; its return value is ``step``'s. Many envs' cycles
        can then be stepped together (``step_worlds``, vec_env.py)."""
        obs = yield self._command(np.asarray(action, dtype=float))
        self._step += 1
        kick_over = self.commander.done(self._step)
        reward, terminated = self._reward(obs, self._obs, terminal=kick_over and self._hold_cycles == 0)
        if not terminated and kick_over:
            reward_hold, obs = yield from self._hold(obs)
            reward += reward_hold
            terminated = True
        self._obs = obs
        info = {}
        if terminated:
            info = {
                "kick": self._kick_summary(),
                "reward_terms": dict(self._terms),
                "return": self._return + reward,
                "length": self._step,
            }
        self._return += reward
        return self._observer.vector(self._obs), float(reward), terminated, False, info

    def _command(self, action: np.ndarray | None) -> Action:
        v, target = self.commander.command(self._step, action, self._obs.q_rad)
        return Action(v, target)

    def _hold(self, obs):
        """The hold after the kick, from percept ``obs`` (cycles as in ``step_cycles``): returns
        (its reward, the last percept)."""
        total = 0.0
        for k in range(self._hold_cycles):
            prev = obs
            obs = yield self._command(None)
            r, end = self._reward(obs, prev, terminal=k == self._hold_cycles - 1)
            total += r
            if end:
                break
        return total, obs

    # ---- rewards ----------------------------------------------------------------------------

    def _roll_left(self, ball_vel: np.ndarray) -> np.ndarray:
        v = ball_vel[:2]
        speed = float(np.hypot(v[0], v[1]))
        if speed < 1e-6:
            return np.zeros(2)
        return float(np.interp(speed, _ROLL_SPEEDS, self._roll_table)) * v / speed

    def _reward(self, obs, prev, terminal: bool) -> tuple[float, bool]:
        w = self.world
        fell = w.torso_tilt_rad() > FALL_TILT_RAD or w.torso_height_m() < FALL_TORSO_HEIGHT_M
        away = obs.ball_pos_world[:2] - obs.torso_pos_world[:2]
        # The ball counts as gone only once the kick is over, so the recovery is still learnt.
        gone = (
            self.commander.done(self._step)
            and float(away @ away) > BALL_GONE_M**2
            and float(away @ obs.ball_vel_world[:2]) > 0
        )
        ret = self.config.reward.ret
        terminal = terminal or (ret and (fell or gone))
        moved = obs.ball_pos_world - self._ball_start
        if float(moved @ moved) > TOUCH_M**2:
            self._touched = True
        foot = self._foot().copy()
        lowest = self._sole_z() if "clearance" in self.weights else 0.0
        n = min(self._step, self.reference.kick_cycles - 1)
        state = StepState(
            ball_prev_world=prev.ball_pos_world,
            ball_world=obs.ball_pos_world,
            ball_start_world=self._ball_start,
            target_dir=_TARGET_DIR,
            q_rad=obs.q_rad,
            q_ref_rad=self.reference.targets_rad[n],
            joint_weights=self._joint_weights,
            torso_height_m=float(obs.torso_pos_world[2]),
            stand_height_m=self._stand_height_m,
            foot_prev_world=self._foot_prev,
            foot_world=foot,
            foot_lowest_m=lowest,
            ball_touched=self._touched,
            fell=fell,
            terminal=terminal,
            roll_left_m=self._roll_left(obs.ball_vel_world) if terminal else _NO_ROLL,
        )
        self._foot_prev = foot
        total = 0.0
        for name, weight in self.weights.items():
            if weight == 0.0:
                continue
            value = TERMS[name](state)
            self._terms[name] += value
            total += weight * value
        if terminal:
            self._fell = fell
            self._end = obs.ball_pos_world[:2] + state.roll_left_m - self._ball_start[:2]
        return total, terminal

    def _kick_summary(self) -> dict:
        return {
            "distance_m": float(self._end[0]),
            "lateral_m": float(self._end[1]),
            "fell": bool(self._fell),
            "ball_offset_m": list(self.world.ball_offset_m),
        }


def make_kick_env(clone: str, config: FinetuneConfig | None = None) -> KickEnv:
    """Gymnasium entry point: ``gym.make("k2p/Kick-v0", clone="clone.pt")``."""
    from k2p.imitation.checkpoint import load_checkpoint

    from .reference import clone_reference

    net = load_checkpoint(clone).net
    config = config or FinetuneConfig(world=world_config(net.config.robot_type))
    return KickEnv(config, clone_reference(net))
