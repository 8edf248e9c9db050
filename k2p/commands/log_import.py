"""``k2p log-import LOG [--list] [--json] [--team T --unum N] [--kicks-only] -o DIR``: robots, joint
angles and kicks from a SimSpark monitor log (docs/logs.md)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "log", type=Path, help="SimSpark monitor log (sparkmonitor.log, RoboViz recording; plain, .gz or .bz2)"
    )
    parser.add_argument("-o", "--output", type=Path, help="directory for the kicks' keyframe files and datasets")
    parser.add_argument(
        "--list", action="store_true", help="list the robots (side, team, number, body type, frames) and stop"
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.add_argument("--team", help="only robots of this team (name, or left / right)")
    parser.add_argument("--unum", type=int, help="only the robot(s) with this uniform number")
    parser.add_argument("--kicks-only", action="store_true", help="write only the kicks, not every robot's whole track")
    parser.add_argument(
        "--step",
        type=float,
        default=None,
        metavar="S",
        help="log step [s] (default: from the log's game time or full-scene period)",
    )
    parser.add_argument(
        "--before", type=float, default=4.0, metavar="S", help="longest cut before a kick [s] (default 4)"
    )
    parser.add_argument("--after", type=float, default=1.5, metavar="S", help="cut after a kick [s] (default 1.5)")


def run(args: argparse.Namespace) -> int:
    from k2p.motion.errors import ConfigError
    from k2p.motion.logs import ImportOptions, import_log
    from k2p.motion.logs.export import export_log
    from k2p.motion.logs.kicks import KickConfig

    if not args.list and args.output is None:
        raise ConfigError("give -o DIR for the files, or --list to only list the robots")
    side = args.team if args.team in ("left", "right") else None
    team = None if side else args.team
    content = import_log(args.log, ImportOptions(step_s=args.step, side=side, unum=args.unum, team=team))
    for text in content.warnings:
        print(f"k2p log-import: warning: {text}", file=sys.stderr)
    if args.list:
        rows = [r.describe() for r in content.robots]
        if args.json:
            print(json.dumps(rows, indent=2))
        else:
            for r in rows:
                print(
                    f"{r['side']:5s} {r['team'] or '-':12s} #{r['unum']:<2d} type {r['robot_type']} "
                    f"({r['type_source']}) {r['frames']} frames"
                )
            if not rows:
                print(f"{args.log}: no robots")
        return 0
    summary = export_log(
        content, args.output, kicks_only=args.kicks_only, config=KickConfig(before_s=args.before, after_s=args.after)
    )
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(
            f"{args.log}: {summary['frames']} frames every {summary['step_s']:g} s ({summary['step_source']}), "
            f"{len(summary['robots'])} robot(s), {len(summary['kicks'])} kick(s); "
            f"{len(summary['files'])} files in {args.output}"
        )
        for k in summary["kicks"]:
            print(
                f"  kick: {k['side']} #{k['unum']} {k['foot']} foot at {k['time_s']:.2f} s (frame {k['frame']}), "
                f"ball {k['ball_speed_m_s']:.2f} m/s -> {k['files'][0]}"
            )
    return 0
