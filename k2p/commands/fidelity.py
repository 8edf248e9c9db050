"""``k2p fidelity``: the paired experiments in our MuJoCo world and in SimSpark, as one table
(docs/fidelity.md). ``-o DIR`` writes fidelity.json, fidelity.md and fidelity.png."""

from __future__ import annotations

import argparse
import ast
import dataclasses
import sys
import time
from pathlib import Path

from k2p.motion.errors import ConfigError
from k2p.motion.fidelity import MujocoSimulator, run_experiments
from k2p.motion.fidelity import table as T
from k2p.motion.fidelity.kicks import DEFAULT_EXTERNAL, KICK_LABELS, select_kicks
from k2p.motion.fileio import write_atomic
from k2p.motion.world import WorldConfig

from ._warnings import collected, print_warnings

SIM_CHOICES = ("both", "mujoco", "simspark")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--trials", type=int, default=2, help="kicks per shared kick and simulator (default 2)")
    parser.add_argument("--kicks", default="all", help=f"comma-separated kicks, all or none ({', '.join(KICK_LABELS)})")
    parser.add_argument(
        "--keyframes",
        type=Path,
        default=DEFAULT_EXTERNAL,
        help=f"the external keyframe folder (default {DEFAULT_EXTERNAL})",
    )
    parser.add_argument("--sim", choices=SIM_CHOICES, default="both", help="which simulators to run (default both)")
    parser.add_argument(
        "--set",
        dest="settings",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="a WorldConfig field for both simulators' worlds, e.g. --set substeps=4 (repeatable)",
    )
    parser.add_argument("--json", action="store_true", help="print the table as JSON")
    parser.add_argument("-o", "--output", type=Path, default=None, help="write fidelity.json, .md and .png here")


def world_config(settings: list[str]) -> WorldConfig:
    """``FIELD=VALUE`` pairs (Python literals: 8, 0.5, 'elliptic', (0.062, 0.1)) over the defaults."""
    fields = {f.name for f in dataclasses.fields(WorldConfig)}
    kw = {}
    for item in settings:
        name, sep, text = item.partition("=")
        if not sep or name.strip() not in fields:
            raise ConfigError(
                f"--set {item!r}: expected FIELD=VALUE with a WorldConfig field ({', '.join(sorted(fields))})"
            )
        try:
            value = ast.literal_eval(text.strip())
        except (ValueError, SyntaxError):
            value = text.strip()  # a bare word: a string choice such as elliptic
        kw[name.strip()] = value
    try:
        return WorldConfig(**kw)
    except TypeError as exc:
        raise ConfigError(f"--set: {exc}") from None


def _simspark(config: WorldConfig):
    try:
        from k2p.motion.fidelity.simspark_backend import SimSparkSimulator
    except ImportError as exc:
        raise ConfigError(f"the SimSpark backend is not available ({exc}); use --sim mujoco") from exc
    return SimSparkSimulator(config)


def run(args: argparse.Namespace) -> int:
    if args.trials < 1:
        raise ConfigError(f"--trials must be >= 1, got {args.trials}")
    kicks = select_kicks(args.kicks)
    for kick in kicks:
        if not kick.resolve(args.keyframes).is_file():
            raise ConfigError(f"shared kick {kick.label}: {kick.resolve(args.keyframes)} not found (--keyframes)")
    config = world_config(args.settings)
    sims = []
    if args.sim in ("both", "mujoco"):
        sims.append(MujocoSimulator(config))
    if args.sim in ("both", "simspark"):
        sims.append(_simspark(config))
    t0 = time.perf_counter()
    try:
        with collected() as record:  # the team files' clipped targets: printed once, briefly
            figures = run_experiments(
                sims,
                kicks,
                args.trials,
                external=args.keyframes,
                progress=lambda m: print(f"k2p fidelity: {m}", file=sys.stderr),
            )
        print_warnings("fidelity", record)
    finally:
        for sim in sims:
            close = getattr(sim, "close", None)
            if close is not None:
                close()
    wall_s = time.perf_counter() - t0
    extra = {
        "simulators": [s.name for s in sims],
        "trials": args.trials,
        "settings": args.settings,
        "wall_time_s": round(wall_s, 1),
    }
    if args.output is not None:
        args.output.mkdir(parents=True, exist_ok=True)
        write_atomic(args.output / "fidelity.json", T.to_json(figures, extra))
        write_atomic(args.output / "fidelity.md", T.markdown_table(figures))
        write_atomic(args.output / "fidelity.png", T.png(figures))
    if args.json:
        print(T.to_json(figures, extra))
    else:
        print(T.text_table(figures))
        s = T.summary(figures)
        print(f"\n{s['agree']} of {s['compared']} compared figures agree; wall time {wall_s:.1f} s")
    return 0
