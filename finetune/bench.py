"""Training throughput: agent samples per second of a real PPO run (process sampling, batched
inference, updates included), for ``k2p bench`` beside the bare world rate."""

from __future__ import annotations

import tempfile
import time

import numpy as np

from k2p.motion.player import execute_kinematic
from k2p.motion.world.stand import standing_pose_rad

from .config import FinetuneConfig, PPOConfig, RewardSpec
from .reference import Reference


def bench_reference(motion) -> Reference:
    """The keyframe motion's targets per cycle as a reference kick (no clone needed)."""
    traj = execute_kinematic(motion, standing_pose_rad(motion.robot_type))
    targets = np.asarray(traj.q_target_rad[:-1], dtype=float)
    return Reference(motion.robot_type, len(targets), targets)


def training_samples_per_s(
    world_config, motion, *, seconds: float = 10.0, workers: int = 2, envs_per_worker: int = 16
) -> float:
    """Run PPO updates (scratch actor, RNR+RET) for about ``seconds``; samples per wall second,
    worker start-up excluded."""
    from .runner import Runner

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
        runner = Runner.from_reference(config, reference, tmp)
        samples, start = 0, None
        for figures in runner.iterate():
            if start is None:  # the first update pays for the worker start-up
                start = time.perf_counter()
                continue
            samples += figures["samples"]
            if time.perf_counter() - start >= seconds:
                break
        return samples / (time.perf_counter() - start)
