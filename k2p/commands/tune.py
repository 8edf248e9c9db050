"""``k2p tune KEYFRAME``: search a keyframe kick's parameters (UT ``$kick_*`` values, or frame
target offsets and durations) with simulated annealing, differential evolution or CMA-ES."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from tqdm import tqdm

from k2p.finetune.search.evaluator import SIMULATORS, TrialRunner
from k2p.finetune.search.fitness import FitnessConfig
from k2p.finetune.search.optimizers import OPTIMIZERS, OptimizerConfig
from k2p.finetune.search.space import space_for
from k2p.finetune.search.tune import tune
from k2p.motion.errors import ConfigError
from k2p.motion.world import WorldConfig

from ._options import add_source_options, source_options
from ._warnings import call_collecting, print_warnings


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("source", type=Path, help="keyframe file: a UT .skl (with --params) or any format k2p reads")
    add_source_options(parser)
    parser.add_argument(
        "--search",
        nargs="+",
        default=[],
        metavar="NAME[=LOW:HIGH]",
        help="parameters to search: UT names (kick_p1 ...; default: every $name the skill uses) "
        "or F.JOINT / F.duration_s for frame F of other files (docs/search.md)",
    )
    parser.add_argument(
        "--optimizer",
        choices=OPTIMIZERS,
        default="cma",
        help="sa: scipy dual annealing, ga: scipy differential evolution, cma: pycma CMA-ES (default)",
    )
    parser.add_argument("--budget", type=int, default=100, help="candidate evaluations (default 100)")
    parser.add_argument("--trials-per-eval", type=int, default=5, help="protocol kicks per candidate (default 5)")
    parser.add_argument(
        "--trial-seed", type=int, default=1000, help="seed of the candidates' ball offsets (default 1000)"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the optimiser (default 0)")
    parser.add_argument(
        "--popsize", type=int, default=0, help="candidates per generation, ga and cma (default 4+3 ln n)"
    )
    parser.add_argument(
        "--failure-penalty", type=float, default=5.0, help="score of a failed kick, −P metres (default 5)"
    )
    parser.add_argument("--std-weight", type=float, default=0.5, help="λ: fitness = mean − λ·std (default 0.5)")
    parser.add_argument(
        "--lateral-weight", type=float, default=0.5, help="κ: score = distance − κ·|lateral| (default 0.5)"
    )
    parser.add_argument("--ball-offset", type=float, default=None, help="random ball offset ± metres (default 0.02)")
    parser.add_argument("--workers", type=int, default=0, help="worker processes (default: all cores)")
    parser.add_argument(
        "--sim",
        choices=SIMULATORS,
        default="mujoco",
        help="simulator: our MuJoCo kick world (default) or rcssserver3d (a local server per worker)",
    )
    parser.add_argument("--resume", action="store_true", help="continue the run whose history is OUT.history.json")
    parser.add_argument(
        "-o",
        "--out",
        type=Path,
        required=True,
        help="best parameters: a UT parameter file for a .skl, else a keyframe file",
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def run(args: argparse.Namespace) -> int:
    space, record = call_collecting(lambda: space_for(args.source, tuple(args.search), source_options(args)))
    print_warnings("tune", record)
    if args.workers < 0:
        raise ConfigError(f"--workers must be >= 0, got {args.workers}")
    kw = {"robot_type": space.describe()["robot_type"]}
    if args.ball_offset is not None:
        kw["ball_offset_range_m"] = args.ball_offset
    fitness_config = FitnessConfig(
        trials=args.trials_per_eval,
        trial_seed=args.trial_seed,
        failure_penalty_m=args.failure_penalty,
        std_weight=args.std_weight,
        lateral_weight=args.lateral_weight,
    )
    optimizer = OptimizerConfig(args.optimizer, args.budget, args.seed, args.popsize)
    history = Path(f"{args.out}.history.json")
    workers = args.workers or os.cpu_count() or 1
    with (
        TrialRunner(
            WorldConfig(**kw), sim=args.sim, trials=fitness_config.trials, trial_seed=args.trial_seed, workers=workers
        ) as runner,
        tqdm(total=args.budget + 1, desc=f"tune {args.optimizer}", unit="cand", file=sys.stderr, disable=None) as bar,
    ):

        def progress(n: int, best: dict) -> None:
            bar.update(n)
            bar.set_postfix(best=f"{best['fitness']['value']:.3f}", dist=f"{best['fitness']['distance_mean_m']:.2f}m")

        result = tune(
            space, fitness_config, optimizer, runner, history, args.out, resume=args.resume, progress=progress
        )
    summary = {
        "out": str(args.out),
        "history": str(history),
        "optimizer": args.optimizer,
        "budget": args.budget,
        "evaluations": result.evaluations,
        "replayed": result.replayed,
        "wall_s": round(result.wall_s, 1),
        "base": {"values": result.base["values"], **result.base["fitness"]},
        "best": {"i": result.best["i"], "values": result.best["values"], **result.best["fitness"]},
    }
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        b, t = summary["base"], summary["best"]
        print(f"base: fitness {b['value']:.3f}, distance {b['distance_mean_m']:.2f} m, {b['failures']} failures")
        print(
            f"best: fitness {t['value']:.3f}, distance {t['distance_mean_m']:.2f} m, {t['failures']} failures "
            f"(evaluation {t['i']} of {result.evaluations}; {result.wall_s:.0f} s)"
        )
        print(f"wrote {args.out} and {history}")
    return 0
