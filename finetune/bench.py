"""Training throughput: agent samples per second of a real PPO run (process sampling, batched
inference, updates included), for ``k2p bench``, paired with the 1-thread world rate: after
every update, while the workers wait for the next policy, this process times the kick world
with the keyframe player alone (``WORLD_GAP_S``). So both figures are taken in the same seconds
of a shared CPU, whose speed can change by a third from one second to the next.

Two workloads: ``k2p finetune CLONE``'s own run (the defaults from the clone, two of its kicks per
env and update) when a clone is given, else a scratch actor under white noise of 0.1 rad around
the keyframe motion's reference (no clone needed; its shaking robot makes the capped motor
retake more substeps than any kick does, so it is the slower of the two)."""

from __future__ import annotations

import tempfile
import time

import numpy as np

from k2p.motion.player import execute_kinematic
from k2p.motion.world.stand import standing_pose_rad

from .config import HYBRID_DEFAULTS, FinetuneConfig, PPOConfig, RewardSpec
from .reference import Reference, clone_reference, default_steps_per_env


def bench_reference(motion) -> Reference:
    """The keyframe motion's targets per cycle as a reference kick (no clone needed)."""
    traj = execute_kinematic(motion, standing_pose_rad(motion.robot_type))
    targets = np.asarray(traj.q_target_rad[:-1], dtype=float)
    return Reference(motion.robot_type, len(targets), targets)


WORLD_GAP_S: float = 1.0
"""Seconds of the 1-thread world timed after each update."""


def training_and_world_rates(
    world_config,
    motion,
    *,
    seconds: float = 10.0,
    workers: int = 2,
    envs_per_worker: int = 16,
    clone=None,
    world_gap_s: float = WORLD_GAP_S,
) -> tuple[float, float]:
    """Run PPO updates for about ``seconds`` of training; returns (samples per wall second of the
    updates, worker start-up excluded; the 1-thread world's cycles per second, ``motion`` played
    by the keyframe player, timed for ``world_gap_s`` between the updates). ``clone`` (a
    CloneNet): the hybrid run ``k2p finetune`` makes from it; else a scratch actor (RNR+RET) on
    ``motion``'s reference, ``envs_per_worker`` worlds per worker."""
    from .runner import Runner

    if clone is not None:
        config = HYBRID_DEFAULTS.config(
            world=world_config,
            samples=10**9,
            workers=workers,
            steps_per_env=default_steps_per_env(clone_reference(clone)),
            checkpoint_every=10**6,
        )
        with tempfile.TemporaryDirectory() as tmp:
            return _rates(Runner(config, clone, tmp), seconds, world_config, motion, world_gap_s)
    reference = bench_reference(motion)
    config = FinetuneConfig(
        actor="scratch",
        world=world_config,
        reward=RewardSpec(("rnr",), ret=True),
        samples=10**9,
        workers=workers,
        envs_per_worker=envs_per_worker,
        steps_per_env=64,
        ppo=PPOConfig(update_epochs=4, minibatches=4),
        init_std=0.1,
    )
    with tempfile.TemporaryDirectory() as tmp:
        return _rates(Runner.from_reference(config, reference, tmp), seconds, world_config, motion, world_gap_s)


def _rates(runner, seconds: float, world_config, motion, world_gap_s: float) -> tuple[float, float]:
    from k2p.motion.bench import world_rate
    from k2p.motion.world import KickWorld

    world = KickWorld(world_config)
    samples, train_s, cycles, world_s = 0, 0.0, 0, 0.0
    start = None
    for figures in runner.iterate():  # the workers wait between the updates
        if start is not None:  # the first update pays for the worker start-up
            samples += figures["samples"]
            train_s += time.perf_counter() - start
            if train_s >= seconds:
                break
        c, dt = world_rate(world_config, motion, world_gap_s, world)
        cycles, world_s = cycles + c, world_s + dt
        start = time.perf_counter()
    return samples / train_s, cycles / world_s
