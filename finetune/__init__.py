"""k2p.finetune: PPO fine-tuning of a cloned kick (the hybrid model) and baselines from scratch,
kick parameter search and kick tables (imports motion, imitation, torch). Importing it registers
the Gymnasium env ``k2p/Kick-v0`` (gymnasium only: the env module, MuJoCo and torch load when an
env is made) and nothing else: the kick-source registry imports ``k2p.finetune.sources``."""

from __future__ import annotations

from typing import TYPE_CHECKING

ENV_ID = "k2p/Kick-v0"


def register() -> None:
    """Register ``k2p/Kick-v0`` with gymnasium (idempotent)."""
    import gymnasium as gym

    if ENV_ID not in gym.registry:
        gym.register(ENV_ID, entry_point="k2p.finetune.env:make_kick_env", disable_env_checker=True)


def __getattr__(name: str):
    if name == "KickEnv":
        from .env import KickEnv

        return KickEnv
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


if TYPE_CHECKING:
    from .env import KickEnv

register()

__all__ = ["ENV_ID", "KickEnv", "register"]
