"""``k2p eval SOURCE``: the evaluation protocol (100 kicks by default) on one kick source, in our
MuJoCo kick world or (``--sim simspark``) in the league's server."""

from __future__ import annotations

import argparse
import functools
import json
import os
import sys
from pathlib import Path

from tqdm import tqdm

from k2p.motion.evaluate import evaluate
from k2p.motion.world import KickWorld, WorldConfig
from k2p.sources import load_source

from ._warnings import call_collecting, print_warnings


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("source", type=Path, help="kick source: a keyframe file (any format k2p reads)")
    parser.add_argument("--trials", type=int, default=100, help="number of kicks (default 100)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the ball offsets (default 0)")
    parser.add_argument("--params", nargs="+", type=Path, default=[], help="UT parameter files, applied in order")
    parser.add_argument("--skill", help="UT skill to play (default: the first in the file)")
    parser.add_argument("--robot-type", type=int, choices=range(5), help="body type 0-4 (default: the file's)")
    parser.add_argument("--workers", type=int, default=0, help="threads (default: all cores)")
    parser.add_argument("--ball-offset", type=float, default=None,
                        help="random ball offset range ± metres in x and y (default 0.02)")
    parser.add_argument("--trials-out", action="store_true", help="include every trial in the JSON")
    parser.add_argument("--strict", action="store_true", help="targets outside a joint range are an error, not clipped with a warning")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("--sim", choices=("mujoco", "simspark"), default="mujoco",
                        help="simulator: our MuJoCo kick world (default) or the league's server rcssserver3d")
    parser.add_argument("--server", metavar="HOST[:PORT]",
                        help="--sim simspark: a running server's agent port (default: start one local server per worker)")
    parser.add_argument("--monitor-port", type=int, default=None,
                        help="--sim simspark --server: the server's monitor port (default 3200)")


def run(args: argparse.Namespace) -> int:
    (name, make_policy, robot_type), record = call_collecting(lambda: load_source(
        args.source, args.robot_type, params=tuple(args.params), skill=args.skill, strict=args.strict))
    print_warnings("eval", record)
    kw = {"robot_type": robot_type}
    if args.ball_offset is not None:
        kw["ball_offset_range_m"] = args.ball_offset
    config = WorldConfig(**kw)
    workers = args.workers or os.cpu_count() or 1
    make_world = _world_factory(args)
    if args.server is not None:
        workers = args.workers or 1
    with tqdm(total=args.trials, desc=f"eval {name}", unit="kick", file=sys.stderr, disable=None) as bar:
        report = evaluate(make_policy, config, trials=args.trials, seed=args.seed, progress=bar.update,
                          workers=workers, source=name, make_world=make_world)
    if args.json:
        print(json.dumps(report.to_dict(with_trials=args.trials_out), indent=2))
    else:
        print(report.summary_line())
    return 0


def _world_factory(args: argparse.Namespace):
    from k2p.motion.errors import ConfigError

    if args.sim == "mujoco":
        if args.server is not None or args.monitor_port is not None:
            raise ConfigError("--server and --monitor-port need --sim simspark")
        return KickWorld
    from k2p.motion.simspark import ServerAddress, SimSparkWorld

    if args.server is None:
        if args.monitor_port is not None:
            raise ConfigError("--monitor-port needs --server (a local server picks its own ports)")
        return SimSparkWorld  # one local server per worker
    if args.workers > 1:
        raise ConfigError("--server drives one robot in one server: use --workers 1, or leave out --server")
    return functools.partial(SimSparkWorld, server=ServerAddress.parse(args.server, args.monitor_port))
