"""``k2p bench``: control cycles per second of the kick world (keyframe player) against the
bare ``mj_step`` rate of the same model, and against the league's server in sync mode (when it
is installed), on one thread and on all cores."""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
from pathlib import Path

from k2p.motion.bench import run_bench
from k2p.motion.world import WorldConfig

from ._options import default_of

TRAIN_ROUNDS = 3
"""Rounds of training (the 1-thread world timed between its updates) that ``--train`` runs by
default; the median ratio is reported."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    robot_type, substeps = default_of(WorldConfig, "robot_type"), default_of(WorldConfig, "substeps")
    parser.add_argument("--seconds", type=_positive, default=2.0, help="measuring time per figure, > 0 (default 2)")
    parser.add_argument(
        "--robot-type", type=int, choices=range(5), default=robot_type, help=f"body type 0-4 (default {robot_type})"
    )
    parser.add_argument(
        "--substeps", type=int, default=substeps, help=f"physics substeps per 20 ms cycle (default {substeps})"
    )
    parser.add_argument("--motion", type=Path, default=None, help="keyframe file to play (default: built-in)")
    parser.add_argument("--no-simspark", action="store_true", help="do not measure the league's server")
    parser.add_argument(
        "--train",
        action="store_true",
        help="also measure PPO training samples/s (process sampling on all cores, k2p.finetune)",
    )
    parser.add_argument(
        "--clone",
        type=Path,
        default=None,
        help="with --train: measure the run `k2p finetune CLONE` makes (default: a scratch actor under "
        "white noise, no clone needed)",
    )
    parser.add_argument(
        "--rounds",
        type=_rounds,
        default=None,
        help="with --train: measure the training this many times, each with the 1-thread world timed "
        f"between its updates, and report the median ratio and its range (default {TRAIN_ROUNDS})",
    )
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: the measuring time must be a positive number of seconds")
    return value


def _rounds(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number of rounds") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: at least one round")
    return value


def run(args: argparse.Namespace) -> int:
    config = WorldConfig(robot_type=args.robot_type, substeps=args.substeps)
    motion = None
    if args.motion is not None:
        from k2p.motion.formats import load_motion

        motion = load_motion(args.motion, robot_type=args.robot_type)
    clone = None
    if args.clone is not None:  # read before anything is measured: a wrong file fails at once
        from k2p.imitation.checkpoint import load_checkpoint
        from k2p.motion.errors import ConfigError

        if not args.train:
            raise ConfigError("--clone is the workload of --train; add --train")
        checkpoint = load_checkpoint(args.clone)
        if checkpoint.config.robot_type != config.robot_type:
            robot = checkpoint.config.robot_type
            raise ConfigError(f"{args.clone} is a clone for robot {robot}, not --robot-type {config.robot_type}")
        clone = checkpoint.net
    if args.rounds is not None and not args.train:
        from k2p.motion.errors import ConfigError

        raise ConfigError("--rounds repeats the --train measurement; add --train")
    n_rounds = TRAIN_ROUNDS if args.rounds is None else args.rounds
    workload = f"k2p finetune of {args.clone}" if clone is not None else "a scratch actor"
    cores = os.cpu_count() or 1
    simspark = not args.no_simspark
    if simspark:
        from k2p.motion.errors import ServerError
        from k2p.motion.simspark import find_server

        try:
            find_server()
        except ServerError as exc:
            print(f"k2p bench: SimSpark not measured: {exc}", file=sys.stderr)
            simspark = False
    results = []
    for threads in sorted({1, cores}):
        print(f"k2p bench: measuring on {threads} thread(s) ...", file=sys.stderr)
        results.append(run_bench(config, motion, threads=threads, seconds=args.seconds, simspark=simspark))
    rounds: list[dict[str, float]] = []
    if args.train:
        from k2p.finetune.bench import training_and_world_rates
        from k2p.motion.bench import bench_motion

        for k in range(n_rounds):
            print(
                f"k2p bench: round {k + 1}/{n_rounds}: measuring PPO training ({workload}) on {cores} "
                "worker process(es), the 1-thread world between its updates ...",
                file=sys.stderr,
            )
            train, world = training_and_world_rates(
                config,
                motion or bench_motion(config.robot_type),
                seconds=max(5.0, 3 * args.seconds) if clone is None else max(15.0, 6 * args.seconds),
                workers=cores,
                clone=clone,
            )
            row = {"world_1_thread_cycles_per_s": world, "training_samples_per_s": train, "ratio": train / world}
            rounds.append(row)
    ratios = sorted(r["ratio"] for r in rounds)
    median = statistics.median(ratios) if rounds else None
    if args.json:
        out = {"cores": cores, "results": [r.to_dict() for r in results]}
        if rounds:
            out["training_samples_per_s"] = statistics.median(r["training_samples_per_s"] for r in rounds)
            out["training_vs_1_thread_world"] = median
            out["training_rounds"] = rounds
            out["training_workload"] = "clone" if args.clone is not None else "scratch"
        print(json.dumps(out, indent=2))
        return 0
    for r in results:
        print(
            f"{r.threads} thread(s): world {r.world_cycles_per_s:,.0f} cycles/s "
            f"({r.realtime_factor:.0f}x real time), bare mj_step {r.bare_cycles_per_s:,.0f} cycles/s "
            f"({r.bare_mj_steps_per_s:,.0f} steps/s at {r.substeps} substeps), ratio {r.ratio:.2f}"
        )
        if r.simspark_cycles_per_s is not None:
            print(
                f"{r.threads} thread(s): SimSpark sync mode {r.simspark_cycles_per_s:,.0f} cycles/s through "
                f"SimSparkWorld, bare server {r.simspark_bare_cycles_per_s:,.0f} cycles/s; "
                f"world / SimSpark {r.world_over_simspark:.1f}"
            )
    for k, r in enumerate(rounds):
        print(
            f"round {k + 1}: PPO training ({workload}, {cores} worker processes) {r['training_samples_per_s']:,.0f} "
            f"samples/s, 1-thread world between its updates {r['world_1_thread_cycles_per_s']:,.0f} cycles/s: "
            f"{r['ratio']:.2f}x"
        )
    if rounds:
        spread = f" (range {ratios[0]:.2f}-{ratios[-1]:.2f} over {len(rounds)} rounds)" if len(rounds) > 1 else ""
        print(f"PPO training = {median:.2f}x the 1-thread world rate, median{spread}")
    return 0
