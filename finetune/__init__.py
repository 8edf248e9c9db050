"""k2p.finetune: PPO, rewards, the hybrid model, search, kick tables (imports motion, imitation, torch)."""
