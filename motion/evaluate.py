"""THE evaluation protocol (DESIGN.md): one function, used by every command.

Per source, once (``prepare``): the kicking foot (``Protocol.foot``; ``auto``: found from the
motion, ``kick_foot.kicking_foot`` on the source played kinematically from the start pose) and
the start pose (``Protocol.start``: the standing pose, or the source's own first target pose).
Per trial i (seeded by (seed, i), so results do not depend on order or workers): the ball is
offset uniformly by ± ``ball_offset_range_m`` in x and y from its nominal spot in front of the
kicking foot (mirrored for the left foot), the robot starts settled in the start pose, the kick
source runs, and the world keeps running until the ball has stopped (speed < 0.01 m/s) at least
``fall_check_s`` after the source said ``done``, or the time cap. After ``done`` the source
keeps being asked (it holds its last pose: ``Protocol.after = "hold"``), or the robot goes back
to the standing pose under UT's P-controller (``"stand"``, as a team agent hands over to its
walk).

Measured: distance = ball travel along +x, lateral = along +y (left), height = highest ball
bottom above the ground, launch speed = peak ball speed, counted = launch speed > 0.5 m/s, fell
= at ``fall_check_s`` after ``done`` the torso's z axis is tilted more than 45° from vertical
or the torso centre is below 0.2 m (0.37 m standing); a source that never says done is checked
at the time cap. Once the ball rolls freely away from the robot after the fall check, its roll
is finished with the rolling decay (``Protocol.extrapolate_roll``; within 0.5 mm of simulating it).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from .errors import ConfigError
from .joints import CYCLE_S
from .kick_foot import FootEstimate, check_foot, kicking_foot
from .policy import Action, Observation, Policy
from .report import KickReport, TrialResult
from .simulator import KickSimulator, WorldFactory, WorldSettings, trial_ball_offset
from .world.ball import BALL_RADIUS_M, roll_out
from .world.config import WorldConfig
from .world.kick_world import KickWorld
from .world.stand import hold_velocity_rad_s, standing_pose_rad

STARTS: tuple[str, ...] = ("stand", "first-frame")
"""``stand``: the standing pose (world.stand); ``first-frame``: the source's first target pose."""
AFTERS: tuple[str, ...] = ("hold", "stand")
"""After the source says done: ``hold`` keeps asking it (it holds its last pose); ``stand``
drives the joints back to the standing pose with UT's P-controller."""


@dataclass(frozen=True)
class Protocol:
    """The fixed numbers of the protocol."""

    max_time_s: float = 12.0
    stop_speed_m_s: float = 0.01
    counted_speed_m_s: float = 0.5
    fall_check_s: float = 1.0
    fall_tilt_deg: float = 45.0
    fall_torso_height_m: float = 0.2
    extrapolate_roll: bool = True
    """Once the fall check is done and the ball rolls freely away from the robot (on the field,
    not slipping, 1 m or more from the torso and moving away), finish its roll with the drag
    decay instead of simulating it (UT t0, 4 trials: rest points within 0.5 mm of the simulated ones,
    trials up to 1.9x faster)."""
    free_roll_distance_m: float = 1.0
    foot: str = "auto"
    """The kicking foot the ball is placed in front of: ``left``, ``right`` or ``auto`` (found
    from the motion, kick_foot.py)."""
    start: str = "stand"
    """The start pose (``STARTS``)."""
    after: str = "hold"
    """What the robot does once the source says done (``AFTERS``)."""

    def __post_init__(self) -> None:
        check_foot(self.foot)
        if self.start not in STARTS:
            raise ConfigError(f"protocol start {self.start!r}; valid: {', '.join(STARTS)}")
        if self.after not in AFTERS:
            raise ConfigError(f"protocol after {self.after!r}; valid: {', '.join(AFTERS)}")
        positive = (
            "max_time_s",
            "stop_speed_m_s",
            "counted_speed_m_s",
            "fall_tilt_deg",
            "fall_torso_height_m",
            "free_roll_distance_m",
        )
        for name in positive:
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"protocol {name} must be a positive number, got {value!r}")
        if not (math.isfinite(self.fall_check_s) and self.fall_check_s >= 0):
            raise ConfigError(f"protocol fall_check_s must be >= 0, got {self.fall_check_s!r}")


@dataclass(frozen=True)
class TrialSetup:
    """What the protocol decides once per source (``prepare``): the kicking foot, the start
    pose (None: the standing pose) and, for ``auto``, the evidence for the foot."""

    foot: str = "right"
    start_pose_rad: np.ndarray | None = None
    foot_estimate: FootEstimate | None = None
    after: str = "hold"


def prepare(make_policy: Callable[[], Policy], protocol: Protocol = Protocol()) -> TrialSetup:
    """Resolve ``protocol.foot`` and ``protocol.start`` for one source (see the module docstring)."""
    from .player import execute_policy_kinematic

    if protocol.foot != "auto" and protocol.start == "stand":
        return TrialSetup(protocol.foot, None, None, protocol.after)
    policy = make_policy()
    stand = standing_pose_rad(policy.robot_type)
    start = None
    if protocol.start == "first-frame":
        _, targets = execute_policy_kinematic(policy, stand, max_s=CYCLE_S)
        start = np.asarray(targets[0], dtype=float)
    if protocol.foot != "auto":
        return TrialSetup(protocol.foot, start, None, protocol.after)
    q, _ = execute_policy_kinematic(policy, stand if start is None else start, max_s=protocol.max_time_s)
    estimate = kicking_foot(policy.robot_type, q)
    return TrialSetup(estimate.foot, start, estimate, protocol.after)


class _BackToStand:
    """A policy that, once the wrapped one says done, drives the joints to the standing pose
    with UT's P-controller (``Protocol.after = "stand"``)."""

    def __init__(self, policy: Policy) -> None:
        self.policy = policy
        self.robot_type = policy.robot_type
        self.joint_names = policy.joint_names
        self._stand = standing_pose_rad(policy.robot_type)
        self._done = False

    def reset(self, obs: Observation) -> None:
        self._done = False
        self.policy.reset(obs)

    def act(self, obs: Observation) -> Action:
        if not self._done:
            action = self.policy.act(obs)
            if not action.done:
                return action
            self._done = True
        v = hold_velocity_rad_s(self._stand, np.asarray(obs.q_rad, dtype=float))
        return Action(joint_velocity_rad_s=v, q_target_rad=self._stand.copy(), done=True)


def trial_policy(policy: Policy, setup: TrialSetup) -> Policy:
    """The policy as the protocol runs it (after ``done``: see ``Protocol.after``)."""
    if setup.after == "stand" and not isinstance(policy, _BackToStand):
        return _BackToStand(policy)
    return policy


def fell(world: KickSimulator, protocol: Protocol) -> bool:
    tilt = math.degrees(world.torso_tilt_rad())
    return bool(tilt > protocol.fall_tilt_deg or world.torso_height_m() < protocol.fall_torso_height_m)


def ball_radius_m(world: KickSimulator) -> float:
    """The simulator's ball radius (``ball_radius_m`` where it has one: the T1's 0.11 m ball),
    else the Nao ball's."""
    return float(getattr(world, "ball_radius_m", BALL_RADIUS_M))


def _rolls_freely(world: KickSimulator, obs: Observation, protocol: Protocol) -> bool:
    """The ball is on the field, rolls without slipping, and is moving away from the robot at
    least ``free_roll_distance_m`` from the torso: nothing but the drag law acts on it any more.
    Only for the Nao's ball (``roll_out`` is its drag law)."""
    p, v = obs.ball_pos_world, obs.ball_vel_world
    if ball_radius_m(world) != BALL_RADIUS_M:
        return False
    if p[2] - BALL_RADIUS_M > 0.002 or abs(v[2]) > 0.02:
        return False
    away = p[:2] - obs.torso_pos_world[:2]
    if float(away @ away) < protocol.free_roll_distance_m**2 or float(away @ v[:2]) <= 0:
        return False
    w = world.ball_angvel_world()
    if w is None:
        return False
    slip = np.hypot(v[0] - BALL_RADIUS_M * w[1], v[1] + BALL_RADIUS_M * w[0])
    return bool(slip < 0.02 * max(1.0, float(np.hypot(v[0], v[1]))))


def run_trial(
    world: KickSimulator,
    policy: Policy,
    ball_offset_m: tuple[float, float],
    protocol: Protocol = Protocol(),
    setup: TrialSetup | None = None,
    on_cycle: Callable[[Observation, Action], None] | None = None,
) -> TrialResult:
    """One kick under the protocol (see the module docstring) in any simulator; ``setup`` from
    ``prepare`` (computed here for ``policy`` when not given). ``on_cycle(obs, action)`` is
    called every cycle before the action is applied (to record)."""
    setup = setup or prepare(lambda: policy, protocol)
    policy = trial_policy(policy, setup)
    obs = world.reset(ball_offset_m=ball_offset_m, foot=setup.foot, start_pose_rad=setup.start_pose_rad)
    policy.reset(obs)
    start = world.ball_start_world.copy()
    radius = ball_radius_m(world)
    check_cycles = round(protocol.fall_check_s / CYCLE_S)
    height_max = 0.0
    launch = 0.0
    done_at: int | None = None
    fell_flag: bool | None = None
    end: np.ndarray | None = None
    for n in range(round(protocol.max_time_s / CYCLE_S)):
        action = policy.act(obs)
        if action.done and done_at is None:
            done_at = n
        if on_cycle is not None:
            on_cycle(obs, action)
        obs = world.step(action)
        speed = float(np.linalg.norm(obs.ball_vel_world))
        launch = max(launch, speed)
        height_max = max(height_max, float(obs.ball_pos_world[2]) - radius)
        if done_at is None or n + 1 - done_at < check_cycles:
            continue
        if fell_flag is None:
            fell_flag = fell(world, protocol)
        if speed < protocol.stop_speed_m_s:
            break
        if protocol.extrapolate_roll and _rolls_freely(world, obs, protocol):
            left_s = protocol.max_time_s - (n + 1) * CYCLE_S
            v_xy = obs.ball_vel_world[:2]
            distance, _ = roll_out(speed, left_s, protocol.stop_speed_m_s)
            end = obs.ball_pos_world[:2] + distance * v_xy / float(np.linalg.norm(v_xy))
            break
    if fell_flag is None:
        fell_flag = fell(world, protocol)
    if end is None:
        end = obs.ball_pos_world[:2]
    return TrialResult(
        distance_m=float(end[0] - start[0]),
        lateral_m=float(end[1] - start[1]),
        height_max_m=max(0.0, height_max),
        launch_speed_m_s=launch,
        counted=launch > protocol.counted_speed_m_s,
        fell=fell_flag,
        ball_offset_m=(float(ball_offset_m[0]), float(ball_offset_m[1])),
    )


def evaluate(
    make_policy: Callable[[], Policy],
    world_config: WorldSettings | None = None,
    *,
    trials: int = 100,
    seed: int = 0,
    progress: Callable[[int], None] | None = None,
    workers: int = 1,
    source: str = "",
    protocol: Protocol = Protocol(),
    make_world: WorldFactory = KickWorld,
    setup: TrialSetup | None = None,
) -> KickReport:
    """Run the protocol: ``trials`` kicks of fresh ``make_policy()`` policies (one per worker
    thread, reset every trial) in simulators made by ``make_world(world_config)`` (one per
    worker, closed at the end; the MuJoCo kick world by default). ``progress(1)`` is called
    after each trial. In the kick world the numbers depend only on (source, world_config,
    protocol, trials, seed), not on ``workers``. ``setup``: what ``prepare(make_policy,
    protocol)`` gives (computed here when not given)."""
    config: WorldSettings = world_config or WorldConfig()
    if trials < 1:
        raise ConfigError(f"trials must be >= 1, got {trials}")
    if workers < 1:
        raise ConfigError(f"workers must be >= 1, got {workers}")
    offsets = [trial_ball_offset(seed, i, config.ball_offset_range_m) for i in range(trials)]
    setup = setup or prepare(make_policy, protocol)
    results: list[TrialResult | None] = [None] * trials
    lock = threading.Lock()
    stop = threading.Event()  # set when any worker fails or the run is interrupted

    def work(indices: list[int]) -> None:
        policy = make_policy()
        if policy.robot_type != config.robot_type:
            raise ConfigError(
                f"the kick source is for robot {policy.robot_type!r}, the world is for {config.robot_type!r}"
            )
        world = make_world(config)
        try:
            for i in indices:
                if stop.is_set():
                    return
                results[i] = run_trial(world, policy, offsets[i], protocol, setup)
                if progress is not None:
                    with lock:
                        progress(1)
        finally:
            world.close()

    workers = min(workers, trials)
    chunks = [list(range(w, trials, workers)) for w in range(workers)]
    if workers == 1:
        work(chunks[0])
    else:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            futures = [pool.submit(work, c) for c in chunks]
            try:
                for future in futures:
                    future.result()
            except BaseException:  # the other workers stop after their current trial (and close their worlds)
                stop.set()
                raise
    return KickReport.from_results(
        source, config.robot_type, seed, [r for r in results if r is not None], foot=setup.foot
    )
