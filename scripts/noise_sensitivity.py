"""How exploration noise changes the cloned kick: white per-cycle noise against episode noise.

Plays the clone's kick in the training env (``KickEnv``, ±2 cm ball offsets from the env's seeded
generator) with its targets perturbed by (a) nothing, (b) white Gaussian noise of std σ drawn every
cycle, (c) episode noise of per-cycle std σ: φ(t)ᵀ(σ Z) with Z drawn once per kick over the K phase
features of ``k2p.finetune.exploration`` (what ``--noise episode`` samples). Prints the mean and
spread of the predicted distance and the fall rate of each.

    .venv/bin/python scripts/noise_sensitivity.py CLONE.pt [--kicks 16] [--std 0.003 0.01 0.03]
"""

from __future__ import annotations

import argparse

import numpy as np
import torch

from k2p.finetune.config import FinetuneConfig
from k2p.finetune.env import KickEnv
from k2p.finetune.exploration import phase_features
from k2p.finetune.observation import aim_cycles, aim_time_s
from k2p.finetune.reference import clone_reference
from k2p.finetune.worlds import world_config
from k2p.imitation.checkpoint import load_checkpoint
from k2p.motion.joints import CYCLE_S


def kick(env: KickEnv, seed: int, noise: np.ndarray) -> tuple[float, bool]:
    env.reset(seed=seed)
    for n in range(env.reference.kick_cycles):
        _, _, done, _, info = env.step(env.reference.targets_rad[n] + noise[n])
        if done:
            break
    return info["kick"]["distance_m"], info["kick"]["fell"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("clone")
    parser.add_argument("--kicks", type=int, default=16)
    parser.add_argument("--std", type=float, nargs="+", default=[0.003, 0.01, 0.03])
    parser.add_argument("--features", type=int, default=8)
    args = parser.parse_args()
    reference = clone_reference(load_checkpoint(args.clone).net)
    env = KickEnv(FinetuneConfig(world=world_config(reference.robot_type)), reference)  # the clone's robot
    cycles, joints = reference.targets_rad.shape
    aim = aim_cycles(reference.robot_type)
    times = torch.tensor([aim_time_s(n * CYCLE_S, aim) for n in range(cycles)], dtype=torch.float64)
    phi = phase_features(times, cycles * CYCLE_S, args.features).numpy()
    rng = np.random.default_rng(0)
    draws = {"none": lambda s: np.zeros((cycles, joints))}
    draws["white"] = lambda s: rng.normal(0.0, s, (cycles, joints))
    draws["episode"] = lambda s: phi @ rng.normal(0.0, s, (args.features, joints))
    for kind, draw in draws.items():
        for std in [0.0] if kind == "none" else args.std:
            results = [kick(env, seed, draw(std)) for seed in range(args.kicks)]
            d = np.array([r[0] for r in results])
            falls = 100 * np.mean([r[1] for r in results])
            label = kind if kind == "none" else f"{kind} σ {std:g} rad"
            print(f"{label:24s} {d.mean():.2f} ± {d.std():.2f} m, falls {falls:.0f} %  ({args.kicks} kicks)")


if __name__ == "__main__":
    main()
