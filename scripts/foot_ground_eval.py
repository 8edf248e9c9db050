"""The 100-trial evaluation of a kick source with the feet meeting the field where our joints put
them and where the server's are (``WorldConfig.foot_ground``; docs/fidelity.md, "Kicking-toe
clearance").

    .venv/bin/python scripts/foot_ground_eval.py keyframes/k2p_kick_right.kf.toml [--ball-offset 0.02]
"""

from __future__ import annotations

import argparse
import time

from k2p.motion.evaluate import evaluate
from k2p.motion.sources import load_source
from k2p.motion.world import WorldConfig


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("source", help="a kick source (keyframe file, clone, k2p finetune run)")
    p.add_argument("--ball-offset", type=float, default=0.02, help="± ball offset range [m] (default 0.02)")
    p.add_argument("--trials", type=int, default=100)
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args()
    source = load_source(args.source)
    for foot_ground in ("joints", "server"):
        start = time.monotonic()
        config = WorldConfig(
            robot_type=source.robot_type, foot_ground=foot_ground, ball_offset_range_m=args.ball_offset
        )
        report = evaluate(source.make_policy, config, trials=args.trials, workers=args.workers)
        print(f"foot_ground={foot_ground}: {report.summary_line()} ({time.monotonic() - start:.0f} s)")


if __name__ == "__main__":
    main()
