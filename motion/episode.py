"""run_episode: one kick source in the kick world, cycle by cycle, recorded as a Rollout."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from .joints import CYCLE_S
from .policy import Action, Observation, Policy
from .rollout import Rollout
from .simulator import KickSimulator
from .world.kick_world import KickWorld


class RecordedWorld(KickSimulator, Protocol):
    """A MuJoCo simulator a Recorder reads (the Nao's kick world, the T1's): its full state and
    the feet's contacts with the field."""

    data: Any
    """The ``mujoco.MjData`` (``qpos`` is recorded)."""

    def foot_contacts(self) -> np.ndarray:
        """(left, right): does a sole touch the field?"""
        ...

    def observe(self) -> Observation:
        """The current percept."""
        ...


class Recorder:
    """Collects the per-cycle arrays of a Rollout."""

    def __init__(self) -> None:
        self.rows: dict[str, list] = {
            k: []
            for k in (
                "time_s",
                "qpos",
                "q_rad",
                "q_target_rad",
                "joint_velocity_cmd_rad_s",
                "torso_pos_world",
                "torso_quat_wxyz",
                "ball_pos_world",
                "ball_vel_world",
                "foot_contacts",
            )
        }

    def add(self, world: RecordedWorld, obs: Observation, action: Action) -> None:
        r = self.rows
        r["time_s"].append(obs.time_s)
        r["qpos"].append(world.data.qpos.copy())
        r["q_rad"].append(obs.q_rad)
        r["q_target_rad"].append(action.q_target_rad)
        r["joint_velocity_cmd_rad_s"].append(action.joint_velocity_rad_s)
        r["torso_pos_world"].append(obs.torso_pos_world)
        r["torso_quat_wxyz"].append(obs.torso_quat_wxyz)
        r["ball_pos_world"].append(obs.ball_pos_world)
        r["ball_vel_world"].append(obs.ball_vel_world)
        r["foot_contacts"].append(world.foot_contacts())

    def rollout(self, world: RecordedWorld, source: str, seed: int | None, extra: dict) -> Rollout:
        arrays = {k: np.array(v) for k, v in self.rows.items()}
        return Rollout(
            **arrays,
            robot_type=world.robot_type,
            joint_names=world.joint_names,
            dt_s=CYCLE_S,
            source=source,
            seed=seed,
            extra=extra,
        )


def run_episode(
    world: KickWorld,
    policy: Policy,
    *,
    max_time_s: float,
    record: bool = True,
    seed: int | None = None,
    ball_offset_m: tuple[float, float] | None = None,
    source: str = "",
    until: Callable[[KickWorld, Observation, Action], bool] | None = None,
    foot: str = "right",
    start_pose_rad: np.ndarray | None = None,
) -> Rollout | None:
    """Reset the world (``seed`` / ``ball_offset_m`` / ``foot`` / ``start_pose_rad`` as in
    ``KickWorld.reset``), reset the policy with the first observation, then step until
    ``max_time_s`` or ``until`` says stop. Row k of the Rollout is the state at the start of
    cycle k and the action taken there."""
    obs = world.reset(seed, ball_offset_m=ball_offset_m, foot=foot, start_pose_rad=start_pose_rad)
    policy.reset(obs)
    recorder = Recorder() if record else None
    for _ in range(round(max_time_s / CYCLE_S)):
        action = policy.act(obs)
        if recorder is not None:
            recorder.add(world, obs, action)
        if until is not None and until(world, obs, action):
            break
        obs = world.step(action)
    if recorder is None:
        return None
    return recorder.rollout(world, source, seed, {"ball_offset_m": list(world.ball_offset_m)})
