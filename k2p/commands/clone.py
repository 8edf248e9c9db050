"""``k2p clone DATASET -o clone.pt``: train the 75-50-23 network on a dataset's trajectory."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from ._options import default_of
from ._outputs import check_output


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from k2p.imitation.network import PUBLISHED_HIDDEN
    from k2p.imitation.train import TrainConfig

    d = {
        n: default_of(TrainConfig, n)
        for n in ("epochs", "target_mae_rad", "target_max_error_rad", "fast_weight", "lr", "seed")
    }
    d["threads"] = 1  # torch's CPU threads are the command's to set, not a TrainConfig field
    hidden = ",".join(map(str, PUBLISHED_HIDDEN))
    parser.add_argument("dataset", type=Path, help="dataset .npz (from `k2p dataset`)")
    parser.add_argument(
        "--robot",
        choices=("nao", "t1"),
        default="nao",
        help="the robot the dataset is for (default nao); t1: a dataset from `k2p dataset --robot t1` (docs/t1.md)",
    )
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        required=True,
        help="checkpoint to write (.pt; `k2p export` turns it into .onnx or keyframes)",
    )
    parser.add_argument(
        "--input",
        choices=("time", "phase", "state"),
        default="time",
        help="network input: time (as published), phase, or time + joint state (default: time)",
    )
    parser.add_argument(
        "--targets",
        choices=("dataset", "world", "auto"),
        default="dataset",
        help="what to learn: dataset = the dataset's q_rad (default); world = the path that "
        "reproduces the source kick's commands in the kick world; auto = world when the "
        "source file can be replayed, else dataset (docs/cloning.md)",
    )
    parser.add_argument(
        "--hidden",
        type=_sizes,
        default=PUBLISHED_HIDDEN,
        metavar="N,N",
        help=f"hidden layer sizes (default: {hidden}, the published net; wider nets follow "
        "fast kicks more closely, docs/cloning.md)",
    )
    parser.add_argument("--epochs", type=int, default=d["epochs"], help=f"most epochs (default: {d['epochs']})")
    parser.add_argument(
        "--target-mae",
        type=float,
        default=d["target_mae_rad"],
        metavar="RAD",
        help=f"stop at this mean absolute joint error [rad] (default: {d['target_mae_rad']}; 0: all epochs)",
    )
    parser.add_argument(
        "--target-max-error",
        type=float,
        default=d["target_max_error_rad"],
        metavar="RAD",
        help="and stop only once the largest absolute joint error over all samples and joints is "
        f"at most this [rad] (default: {d['target_max_error_rad']}; 0: no condition)",
    )
    parser.add_argument(
        "--fast-weight",
        type=float,
        default=d["fast_weight"],
        metavar="W",
        help="loss weight 1 + W·s² per sample, s = its fastest joint step / the speed limit, so "
        f"the swing is fitted closely (default: {d['fast_weight']:g}; 0: all samples alike)",
    )
    parser.add_argument("--lr", type=float, default=d["lr"], help=f"initial Adam learning rate (default: {d['lr']:g})")
    parser.add_argument(
        "--seed", type=int, default=d["seed"], help=f"weight initialisation seed (default: {d['seed']})"
    )
    parser.add_argument(
        "--threads",
        type=int,
        default=d["threads"],
        choices=(1, 2),
        help=f"torch CPU threads (default: {d['threads']}, the fastest for this net)",
    )
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def _stop_reason(figures: dict) -> str:
    """Why training stopped: at the stop bounds, or at the epoch limit with the bounds it missed."""
    mae, top = figures["target_mae_rad"], figures["target_max_error_rad"]
    if mae <= 0:
        return "trained all epochs (--target-mae 0: no stop bounds)"
    if figures["reached_target"]:
        return f"stopped at the stop bounds (mean ≤ {mae} rad, max ≤ {top} rad)"
    missed = []
    if mae > 0 and figures["mae_rad"] > mae:
        missed.append(f"mean {figures['mae_rad']:.5f} > {mae} rad")
    if top > 0 and figures["max_error_rad"] > top:
        missed.append(f"max {figures['max_error_rad']:.4f} > {top} rad")
    if figures["flag_accuracy"] < 1:
        missed.append("the end flag is wrong on some samples")
    if figures.get("speed_ratio") is not None and not missed:
        missed.append("some steps are faster than the speed limit")
    return (
        f"ran to the {figures['epochs']}-epoch limit before the stop bounds ({'; '.join(missed)}); the clone is "
        "written as trained: more --epochs, or looser --target-mae/--target-max-error, to stop at the bounds"
    )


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

    check_output(args.output, (".pt",), "clone checkpoint", "`k2p export CLONE.pt -o OUT.onnx` writes ONNX")
    dataset = load_dataset(args.dataset)
    if (dataset.robot_type == "t1") != (args.robot == "t1"):
        from k2p.motion.errors import ConfigError

        what = (
            "a T1 dataset: add --robot t1"
            if dataset.robot_type == "t1"
            else "a Nao dataset (`k2p dataset --robot t1` makes a T1 one)"
        )
        raise ConfigError(f"{args.dataset} is {what}")
    config = TrainConfig(
        epochs=args.epochs,
        lr=args.lr,
        target_mae_rad=args.target_mae,
        target_max_error_rad=args.target_max_error,
        fast_weight=args.fast_weight,
        seed=args.seed,
    )
    torch.set_num_threads(args.threads)  # the command owns its process; the library never sets it
    with tqdm(
        total=config.epochs, desc="clone", unit="epoch", file=sys.stderr, leave=False, disable=None, mininterval=0.5
    ) as bar:

        def progress(epoch: int, loss: float, mae: float) -> None:
            bar.update(epoch - bar.n)
            bar.set_postfix(mae_rad=f"{mae:.4f}")

        figures = clone_dataset(
            dataset,
            args.output,
            input=args.input,
            config=config,
            targets=args.targets,
            dataset_path=str(args.dataset),
            progress=progress,
            hidden=args.hidden,
        )
    if args.json:
        print(json.dumps(figures, indent=2))
    else:
        print(
            f"{args.output}: {figures['architecture']} ({figures['parameters']} parameters) on the "
            f"{figures['targets_note']}, "
            f"{figures['epochs']} epochs in {figures['wall_s']:.1f} s on {figures['threads']} threads, "
            f"mean |joint error| {figures['mae_rad']:.4f} rad (max {figures['max_error_rad']:.4f}), "
            f"flag right on {100 * figures['flag_accuracy']:.0f} % of samples"
            + (
                f", peak speed {100 * figures['speed_ratio']:.0f} % of the limit"
                if figures["speed_ratio"] is not None
                else ""
            )
            + f", seed {figures['seed']}; {_stop_reason(figures)}"
        )
    return 0
