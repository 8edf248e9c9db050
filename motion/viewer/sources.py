"""What the viewer shows per source: a Rollout, and optionally a way to evaluate it.

The viewer never sees a policy: a source is a name, a recorded ``Rollout`` and, when the
source can act again, an ``evaluate(trials, progress)`` callable that runs the evaluation
protocol. ``simulate_source`` makes both from any ``make_policy`` (keyframe player, clone,
fine-tuned network, or any later ``Policy`` kind); ``rollout_source`` loads a recorded ``.npz``.
The shown episode is trial 0 of the protocol under the seed (the ball offset of
``trial_ball_offset(seed, 0)``), run once by the protocol itself (``evaluate.run_trial``, with
its own end rule) and recorded, then followed until the ball rests (the protocol may finish a
free roll by the drag law). The numbers shown beside it are that run's, so they are the numbers
``k2p eval`` counts whatever the protocol's measuring rules become.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..episode import RecordedWorld, Recorder
from ..errors import ConfigError
from ..evaluate import Protocol, TrialSetup, evaluate, prepare, run_trial, trial_ball_offset, trial_policy
from ..joints import nao_type
from ..policy import Policy
from ..report import KickReport, TrialResult
from ..rollout import Rollout
from ..simulator import WorldSettings
from ..world.config import WorldConfig
from .robots import robot_scene

Evaluator = Callable[[int, Callable[[int], None]], KickReport]
"""``evaluate(trials, progress)``: the protocol over ``trials`` kicks, ``progress(1)`` per kick."""


@dataclass(frozen=True)
class ViewerSource:
    """One lane of the viewer."""

    name: str
    rollout: Rollout
    evaluate: Evaluator | None = field(default=None, compare=False)
    """None for recorded rollouts: nothing can act again."""
    trial: TrialResult | None = None
    """The protocol's numbers for the shown kick (None for recorded rollouts: measured on the
    recording instead, see ``EpisodeStats``)."""

    def __post_init__(self) -> None:
        if self.rollout.steps < 1:
            raise ConfigError(f"source {self.name!r}: the rollout has no steps")


@dataclass(frozen=True)
class EpisodeStats:
    """The protocol's per-kick numbers measured on a recording: distance and lateral from the
    first to the last ball position, the highest ball bottom, the peak ball speed."""

    distance_m: float
    lateral_m: float
    height_max_m: float
    launch_speed_m_s: float
    counted: bool

    @classmethod
    def of(cls, rollout: Rollout, counted_speed_m_s: float = Protocol().counted_speed_m_s) -> EpisodeStats:
        ball = np.asarray(rollout.ball_pos_world, dtype=float)
        start, end = ball[0], ball[-1]
        speed = np.linalg.norm(np.asarray(rollout.ball_vel_world, dtype=float), axis=1)
        launch = float(speed.max()) if speed.size else 0.0
        return cls(
            distance_m=float(end[0] - start[0]),
            lateral_m=float(end[1] - start[1]),
            height_max_m=max(0.0, float(ball[:, 2].max() - robot_scene(rollout.robot_type).ball_radius_m)),
            launch_speed_m_s=launch,
            counted=launch > counted_speed_m_s,
        )

    @classmethod
    def of_trial(cls, trial: TrialResult) -> EpisodeStats:
        return cls(trial.distance_m, trial.lateral_m, trial.height_max_m, trial.launch_speed_m_s, trial.counted)


def simulate_source(
    name: str,
    make_policy: Callable[[], Policy],
    world_config: WorldSettings | None = None,
    *,
    seed: int = 0,
    protocol: Protocol | None = None,
    setup: TrialSetup | None = None,
) -> ViewerSource:
    """Run trial 0 of the protocol (default: ``Protocol()``) under ``seed`` with a fresh policy and
    record it (``setup``: ``evaluate.prepare``'s, computed here when not given), in the world of
    ``world_config``'s robot (default: the Nao's ``WorldConfig()``; the T1's ``T1WorldConfig``)."""
    protocol = protocol or Protocol()
    config = world_config or WorldConfig()
    setup = setup or prepare(make_policy, protocol)
    make_world = robot_scene(config.robot_type).make_world
    world = make_world(config)
    policy = trial_policy(make_policy(), setup)
    offset = trial_ball_offset(seed, 0, config.ball_offset_range_m)
    recorder = Recorder()
    trial = run_trial(
        world, policy, offset, protocol, setup, on_cycle=lambda obs, action: recorder.add(world, obs, action)
    )
    _follow_ball_to_rest(world, policy, recorder, protocol)
    rollout = recorder.rollout(world, name, seed, {"ball_offset_m": list(world.ball_offset_m)})

    def run_protocol(trials: int, progress: Callable[[int], None]) -> KickReport:
        return evaluate(
            make_policy,
            config,
            trials=trials,
            seed=seed,
            progress=progress,
            source=name,
            protocol=protocol,
            setup=setup,
            make_world=make_world,
        )

    return ViewerSource(name=name, rollout=rollout, evaluate=run_protocol, trial=trial)


def _follow_ball_to_rest(world: RecordedWorld, policy: Policy, recorder: Recorder, protocol: Protocol) -> None:
    """Keep recording after the protocol's end until the ball rests (the protocol may finish a
    free roll by the drag law instead of simulating it) or the protocol's time cap."""
    obs = world.observe()
    while obs.time_s < protocol.max_time_s:
        action = policy.act(obs)
        recorder.add(world, obs, action)
        if math.sqrt(float(obs.ball_vel_world @ obs.ball_vel_world)) < protocol.stop_speed_m_s:
            break
        obs = world.step(action)


def rollout_source(path: str | Path) -> ViewerSource:
    """A recorded rollout (``.npz`` written by ``Rollout.save``); shown, never re-run."""
    rollout = Rollout.load(path)
    return ViewerSource(name=Path(path).name.removesuffix(".npz"), rollout=rollout)


def world_config_for(rollout: Rollout, base: WorldConfig | None = None) -> WorldConfig:
    """The kick-world configuration the viewer draws ``rollout`` with (field lines on)."""
    robot = nao_type(rollout.robot_type, "the Nao's kick world")
    base = base or WorldConfig(robot_type=robot)
    return replace(base, robot_type=robot, field_lines=True)


def log_sources(path: str | Path, team: str | None = None, unum: int | None = None) -> list[ViewerSource]:
    """One recorded source per robot of a SimSpark monitor log (``team``: name, left or right)."""
    from ..logs import ImportOptions, import_log
    from ..logs.replay import log_rollout

    side = team if team in ("left", "right") else None
    content = import_log(path, ImportOptions(side=side, team=None if side else team, unum=unum))
    if not content.robots:
        raise ConfigError(f"{path}: no robot in the log matches (team {team!r}, unum {unum!r})")
    return [
        ViewerSource(name=f"{Path(path).name} {r.side} #{r.unum}", rollout=log_rollout(content, r))
        for r in content.robots
    ]
