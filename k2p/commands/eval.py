"""``k2p eval SOURCE``: the evaluation protocol (100 kicks by default) on one kick source, in our
MuJoCo kick world or (``--sim simspark``) in the league's server; ``--robot t1`` the Booster T1 in
k2p's T1 world or (``--sim rcssmj``) in RCSSServerMJ's official simulation."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from tqdm import tqdm

from k2p.motion.evaluate import evaluate, prepare

from ._options import (
    SIMS_WITH_T1,
    SOURCE_HELP,
    add_protocol_options,
    add_robot_option,
    add_sim_options,
    add_source_options,
    default_of_evaluate,
    load_kick_source,
    protocol_from,
    robot_kick_source,
    say_balls_inside,
    say_foot,
    world_config_from,
    world_factory_from,
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("source", type=Path, help=f"kick source: {SOURCE_HELP}")
    trials = default_of_evaluate("trials")
    parser.add_argument("--trials", type=int, default=trials, help=f"number of kicks (default {trials})")
    parser.add_argument(
        "--seed", type=int, default=default_of_evaluate("seed"), help="seed of the ball offsets (default %(default)s)"
    )
    add_source_options(parser)
    add_robot_option(parser)
    add_sim_options(parser, SIMS_WITH_T1)
    add_protocol_options(parser)
    parser.add_argument("--workers", type=int, default=0, help="threads (default: all cores)")
    parser.add_argument("--trials-out", action="store_true", help="include every trial in the JSON")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")


def run(args: argparse.Namespace) -> int:
    source = robot_kick_source(args, "eval", load_kick_source(args, "eval"))
    config = world_config_from(args, source.robot_type)
    protocol = protocol_from(args)
    setup = prepare(source.make_policy, protocol)
    say_foot("eval", source.name, setup, protocol)
    say_balls_inside("eval", config, args.trials, args.seed, setup)
    make_world = world_factory_from(args)
    workers = args.workers or (1 if getattr(args, "server", None) is not None else os.cpu_count() or 1)
    with tqdm(total=args.trials, desc=f"eval {source.name}", unit="kick", file=sys.stderr, disable=None) as bar:
        report = evaluate(
            source.make_policy,
            config,
            trials=args.trials,
            seed=args.seed,
            progress=bar.update,
            workers=workers,
            source=source.name,
            protocol=protocol,
            setup=setup,
            make_world=make_world,
        )
    if args.json:
        print(json.dumps(report.to_dict(with_trials=args.trials_out), indent=2))
    else:
        print(report.summary_line())
    return 0
