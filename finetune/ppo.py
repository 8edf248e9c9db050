"""PPO (Schulman et al. 2017): the clipped surrogate, the value loss, the entropy bonus.

As cleanrl's ``ppo_continuous_action`` does it (advantages normalised per minibatch, optional
value clipping, gradient-norm clipping, an early stop on the approximate KL); the algorithm only
sees a ``Batch`` (storage.py) and returns its losses. A minibatch whose loss or gradient is not
finite is skipped and counted (``ppo/skipped``), so one bad sample cannot poison the weights.
"""

from __future__ import annotations

import torch
from torch import nn

from .config import PPOConfig
from .model import ActorCritic
from .storage import Batch, minibatches


def ppo_loss(
    model: ActorCritic, mb: Batch, config: PPOConfig, policy: bool = True
) -> tuple[torch.Tensor, dict[str, float]]:
    """The loss of one minibatch; ``policy=False``: the value loss alone (the critic's warm-up)."""
    dist = model.distribution(mb.obs)
    log_prob = dist.log_prob(mb.actions).sum(-1)
    entropy = dist.entropy().sum(-1).mean()
    log_ratio = log_prob - mb.log_probs
    ratio = log_ratio.exp()
    adv = mb.advantages
    if config.norm_adv and adv.numel() > 1:
        adv = (adv - adv.mean()) / (adv.std() + 1e-8)
    pg_loss = torch.max(-adv * ratio, -adv * ratio.clamp(1 - config.clip_coef, 1 + config.clip_coef)).mean()
    value = model.value(mb.obs)
    if config.clip_vloss:
        clipped = mb.values + (value - mb.values).clamp(-config.clip_coef, config.clip_coef)
        v_loss = 0.5 * torch.max((value - mb.returns) ** 2, (clipped - mb.returns) ** 2).mean()
    else:
        v_loss = 0.5 * ((value - mb.returns) ** 2).mean()
    loss = config.vf_coef * v_loss
    if policy:
        loss = loss + pg_loss - config.ent_coef * entropy
    with torch.no_grad():
        approx_kl = ((ratio - 1) - log_ratio).mean()
        clipfrac = ((ratio - 1).abs() > config.clip_coef).float().mean()
    stats = {
        "policy_loss": pg_loss.item(),
        "value_loss": v_loss.item(),
        "entropy": entropy.item(),
        "approx_kl": float(approx_kl),
        "clipfrac": float(clipfrac),
    }
    return loss, stats


class PPO:
    def __init__(self, model: ActorCritic, config: PPOConfig, grad_hook=None) -> None:
        self.model = model
        self.config = config
        critic = [p for p in model.critic.parameters() if p.requires_grad]
        actor = [p for p in model.parameters() if p.requires_grad and all(p is not q for q in critic)]
        self.rates = (config.learning_rate, config.value_learning_rate or config.learning_rate)
        groups = [{"params": actor, "lr": self.rates[0]}, {"params": critic, "lr": self.rates[1]}]
        self.optimizer = torch.optim.Adam(groups, eps=1e-5)
        self.grad_hook = grad_hook
        """Called after backward, before clipping (torch.distributed averages gradients there)."""

    def set_learning_rate(self, fraction_left: float) -> None:
        scale = fraction_left if self.config.anneal_lr else 1.0
        for group, rate in zip(self.optimizer.param_groups, self.rates, strict=True):
            group["lr"] = rate * scale

    def update(self, batch: Batch, generator: torch.Generator, policy: bool = True) -> dict[str, float]:
        """``c.update_epochs`` epochs over ``batch``; ``policy=False`` trains the critic alone."""
        c = self.config
        sums: dict[str, float] = {}
        steps = skipped = 0
        params = [p for p in self.model.parameters() if p.requires_grad]
        for _epoch in range(c.update_epochs):
            kl_stop = False
            for mb in minibatches(batch, c.minibatches, generator):
                loss, stats = ppo_loss(self.model, mb, c, policy)
                self.optimizer.zero_grad()
                finite = bool(torch.isfinite(loss))
                if finite:
                    loss.backward()
                if self.grad_hook is not None:
                    finite = self.grad_hook(params, finite)
                finite = finite and all(p.grad is None or bool(torch.isfinite(p.grad).all()) for p in params)
                if not finite:
                    skipped += 1
                    continue
                nn.utils.clip_grad_norm_(params, c.max_grad_norm)
                self.optimizer.step()
                steps += 1
                for k, v in stats.items():
                    sums[k] = sums.get(k, 0.0) + v
                kl_stop = c.target_kl > 0 and stats["approx_kl"] > c.target_kl
                if kl_stop:
                    break
            if kl_stop:
                break
        out = {k: v / max(steps, 1) for k, v in sums.items()}
        out["skipped"] = float(skipped)
        out["steps"] = float(steps)
        out["std"] = self.model.log_std.detach().exp().mean().item()
        return out
