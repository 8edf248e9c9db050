"""Our PPO against stable-baselines3's on a standard MuJoCo task, same sample budget (slow)."""

from __future__ import annotations

import pytest
import torch

pytest.importorskip("stable_baselines3")

ENV = "InvertedPendulum-v5"
SAMPLES = 40_960


@pytest.mark.slow
def test_our_ppo_reaches_sb3s_return_at_equal_samples():
    from stable_baselines3 import PPO as SB3PPO

    from k2p.finetune.gym_train import mean_return, train_gym

    ours = []
    theirs = []
    for seed in (0, 1):
        model = train_gym(ENV, SAMPLES, seed=seed)
        with torch.no_grad():
            ours.append(
                mean_return(ENV, lambda o, model=model: model(torch.as_tensor(o, dtype=torch.float32)[None])[0].numpy())
            )
        sb3 = SB3PPO("MlpPolicy", ENV, seed=seed, device="cpu", verbose=0).learn(SAMPLES)
        theirs.append(mean_return(ENV, lambda o, sb3=sb3: sb3.predict(o, deterministic=True)[0]))
    print(f"{ENV} after {SAMPLES} samples, seeds 0 and 1: ours {ours}, SB3 {theirs}")
    assert sum(ours) / 2 >= sum(theirs) / 2
