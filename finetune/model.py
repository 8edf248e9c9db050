"""The actor-critic: a Gaussian policy over joint targets and a value net.

    mean(obs) = clone(t)            (actor "clone": the cloned net's own weights, trained)
              = clone(t) + R(ô)     (actor "residual": the clone frozen, R's last layer zero at start)
              = stand + S(ô)        (actors "scratch"/"curriculum": a fresh tanh net S)
    action ~ N(mean, exp(log_std)),  log_std a learned vector (state-independent), or with episode
             noise mean + φ(t)ᵀ(exp(log_std) ⊙ Z), log_std a (K, A) matrix (exploration.py)
    value(obs) = V(ô)          (the critic may see more than the actor: the actor reads a prefix)

t is the observation's element 0 (the time the action aims at, observation.py), which the clone
reads as it always does; ô is the observation normalised by running statistics kept as buffers
inside the module (``ObsNormaliser``), so an exported actor cannot lose them. For the
``angle_speed`` action the speed fractions come from R or S (or start at 1 with a learned bias).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import torch
from torch import nn
from torch.distributions import Normal

from k2p.imitation.network import CloneNet

from .exploration import episode_noise, episode_noise_std, phase_features


@dataclass(frozen=True)
class ModelSpec:
    actor: str
    obs_size: int
    n_joints: int
    action: str
    hidden: tuple[int, ...]
    init_std: float
    noise: str = "cycle"
    noise_features: int = 8
    """K, the phase features of episode noise."""
    kick_s: float = 0.0
    """The span of the phase features [s] (the kick's length)."""
    critic_obs_size: int = 0
    """The critic's observation (0: the actor's); the actor's is its first ``obs_size`` elements."""
    obs_min_std: float = 0.0
    """The normaliser's floor on each feature's standard deviation (``ObsNormaliser``; 0: none)."""

    @property
    def input_size(self) -> int:
        """The observation the model is fed in training (the critic's, which holds the actor's)."""
        return max(self.obs_size, self.critic_obs_size)

    @property
    def action_size(self) -> int:
        return 2 * self.n_joints if self.action == "angle_speed" else self.n_joints


class ObsNormaliser(nn.Module):
    """Running mean and variance of observations (parallel Welford update), as buffers.

    ``min_std`` floors each feature's standard deviation, in the feature's own units. Without it a
    feature that never varies in training is divided by √1e-8 = 1e-4: the ball's height in the
    torso frame is the same in every kick of our world, and the server's, 0.4 mm off, reaches the
    policy as 4 standard units on weights that were never trained (docs/finetune.md)."""

    def __init__(self, size: int, clip: float = 10.0, min_std: float = 0.0) -> None:
        super().__init__()
        self.clip = clip
        self.min_std = min_std
        self.register_buffer("mean", torch.zeros(size, dtype=torch.float64))
        self.register_buffer("var", torch.ones(size, dtype=torch.float64))
        self.register_buffer("count", torch.tensor(1e-4, dtype=torch.float64))

    @torch.no_grad()
    def update(self, batch: torch.Tensor) -> None:
        x = batch.reshape(-1, batch.shape[-1]).to(torch.float64)
        n = x.shape[0]
        b_mean, b_var = x.mean(0), x.var(0, unbiased=False)
        delta = b_mean - self.mean
        total = self.count + n
        self.mean += delta * n / total
        self.var.copy_((self.var * self.count + b_var * n + delta**2 * self.count * n / total) / total)
        self.count.fill_(float(total))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Normalise ``x``, which may be a prefix of the observation the statistics are of."""
        n = x.shape[-1]
        std = torch.sqrt(self.var[:n].to(x.dtype) + 1e-8)
        if self.min_std > 0:
            std = std.clamp(min=self.min_std)
        z = (x - self.mean[:n].to(x.dtype)) / std
        return z.clamp(-self.clip, self.clip)


def mlp(sizes: tuple[int, ...], out: int, zero_last: bool = False, out_gain: float = 0.01) -> nn.Sequential:
    """tanh MLP with orthogonal initialisation (cleanrl's layer_init)."""
    layers: list[nn.Module] = []
    for a, b in zip(sizes[:-1], sizes[1:], strict=True):
        layer = nn.Linear(a, b)
        nn.init.orthogonal_(layer.weight, 2**0.5)
        nn.init.zeros_(layer.bias)
        layers += [layer, nn.Tanh()]
    last = nn.Linear(sizes[-1], out)
    nn.init.orthogonal_(last.weight, out_gain)
    nn.init.zeros_(last.bias)
    if zero_last:
        nn.init.zeros_(last.weight)
    layers.append(last)
    return nn.Sequential(*layers)


class ActorCritic(nn.Module):
    """See the module docstring. ``clone`` is copied (never changed in place)."""

    def __init__(self, spec: ModelSpec, clone: CloneNet | None = None, stand_rad: torch.Tensor | None = None) -> None:
        super().__init__()
        self.spec = spec
        j, a = spec.n_joints, spec.action_size
        self.normaliser = ObsNormaliser(spec.input_size, min_std=spec.obs_min_std)
        self.base: CloneNet | None = None
        self.correction: nn.Sequential | None = None
        if spec.actor in ("clone", "residual"):
            if clone is None:
                raise ValueError("actor clone/residual needs the clone net")
            self.base = copy.deepcopy(clone).train()
            if spec.actor == "residual":
                self.base.requires_grad_(False)
                self.correction = mlp((spec.obs_size, *spec.hidden), a, zero_last=True)
        else:
            self.correction = mlp((spec.obs_size, *spec.hidden), a)
        stand = torch.zeros(j) if stand_rad is None else torch.as_tensor(stand_rad, dtype=torch.float32)
        self.register_buffer("stand_rad", stand)
        self.speed_bias = nn.Parameter(torch.ones(j)) if spec.action == "angle_speed" else None
        shape = (spec.noise_features, a) if spec.noise == "episode" else (a,)
        self.log_std = nn.Parameter(torch.full(shape, float(torch.log(torch.tensor(spec.init_std)))))
        self.critic = mlp((spec.input_size, *spec.hidden), 1, out_gain=1.0)

    def action_mean(self, obs: torch.Tensor) -> torch.Tensor:
        """The actor's mean of the actor's observation (or of a longer one it is the prefix of)."""
        j = self.spec.n_joints
        if self.base is not None:
            target = self.base(obs[..., :1])[..., :j]
            mean = (
                target
                if self.spec.action != "angle_speed"
                else torch.cat([target, self.speed_bias.expand_as(target)], -1)
            )
            if self.correction is not None:
                mean = mean + self.correction(self.normaliser(obs[..., : self.spec.obs_size]))
            return mean
        out = self.correction(self.normaliser(obs[..., : self.spec.obs_size]))
        if self.spec.action == "angle_speed":
            return torch.cat([self.stand_rad + out[..., :j], self.speed_bias + out[..., j:]], -1)
        return self.stand_rad + out

    def distribution(self, obs: torch.Tensor) -> Normal:
        """The per-cycle action density (for episode noise the marginal of one cycle)."""
        return self._distribution(obs)[0]

    def _distribution(self, obs: torch.Tensor) -> tuple[Normal, torch.Tensor | None]:
        mean = self.action_mean(obs)
        if self.spec.noise != "episode":
            return Normal(mean, self.log_std.exp().expand_as(mean), validate_args=False), None
        features = phase_features(obs[..., 0], self.spec.kick_s, self.spec.noise_features)
        return Normal(mean, episode_noise_std(features, self.log_std.exp()), validate_args=False), features

    def draw_noise(self, generator: torch.Generator, n: int | None = None) -> torch.Tensor:
        """Standard normals for ``act``: one env's episode Z (K, A) for episode noise, else one
        cycle's (A,); with ``n``, that many stacked."""
        shape = self.log_std.shape if n is None else (n, *self.log_std.shape)
        return torch.randn(shape, generator=generator)

    def act(self, obs: torch.Tensor, noise: torch.Tensor):
        """(action, log-probability) of one cycle with given standard normals: each env's episode Z
        (B, K, A) for episode noise, else the cycle's (B, A)."""
        dist, features = self._distribution(obs)
        if features is not None:
            action = dist.mean + episode_noise(features, self.log_std.exp(), noise)
        else:
            action = dist.mean + dist.stddev * noise
        return action, dist.log_prob(action).sum(-1)

    def value(self, obs: torch.Tensor) -> torch.Tensor:
        return self.critic(self.normaliser(obs)).squeeze(-1)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        """The deterministic action (the mean): what ``k2p eval`` and the exported graph run."""
        return self.action_mean(obs)


class DeterministicActor(nn.Module):
    """The exported graph: observation (B, n) -> action mean (B, A), normalisation inside."""

    def __init__(self, model: ActorCritic) -> None:
        super().__init__()
        self.model = model

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return self.model.action_mean(obs)
