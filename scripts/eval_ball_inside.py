"""A wide-offset evaluation split by where the ball started: inside the kicking foot or clear of it.

    .venv/bin/k2p eval SOURCE --ball-offset 0.06 --trials-out --json > report.json
    .venv/bin/python scripts/eval_ball_inside.py report.json --ball-offset 0.06

The protocol's ball lies 3 cm (``ball_gap_m``) ahead of the toe plus the trial's offset, so an
offset range wider than that puts some balls inside the foot at the start (``k2p eval`` warns);
the foot pushes them away before the kick (tests/test_world.py). This prints the report's
summary line for each of the two groups of trials, found as ``k2p eval`` finds them (``balls_inside_robot``,
the report's seed and foot, the offset range given; the standing start).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from k2p.finetune.demo.report import report_from_dict
from k2p.motion.errors import FormatError
from k2p.motion.report import KickReport
from k2p.motion.world.ball_start import balls_inside_robot
from k2p.motion.world.config import WorldConfig


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("report", type=Path, help="k2p eval --trials-out --json output")
    parser.add_argument("--ball-offset", type=float, required=True, help="the eval's --ball-offset [m]")
    args = parser.parse_args()
    try:
        report = report_from_dict(json.loads(args.report.read_text()), str(args.report))
    except (FormatError, ValueError) as exc:
        parser.error(str(exc))
    trials = report.results
    widest = max(abs(v) for t in trials for v in t.ball_offset_m)
    if widest > args.ball_offset + 1e-12:
        parser.error(
            f"{args.report}: a trial's ball offset is {widest:.4f} m, wider than --ball-offset {args.ball_offset:g}"
        )
    config = WorldConfig(robot_type=report.robot_type, ball_offset_range_m=args.ball_offset)
    inside = set(balls_inside_robot(config, len(trials), report.seed, report.foot))
    for name, group in (
        ("inside", [t for i, t in enumerate(trials) if i in inside]),
        ("clear", [t for i, t in enumerate(trials) if i not in inside]),
    ):
        if not group:
            print(f"{name}: no trials")
            continue
        part = KickReport.from_results(f"{report.source}, {name}", report.robot_type, report.seed, group, report.foot)
        print(part.summary_line())


if __name__ == "__main__":
    main()
