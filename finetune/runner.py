"""The on-policy runner: collect, update, log, checkpoint; resumable after any kill.

Every update u draws all of its randomness from (seed, u): the envs restart with episode seeds
(seed, u, env, episode), each env's action noise comes from a generator seeded with (seed, u,
env) (vec_env.py), the minibatch order from one seeded with (seed, u). So the state of a run
between updates is the weights, the optimizer and the observation statistics, which the
checkpoint holds; a run resumed from its last checkpoint repeats exactly what the killed run
would have done.

Outputs in the run folder: ``checkpoint.pt`` (every ``checkpoint_every`` updates and at the end,
atomically replaced), ``config.json``, TensorBoard scalars under ``tb/`` (``reward/*``,
``kick/*``, ``ppo/*``, ``perf/samples_per_s``) and ``learning_curve.png``.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import torch

from k2p.imitation.network import CloneNet
from k2p.motion.errors import ConfigError
from k2p.motion.fileio import write_atomic

from .checkpoint import Checkpoint, build_model, load_checkpoint, save_checkpoint
from .config import FinetuneConfig
from .ppo import PPO
from .reference import Reference, clone_reference, fixed_length_reference
from .storage import RolloutStorage
from .vec_env import make_vec_env

CHECKPOINT = "checkpoint.pt"


def update_seed(seed: int, update: int) -> int:
    return int(np.random.SeedSequence([seed, update, 7]).generate_state(1)[0])


def run_checkpoint(run: str | Path) -> Path:
    """A run's checkpoint: ``run`` itself, or ``run/checkpoint.pt`` for a run folder."""
    path = Path(run)
    return path / CHECKPOINT if path.is_dir() else path


INIT_FIELDS = ("obs", "action", "actor", "critic", "hidden", "noise", "noise_features", "obs_min_std")
"""What a run started from another (``init_from``) must share with it: the model's layout and meaning."""


def start_from_run(model, reference: Reference, config: FinetuneConfig) -> None:
    """Load the weights of the run ``config.init_from`` (actor, critic, log-std, observation
    statistics) into ``model``; a run of another clone, robot or model layout is a ConfigError."""
    path = run_checkpoint(config.init_from)
    source = load_checkpoint(path)
    for name in INIT_FIELDS:
        theirs, ours = getattr(source.config, name), getattr(config, name)
        if theirs != ours:
            message = f"{path} was trained with {name} {theirs!r}, this run has {ours!r}"
            raise ConfigError(f"{message} (--init needs the same)")
    same_clone = source.config.world.robot_type == config.world.robot_type and np.array_equal(
        source.reference.targets_rad, reference.targets_rad
    )
    if not same_clone:
        raise ConfigError(f"{path} was fine-tuned from another clone than this run's")
    model.load_state_dict(source.model.state_dict())


class Runner:
    """``Runner(config, clone, run_dir).train()``; ``resume=True`` continues from the run's checkpoint."""

    def __init__(
        self, config: FinetuneConfig, clone: CloneNet, run_dir: str | Path, *, resume: bool = False, distributed=None
    ) -> None:
        torch.set_num_threads(1)
        self.run_dir = Path(run_dir)
        self.dist = distributed
        path = self.run_dir / CHECKPOINT
        if resume and path.is_file():
            ckpt = load_checkpoint(path)
            if ckpt.config.with_(samples=config.samples, checkpoint_every=config.checkpoint_every) != config:
                raise ConfigError(f"{path} was written by a run with another config; resume with the same options")
            self.ckpt = ckpt
        else:
            if clone.config.robot_type != config.world.robot_type:
                raise ConfigError(
                    f"the clone is for robot type {clone.config.robot_type}, the world is type "
                    f"{config.world.robot_type}"
                )
            reference = clone_reference(clone)
            if reference.kick_cycles < 1:
                raise ConfigError("the clone's kick ends at once (its flag is set from the start)")
            if config.actor in ("scratch", "curriculum") and config.scratch_duration_s > 0:
                reference = fixed_length_reference(reference, config.scratch_duration_s)
            base = clone if config.actor in ("clone", "residual") else None
            with torch.random.fork_rng(devices=[]):
                torch.manual_seed(config.seed)
                model = build_model(config, base, clone.config.n_joints, reference.kick_cycles)
            if config.init_from:
                start_from_run(model, reference, config)
            self.ckpt = Checkpoint(config, clone.config if base is not None else None, reference, model)
        self.config = config
        self.model = self.ckpt.model.train()
        hook = self.dist.average_gradients if self.dist is not None else None
        self.ppo = PPO(self.model, config.ppo, grad_hook=hook)
        if self.ckpt.optimizer_state:
            self.ppo.optimizer.load_state_dict(self.ckpt.optimizer_state)

    @classmethod
    def from_reference(cls, config: FinetuneConfig, reference: Reference, run_dir: str | Path) -> Runner:
        """A scratch-actor runner over a given reference kick (no clone; for ``k2p bench``)."""
        if config.actor not in ("scratch", "curriculum"):
            raise ConfigError("a runner without a clone needs a scratch actor")
        self = cls.__new__(cls)
        torch.set_num_threads(1)
        self.run_dir, self.dist, self.config = Path(run_dir), None, config
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(config.seed)
            model = build_model(config, None, reference.targets_rad.shape[1], reference.kick_cycles)
        self.ckpt = Checkpoint(config, None, reference, model)
        self.model = model.train()
        self.ppo = PPO(self.model, config.ppo)
        return self

    def iterate(self):
        """Updates one after another, their figures yielded; no files written."""
        envs = make_vec_env(self.config, self.reference, 0.0)
        try:
            while self.ckpt.update < self.config.updates:
                figures = self._update(envs, self.ckpt.update)
                self.ckpt.update += 1
                yield figures
        finally:
            envs.close()

    @property
    def reference(self) -> Reference:
        return self.ckpt.reference

    @property
    def is_main(self) -> bool:
        return self.dist is None or self.dist.rank == 0

    def train(self, progress: Callable[[dict], None] | None = None, stop_after: int | None = None) -> Checkpoint:
        """Run the remaining updates (or ``stop_after`` of them); returns the final checkpoint."""
        c = self.config
        offset = 0 if self.dist is None else self.dist.rank * c.n_envs
        envs = make_vec_env(c, self.reference, self._progress(self.ckpt.update), offset)
        writer = self._writer() if self.is_main else None
        if self.is_main:
            write_atomic(self.run_dir / "config.json", json.dumps(json.loads(c.to_json()), indent=2) + "\n")
        try:
            end = c.updates if stop_after is None else min(c.updates, self.ckpt.update + stop_after)
            while self.ckpt.update < end:
                u = self.ckpt.update
                envs.set_progress(self._progress(u))
                figures = self._update(envs, u)
                self.ckpt.update += 1
                self.ckpt.samples += figures["samples"]
                self.ckpt.history.append(figures)
                if writer is not None:
                    for key, value in figures.items():
                        if "/" in key:
                            writer.add_scalar(key, value, self.ckpt.samples)
                if progress is not None:
                    progress(figures)
                last = self.ckpt.update == c.updates
                if self.is_main and (self.ckpt.update % c.checkpoint_every == 0 or last or self.ckpt.update == end):
                    save_checkpoint(self.run_dir / CHECKPOINT, self.ckpt, self.ppo.optimizer)
            if self.is_main:
                from .plot import learning_curve

                learning_curve(self.ckpt.history, self.run_dir / "learning_curve.png", title=self.run_dir.name)
        finally:
            envs.close()
            if writer is not None:
                writer.close()
        return self.ckpt

    def _progress(self, update: int) -> float:
        return update / max(1, self.config.updates)

    def _writer(self):
        from torch.utils.tensorboard import SummaryWriter

        return SummaryWriter(str(self.run_dir / "tb"))

    def _update(self, envs, update: int) -> dict:
        c = self.config
        t0 = time.perf_counter()
        generator = torch.Generator().manual_seed(update_seed(c.seed, update))
        self.ppo.set_learning_rate(1.0 - update / c.updates)
        part = envs.rollout(self.model, update, c.steps_per_env)
        storage = RolloutStorage.from_arrays(part)
        last_value = torch.from_numpy(part.last_value)
        episodes = [info for _, info in part.infos]
        collect_s = time.perf_counter() - t0
        batch = storage.batch(last_value, c.ppo.gamma, c.ppo.gae_lambda)
        losses = self.ppo.update(batch, generator, policy=update >= c.ppo.value_warmup)
        self.model.normaliser.update(self._all_obs(storage.obs))
        samples = storage.obs.shape[0] * storage.obs.shape[1] * (1 if self.dist is None else self.dist.world_size)
        wall = time.perf_counter() - t0
        return {
            "update": update,
            "samples": samples,
            **_episode_figures(episodes, storage),
            **{f"ppo/{k}": v for k, v in losses.items()},
            "perf/samples_per_s": samples / wall,
            "perf/collect_samples_per_s": samples / collect_s,
        }

    def _all_obs(self, obs: torch.Tensor) -> torch.Tensor:
        return obs if self.dist is None else self.dist.all_gather(obs)


def _episode_figures(episodes: list[dict], storage: RolloutStorage) -> dict:
    out = {"reward/per_step": float(storage.rewards.mean())}
    if not episodes:
        return out
    out["reward/episode_return"] = float(np.mean([e["return"] for e in episodes]))
    for term in episodes[0]["reward_terms"]:
        out[f"reward/{term}"] = float(np.mean([e["reward_terms"][term] for e in episodes]))
    kicks = [e["kick"] for e in episodes]
    out["kick/distance_m"] = float(np.mean([k["distance_m"] for k in kicks]))
    out["kick/lateral_abs_m"] = float(np.mean([abs(k["lateral_m"]) for k in kicks]))
    out["kick/fall_rate"] = float(np.mean([k["fell"] for k in kicks]))
    out["kick/episodes"] = float(len(kicks))
    out["kick/episode_length"] = float(np.mean([e["length"] for e in episodes]))
    return out
