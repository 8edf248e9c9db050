"""RolloutStorage: one update's transitions, (T, N, ...) tensors, and GAE over them.

Row t holds the observation the action of cycle t was chosen on, the action, its log-probability
and value, the reward it earned and whether the episode ended with it (``dones[t]``: no
bootstrapping across it).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import torch


def compute_gae(
    rewards: torch.Tensor, values: torch.Tensor, dones: torch.Tensor, last_value: torch.Tensor, gamma: float, lam: float
) -> tuple[torch.Tensor, torch.Tensor]:
    """Generalised advantage estimation (Schulman et al. 2016) over (T, N) tensors:

        δ_t = r_t + γ·(1 − d_t)·V_{t+1} − V_t,   A_t = δ_t + γλ·(1 − d_t)·A_{t+1},

    with V_T = ``last_value`` (the value of the observation after the last row). Returns
    (advantages, returns = advantages + values)."""
    T = rewards.shape[0]
    advantages = torch.zeros_like(rewards)
    next_adv = torch.zeros_like(last_value)
    next_value = last_value
    for t in reversed(range(T)):
        keep = 1.0 - dones[t].to(rewards.dtype)
        delta = rewards[t] + gamma * keep * next_value - values[t]
        next_adv = delta + gamma * lam * keep * next_adv
        advantages[t] = next_adv
        next_value = values[t]
    return advantages, advantages + values


@dataclass(frozen=True)
class Batch:
    obs: torch.Tensor
    actions: torch.Tensor
    log_probs: torch.Tensor
    values: torch.Tensor
    advantages: torch.Tensor
    returns: torch.Tensor


class RolloutStorage:
    def __init__(self, steps: int, n_envs: int, obs_size: int, action_size: int) -> None:
        self.obs = torch.zeros(steps, n_envs, obs_size)
        self.actions = torch.zeros(steps, n_envs, action_size)
        self.log_probs = torch.zeros(steps, n_envs)
        self.values = torch.zeros(steps, n_envs)
        self.rewards = torch.zeros(steps, n_envs)
        self.dones = torch.zeros(steps, n_envs, dtype=torch.bool)
        self.step = 0

    @classmethod
    def from_arrays(cls, part) -> RolloutStorage:
        """The storage of a sampled rollout (vec_env.RolloutPart: (T, N, ...) arrays), full."""
        self = cls.__new__(cls)
        self.obs, self.actions = torch.from_numpy(part.obs), torch.from_numpy(part.actions)
        self.log_probs, self.values = torch.from_numpy(part.log_probs), torch.from_numpy(part.values)
        self.rewards, self.dones = torch.from_numpy(part.rewards), torch.from_numpy(part.dones)
        self.step = self.obs.shape[0]
        return self

    def add(self, obs, actions, log_probs, values, rewards, dones) -> None:
        t = self.step
        self.obs[t], self.actions[t], self.log_probs[t] = obs, actions, log_probs
        self.values[t], self.rewards[t], self.dones[t] = values, rewards, dones
        self.step += 1

    def batch(self, last_value: torch.Tensor, gamma: float, lam: float) -> Batch:
        adv, ret = compute_gae(self.rewards, self.values, self.dones, last_value, gamma, lam)
        flat = lambda x: x.reshape(-1, *x.shape[2:])
        return Batch(flat(self.obs), flat(self.actions), flat(self.log_probs), flat(self.values), flat(adv), flat(ret))


def minibatches(batch: Batch, count: int, generator: torch.Generator) -> Iterator[Batch]:
    """``count`` disjoint random minibatches covering the batch once."""
    n = batch.obs.shape[0]
    order = torch.randperm(n, generator=generator)
    for idx in order.chunk(count):
        yield Batch(*(getattr(batch, f)[idx] for f in Batch.__dataclass_fields__))
