"""``k2p kick-table``: kick look-up tables (docs/search.md).

k2p kick-table SOURCE... --grid strength=LO:HI:N,offset=LO:HI:N,angle=LO:HI -o table.npz
k2p kick-table query table.npz --target X Y [--lob]
k2p kick-table misses table.npz [--targets 100] [--seed 0]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from pathlib import Path

from tqdm import tqdm

from k2p.finetune.search.evaluator import SIMULATORS, TrialRunner
from k2p.finetune.search.misses import measure_misses, random_targets
from k2p.finetune.search.query import TableQuery
from k2p.finetune.search.table import GridSpec, KickTable, build_table
from k2p.finetune.search.variants import parse_frames
from k2p.motion.errors import ConfigError
from k2p.motion.sources import SourceOptions, load_keyframes
from k2p.motion.world import WorldConfig

from ._options import add_source_options, source_options
from ._warnings import call_collecting, print_warnings

ACTIONS = ("query", "misses")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    parser.epilog = __doc__.split("\n\n", 1)[1]
    parser.add_argument(
        "items",
        nargs="+",
        metavar="SOURCE|query|misses",
        help="keyframe files to build a table of, or 'query TABLE' / 'misses TABLE'",
    )
    parser.add_argument("--grid", help="build: strength=LO:HI:N,offset=LO:HI:N (metres),angle=LO:HI (degrees)")
    parser.add_argument("-o", "--out", type=Path, help="build: the table (.npz)")
    add_source_options(parser)
    parser.add_argument(
        "--kick-frames",
        metavar="F[-G]",
        help="build: the kick phase whose excursions strength scales, frames from 1 (default: the "
        "frame that moves the kicking leg the most); the same for every source",
    )
    parser.add_argument("--trials", type=int, default=3, help="build: protocol kicks per grid point (default 3)")
    parser.add_argument(
        "--seed",
        type=int,
        default=0,
        help="seed of the ball offsets (build) and of the random targets (misses) (default 0)",
    )
    parser.add_argument(
        "--ball-offset",
        type=float,
        default=None,
        help="random ball offset ± metres (build: default 0.02; misses: default the table's)",
    )
    parser.add_argument("--sim", choices=SIMULATORS, default="mujoco", help="simulator (default mujoco)")
    parser.add_argument("--workers", type=int, default=0, help="worker processes (default: all cores)")
    parser.add_argument(
        "--target",
        nargs=2,
        type=float,
        metavar=("X", "Y"),
        help="query: where the ball should stop, metres from its start (x = the target frame's axis)",
    )
    parser.add_argument("--lob", action="store_true", help="query, misses: the highest ball among the near choices")
    parser.add_argument("--targets", type=int, default=100, help="misses: random targets (default 100)")
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def run(args: argparse.Namespace) -> int:
    if args.workers < 0:
        raise ConfigError(f"--workers must be >= 0, got {args.workers}")
    action = args.items[0] if args.items[0] in ACTIONS else "build"
    if action != "build" and len(args.items) != 2:
        raise ConfigError(f"kick-table {action}: expected one table file, got {len(args.items) - 1}")
    return {"build": _build, "query": _query, "misses": _misses}[action](args)


def _runner(
    args: argparse.Namespace, robot_type: int, trials: int, seed: int, world: dict | None = None
) -> TrialRunner:
    kw = dict(world or {})
    kw["robot_type"] = robot_type
    if args.ball_offset is not None:
        kw["ball_offset_range_m"] = args.ball_offset
    if world is not None:
        kw = {k: tuple(v) if isinstance(v, list) else v for k, v in kw.items()}
    return TrialRunner(
        WorldConfig(**kw), sim=args.sim, trials=trials, trial_seed=seed, workers=args.workers or os.cpu_count() or 1
    )


def _source_files(args: argparse.Namespace) -> list[dict]:
    """Per source of a build, how it is read (kept in the table's header, so ``misses`` reads it
    the same way): --from, --robot-type and --strict for every source, --params and --skill for
    the UT skill files among them."""
    options = source_options(args)
    files = []
    for p in args.items:
        ut = options.fmt == "ut" or (options.fmt is None and p.lower().endswith(".skl"))
        files.append(
            {
                "path": p,
                "fmt": options.fmt,
                "robot_type": options.robot_type,
                "strict": options.strict,
                "params": [str(x) for x in options.params] if ut else [],
                "skill": options.skill if ut else None,
            }
        )
    return files


def _load_sources(files: list[dict]) -> list:
    """The motions of a table's sources (a header without fmt, robot_type or strict: the file's own)."""
    return [
        load_keyframes(
            f["path"],
            SourceOptions(f.get("fmt"), f.get("robot_type"), tuple(f["params"]), f["skill"], f.get("strict", False)),
        )
        for f in files
    ]


def _build(args: argparse.Namespace) -> int:
    if args.grid is None or args.out is None:
        raise ConfigError("kick-table: building a table needs --grid SPEC and -o TABLE.npz")
    grid = GridSpec.parse(args.grid)
    files = _source_files(args)
    motions, record = call_collecting(lambda: _load_sources(files))
    print_warnings("kick-table", record)
    types = {m.robot_type for m in motions}
    if len(types) != 1:
        raise ConfigError(
            f"kick-table: the sources are for different robot types ({sorted(types)}); one table per type"
        )
    phases = [parse_frames(args.kick_frames, len(m.frames)) for m in motions] if args.kick_frames else None
    n = len(motions) * len(grid.strength) * len(grid.offset_m) * args.trials
    with (
        _runner(args, types.pop(), args.trials, args.seed) as runner,
        tqdm(total=n, desc="kick-table", unit="kick", file=sys.stderr, disable=None) as bar,
    ):
        table = build_table(
            list(zip(args.items, motions, strict=True)),
            grid,
            runner,
            bar.update,
            header={"source_files": files, "grid": args.grid, "seed": args.seed},
            kick_frames=phases,
        )
    table.save(args.out)
    ok = int((table.success >= 1).sum())
    print(
        f"wrote {args.out}: {len(motions)} source(s) × {len(grid.strength)} strengths × {len(grid.offset_m)} offsets, "
        f"{args.trials} kicks each; {ok} of {table.success.size} grid points succeeded in every kick; rest x "
        f"{table.rest_xy_m[..., 0].min():.2f} … {table.rest_xy_m[..., 0].max():.2f} m"
    )
    return 0


def _query(args: argparse.Namespace) -> int:
    if args.target is None:
        raise ConfigError("kick-table query: needs --target X Y")
    choice = TableQuery(KickTable.load(Path(args.items[1]))).query(tuple(args.target), lob=args.lob)
    if args.json:
        print(json.dumps(choice.to_dict(), indent=2))
    else:
        c = choice.to_dict()
        print(
            f"{c['source']}: strength {c['strength']:.3f}, offset {c['offset_m']:+.3f} m, angle "
            f"{c['angle_deg']:+.1f}°; predicted rest ({c['predicted_rest_xy_m'][0]:.2f}, "
            f"{c['predicted_rest_xy_m'][1]:.2f}) m, miss {c['predicted_miss_m']:.3f} m, "
            f"ball height {c['height_m']:.2f} m"
        )
    return 0


def _misses(args: argparse.Namespace) -> int:
    table = KickTable.load(Path(args.items[1]))
    query = TableQuery(table)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # said when the table was built
        motions = _load_sources(table.header["source_files"])
    targets = random_targets(query, args.targets, args.seed)
    world = {k: v for k, v in table.header["world"].items() if k != "robot_type"}
    args.sim = table.header.get("sim", args.sim)
    with (
        _runner(args, motions[0].robot_type, args.targets, args.seed + 1, world) as runner,
        tqdm(total=args.targets, desc="kick-table misses", unit="kick", file=sys.stderr, disable=None) as bar,
    ):
        report = measure_misses(query, motions, runner, targets, lob=args.lob, progress=bar.update)
    if args.json:
        print(json.dumps(report.to_dict(with_rows=True), indent=2))
    else:
        print(
            f"{report.targets} random targets: miss median {report.median_m:.3f} m, mean {report.mean_m:.3f} m, "
            f"90 % {report.p90_m:.3f} m, max {report.max_m:.3f} m (table's own prediction: median "
            f"{report.predicted_median_m:.3f} m)"
        )
    return 0
