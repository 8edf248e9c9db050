"""``k2p bench``: control cycles per second of the kick world (keyframe player) against the
bare ``mj_step`` rate of the same model, and against the league's server in sync mode (when it
is installed), on one thread and on all cores."""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from k2p.motion.bench import run_bench
from k2p.motion.world import WorldConfig


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--seconds", type=float, default=2.0, help="measuring time per figure (default 2)")
    parser.add_argument("--robot-type", type=int, choices=range(5), default=0, help="body type 0-4")
    parser.add_argument("--substeps", type=int, default=None, help="physics substeps per 20 ms cycle")
    parser.add_argument("--motion", type=Path, default=None, help="keyframe file to play (default: built-in)")
    parser.add_argument("--no-simspark", action="store_true", help="do not measure the league's server")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def run(args: argparse.Namespace) -> int:
    kw = {"robot_type": args.robot_type}
    if args.substeps is not None:
        kw["substeps"] = args.substeps
    config = WorldConfig(**kw)
    motion = None
    if args.motion is not None:
        from k2p.motion.formats import load_motion

        motion = load_motion(args.motion, robot_type=args.robot_type)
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
    if args.json:
        print(json.dumps({"cores": cores, "results": [r.to_dict() for r in results]}, indent=2))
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
    return 0
