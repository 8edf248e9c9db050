"""Exploration noise: white per cycle, or a coherent change of the whole kick held for the episode.

White noise (``cycle``): a_t = μ(s_t) + σ ⊙ z_t with z_t ~ N(0, I) drawn every cycle. On a kick
the 20 ms jitter mostly shakes the robot (docs/finetune.md measures what it does to the distance).

Episode noise (``episode``), generalised state-dependent exploration (gSDE, Raffin et al. 2021)
with fixed features of the kick's phase in place of the policy's latent features:

    a_t = μ(s_t) + φ(t)ᵀ (σ ⊙ Z),   Z ~ N(0, I) of shape (K, A), drawn once per episode,

where φ(t) are K Gaussian bumps over the kick's time (the observation's element 0), scaled to unit
norm at every t. Each draw is a smooth change of the kick's targets over its course rather than
a jitter. At one cycle the noise is Gaussian with variance Σ_k φ_k(t)² σ_kj² per action j, so the
per-cycle density PPO needs is N(μ(s_t), diag(φ(t)² @ σ²)) (as SB3's gSDE uses it); with a uniform
σ = ``init_std`` the per-cycle standard deviation is exactly ``init_std`` because |φ(t)| = 1.
"""

from __future__ import annotations

import torch


def phase_features(time_s: torch.Tensor, span_s: float, count: int) -> torch.Tensor:
    """(..., ) times -> (..., count) unit-norm Gaussian bumps centred evenly on [0, span_s], each as
    wide as the spacing of the centres."""
    centres = torch.linspace(0.0, span_s, count, dtype=time_s.dtype)
    width = span_s / max(count - 1, 1)
    bumps = torch.exp(-0.5 * ((time_s.unsqueeze(-1) - centres) / width) ** 2)
    return bumps / bumps.norm(dim=-1, keepdim=True).clamp_min(1e-12)


def episode_noise(features: torch.Tensor, std: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
    """The noise of one cycle: features (B, K), std σ (K, A), the episode's draw Z (B, K, A) -> (B, A)."""
    return torch.einsum("bk,bka->ba", features, std * z)


def episode_noise_std(features: torch.Tensor, std: torch.Tensor) -> torch.Tensor:
    """The per-cycle standard deviation of ``episode_noise``: sqrt(φ² @ σ²), (B, K), (K, A) -> (B, A)."""
    return torch.sqrt(features**2 @ std**2)
