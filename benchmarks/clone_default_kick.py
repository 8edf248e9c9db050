"""The figures of docs/cloning.md "Results": the default recipe's clones of a kick over the protocol.

    .venv/bin/python benchmarks/clone_default_kick.py [KICK] [--seeds 0 1 2] [--input time] [--trials 100]

Builds the kick's dataset (executed), trains the published net with the default recipe
(``TrainConfig()``: fast weight 20, stop at mean <= 0.0001 and largest <= 0.005 rad, else 20,000
epochs) on one torch thread for each seed, and runs the 100-kick protocol (seed 0) on the keyframe
kick and on every clone. Prints one JSON line per source.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import torch

from k2p.imitation.data import samples_from_training_arrays
from k2p.imitation.policy import ClonePolicy, torch_evaluator
from k2p.imitation.targets import training_arrays
from k2p.imitation.train import TrainConfig, fit
from k2p.motion.dataset import build_dataset
from k2p.motion.evaluate import evaluate
from k2p.motion.formats import load_motion
from k2p.motion.interpolate import interpolate
from k2p.motion.player import KeyframePlayer

KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_right.kf.toml"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("kick", type=Path, nargs="?", default=KICK)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--input", choices=("time", "phase"), default="time")
    parser.add_argument("--trials", type=int, default=100)
    args = parser.parse_args()
    torch.set_num_threads(1)  # this script owns its process; bit-identical weights need a fixed count
    motion = load_motion(args.kick)
    dataset = build_dataset(interpolate(motion), source_path=args.kick)
    samples = samples_from_training_arrays(training_arrays(dataset), args.input)
    keyframe = evaluate(lambda: KeyframePlayer(motion), trials=args.trials, seed=0, workers=2)
    print(
        json.dumps(
            {
                "source": "keyframes",
                "accuracy": keyframe.accuracy,
                "distance_mean_m": keyframe.distance_mean_m,
                "distance_std_m": keyframe.distance_std_m,
                "fall_rate": keyframe.fall_rate,
            }
        ),
        flush=True,
    )
    for seed in args.seeds:
        result = fit(samples, motion.robot_type, TrainConfig(seed=seed))
        net = result.net.eval()
        report = evaluate(
            lambda net=net: ClonePolicy(net.config, torch_evaluator(net)), trials=args.trials, seed=0, workers=2
        )
        print(
            json.dumps(
                {
                    "source": f"clone seed {seed} ({args.input})",
                    "reached_target": result.reached_target,
                    "epochs": result.epochs,
                    "mae_rad": result.mae_rad,
                    "max_error_rad": result.max_error_rad,
                    "accuracy": report.accuracy,
                    "distance_mean_m": report.distance_mean_m,
                    "distance_std_m": report.distance_std_m,
                    "share": report.distance_mean_m / keyframe.distance_mean_m,
                    "fall_rate": report.fall_rate,
                }
            ),
            flush=True,
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
