"""``k2p agent --server HOST:PORT --team NAME --unum N SOURCE``: a T1 client of RCSSServerMJ that
beams behind the ball, waits, kicks (a T1 kick file, or a Nao keyframe file retargeted to the
T1), and reports the ball's travel as its vision saw it."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ._options import SOURCE_HELP, add_source_options, load_kick_source, note, robot_kick_source


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("source", type=Path, help=f"kick source: {SOURCE_HELP} (a Nao kick is retargeted to the T1)")
    parser.add_argument("--server", required=True, metavar="HOST:PORT", help="the server's agent port (rcssservermj)")
    parser.add_argument("--team", required=True, help="team name")
    parser.add_argument("--unum", type=int, required=True, help="uniform (player) number")
    add_source_options(parser)
    parser.add_argument("--json", action="store_true", help="print the result as JSON")


def run(args: argparse.Namespace) -> int:
    from k2p.motion.errors import ConfigError
    from k2p.motion.t1.agent import T1Agent

    host, _, port = args.server.rpartition(":")
    if not host or not port.isdigit():
        raise ConfigError(f"--server {args.server!r}: expected HOST:PORT")
    args.robot = "t1"
    source = robot_kick_source(args, "agent", load_kick_source(args, "agent"))
    result = T1Agent(host, int(port), args.team, args.unum, source.make_policy).run()
    moved = result.ball_moved_m()
    if args.json:
        print(json.dumps({"cycles": result.cycles, "ball_sightings": len(result.ball_seen), "ball_moved_m": moved}))
    else:
        note("agent", f"{result.cycles} cycles, ball seen {len(result.ball_seen)} times, moved {moved:.2f} m")
    return 0
