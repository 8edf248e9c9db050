"""Training throughput: agent samples per second of a real PPO run (process sampling, batched
inference, updates included), for ``k2p bench`` beside the bare world rate.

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


def training_samples_per_s(
    world_config, motion, *, seconds: float = 10.0, workers: int = 2, envs_per_worker: int = 16, clone=None
) -> float:
    """Run PPO updates for about ``seconds``; samples per wall second, worker start-up excluded.
    ``clone`` (a CloneNet): the hybrid run ``k2p finetune`` makes from it; else a scratch actor
    (RNR+RET) on ``motion``'s reference, ``envs_per_worker`` worlds per worker."""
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
            return _samples_per_s(Runner(config, clone, tmp), seconds)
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
        return _samples_per_s(Runner.from_reference(config, reference, tmp), seconds)


def _samples_per_s(runner, seconds: float) -> float:
    samples, start = 0, None
    for figures in runner.iterate():
        if start is None:  # the first update pays for the worker start-up
            start = time.perf_counter()
            continue
        samples += figures["samples"]
        if time.perf_counter() - start >= seconds:
            break
    assert start is not None
    return samples / (time.perf_counter() - start)
