"""Our PPO on any Gymnasium task with a Box action space: the check against stable-baselines3.

The same ``ActorCritic`` (a 64-64 tanh scratch actor, observation normalisation inside), storage,
GAE and ``PPO`` as the kick runs, over gymnasium's ``SyncVectorEnv``; episodes cross updates as in
cleanrl (time-limit truncations are treated as ends, as cleanrl does).
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import torch

from .config import PPOConfig
from .model import ActorCritic, ModelSpec
from .ppo import PPO
from .storage import RolloutStorage


def train_gym(
    env_id: str,
    samples: int,
    *,
    seed: int = 0,
    n_envs: int = 1,
    steps: int = 2048,
    config: PPOConfig | None = None,
    init_std: float = 1.0,
) -> ActorCritic:
    """Train on ``env_id`` for ``samples`` environment steps; returns the model."""
    config = config or PPOConfig(
        learning_rate=3e-4,
        gamma=0.99,
        gae_lambda=0.95,
        update_epochs=10,
        minibatches=32,
        ent_coef=0.0,
        max_grad_norm=0.5,
    )
    torch.set_num_threads(1)
    envs = gym.vector.SyncVectorEnv([lambda: gym.make(env_id) for _ in range(n_envs)])
    obs_size = envs.single_observation_space.shape[0]
    act_size = envs.single_action_space.shape[0]
    torch.manual_seed(seed)
    model = ActorCritic(ModelSpec("scratch", obs_size, act_size, "reach", (64, 64), init_std))
    ppo = PPO(model, config)
    generator = torch.Generator().manual_seed(seed)
    updates = max(1, samples // (steps * n_envs))
    obs, _ = envs.reset(seed=seed)
    model.normaliser.update(torch.as_tensor(obs, dtype=torch.float32))
    for update in range(updates):
        ppo.set_learning_rate(1.0 - update / updates)
        storage = RolloutStorage(steps, n_envs, obs_size, act_size)
        for _ in range(steps):
            o = torch.as_tensor(obs, dtype=torch.float32)
            with torch.no_grad():
                dist = model.distribution(o)
                action = dist.mean + dist.stddev * torch.randn(dist.mean.shape, generator=generator)
                log_prob, value = dist.log_prob(action).sum(-1), model.value(o)
            low, high = envs.single_action_space.low, envs.single_action_space.high
            obs, reward, term, trunc, _ = envs.step(np.clip(action.numpy(), low, high))
            storage.add(
                o,
                action,
                log_prob,
                value,
                torch.as_tensor(reward, dtype=torch.float32),
                torch.as_tensor(np.logical_or(term, trunc)),
            )
        with torch.no_grad():
            last = model.value(torch.as_tensor(obs, dtype=torch.float32))
        ppo.update(storage.batch(last, config.gamma, config.gae_lambda), generator)
        model.normaliser.update(storage.obs)
    envs.close()
    return model


def mean_return(env_id: str, act, episodes: int = 10, seed: int = 1000) -> float:
    """Mean undiscounted return of the deterministic ``act(obs) -> action`` over ``episodes``."""
    env = gym.make(env_id)
    total = []
    for k in range(episodes):
        obs, _ = env.reset(seed=seed + k)
        ret, done = 0.0, False
        while not done:
            obs, r, term, trunc, _ = env.step(act(obs))
            ret += float(r)
            done = term or trunc
        total.append(ret)
    return float(np.mean(total))
