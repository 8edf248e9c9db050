"""k2p.finetune: PPO fine-tuning of a cloned kick (the hybrid model) and baselines from scratch
(imports motion, imitation, torch). Registers the Gymnasium env ``k2p/Kick-v0``."""

from .env import ENV_ID, KickEnv, register

register()

__all__ = ["ENV_ID", "KickEnv", "register"]
