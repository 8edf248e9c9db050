"""``k2p clone DATASET -o clone.pt``: train the 75-50-23 network on a dataset's trajectory."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("dataset", type=Path, help="dataset .npz (from `k2p dataset`)")
    parser.add_argument("-o", "--output", type=Path, required=True, help="checkpoint to write (.pt)")
    parser.add_argument("--input", choices=("time", "phase", "state"), default="time",
                        help="network input: time (as published), phase, or time + joint state (default: time)")
    parser.add_argument("--targets", choices=("dataset", "world", "auto"), default="dataset",
                        help="what to learn: dataset = the dataset's q_rad (default); world = the path that "
                        "reproduces the source kick's commands in the kick world; auto = world when the "
                        "source file can be replayed, else dataset (docs/cloning.md)")
    parser.add_argument("--hidden", type=_sizes, default=(75, 50), metavar="N,N",
                        help="hidden layer sizes (default: 75,50, the published net; wider nets follow "
                        "fast kicks more closely, docs/cloning.md)")
    parser.add_argument("--epochs", type=int, default=20000, help="most epochs (default: 20000)")
    parser.add_argument("--target-mae", type=float, default=0.0001, metavar="RAD",
                        help="stop at this mean absolute joint error [rad] (default: 0.0001; 0: all epochs)")
    parser.add_argument("--target-max-error", type=float, default=0.005, metavar="RAD",
                        help="and stop only once the largest absolute joint error over all samples and joints is "
                        "at most this [rad] (default: 0.005; 0: no condition)")
    parser.add_argument("--fast-weight", type=float, default=20.0, metavar="W",
                        help="loss weight 1 + W·s² per sample, s = its fastest joint step / the speed limit, so "
                        "the swing is fitted closely (default: 20; 0: all samples alike)")
    parser.add_argument("--lr", type=float, default=3e-3, help="initial Adam learning rate (default: 3e-3)")
    parser.add_argument("--seed", type=int, default=0, help="weight initialisation seed (default: 0)")
    parser.add_argument("--threads", type=int, default=1, choices=(1, 2), help="torch CPU threads (default: 1, the fastest for this net)")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def _sizes(text: str) -> tuple[int, ...]:
    try:
        sizes = tuple(int(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of layer sizes, e.g. 75,50") from None
    if not sizes or any(n < 1 for n in sizes):
        raise argparse.ArgumentTypeError(f"layer sizes must be positive, got {text!r}")
    return sizes


def run(args: argparse.Namespace) -> int:
    import torch
    from tqdm import tqdm

    from k2p.imitation.train import TrainConfig, clone_dataset
    from k2p.motion.dataset import load_dataset

    dataset = load_dataset(args.dataset)
    config = TrainConfig(epochs=args.epochs, lr=args.lr, target_mae_rad=args.target_mae,
                         target_max_error_rad=args.target_max_error, fast_weight=args.fast_weight, seed=args.seed)
    torch.set_num_threads(args.threads)  # the command owns its process; the library never sets it
    with tqdm(total=config.epochs, desc="clone", unit="epoch", file=sys.stderr, leave=False,
              disable=None, mininterval=0.5) as bar:

        def progress(epoch: int, loss: float, mae: float) -> None:
            bar.update(epoch - bar.n)
            bar.set_postfix(mae_rad=f"{mae:.4f}")

        figures = clone_dataset(dataset, args.output, input=args.input, config=config, targets=args.targets,
                                dataset_path=str(args.dataset), progress=progress,
                                hidden=args.hidden)
    if args.json:
        print(json.dumps(figures, indent=2))
    else:
        print(
            f"{args.output}: {figures['architecture']} ({figures['parameters']} parameters) on the "
            f"{figures['targets_note']}, "
            f"{figures['epochs']} epochs in {figures['wall_s']:.1f} s on {figures['threads']} threads, "
            f"mean |joint error| {figures['mae_rad']:.4f} rad (max {figures['max_error_rad']:.4f}), "
            f"flag right on {100 * figures['flag_accuracy']:.0f} % of samples"
            + (f", peak speed {100 * figures['speed_ratio']:.0f} % of the limit" if figures["speed_ratio"] is not None else "")
            + f", seed {figures['seed']}"
            + ("" if figures["reached_target"] else
               f"; target {args.target_mae} rad mean / {args.target_max_error} rad max NOT reached")
        )
    return 0
