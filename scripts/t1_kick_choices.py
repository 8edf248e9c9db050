"""The choices of the T1 kick, measured: CoM forward offset, time scale and gains (docs/t1.md).

    .venv/bin/python scripts/t1_kick_choices.py KICK [--params P ...] [--trials 12]
        [--offsets 0 -0.01 -0.025 -0.04] [--time-scales 1.0 1.2 1.3 1.4 1.5]
        [--com-mode stance|source] [--leg-gains KP KD] [--ankle-gains KP KD]

Retargets the Nao kick to the T1 for every (CoM forward offset, time scale) and evaluates it under
the protocol in k2p's T1 world (seed 0); the gains replace the table's for every leg joint
(``--leg-gains``) and ankle joint (``--ankle-gains``). One JSON line per setting.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def main() -> int:
    from k2p.motion.evaluate import evaluate
    from k2p.motion.formats import load_motion
    from k2p.motion.retarget import RetargetConfig
    from k2p.motion.sources import keyframe_source
    from k2p.motion.t1.retarget import retarget_to_t1
    from k2p.motion.t1.sim import T1WorldConfig
    from k2p.motion.t1.world import T1KickWorld

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("kick", type=Path)
    parser.add_argument("--params", nargs="*", type=Path, default=[])
    parser.add_argument("--trials", type=int, default=12)
    parser.add_argument("--offsets", nargs="+", type=float, default=[0.0, -0.01, -0.025, -0.04])
    parser.add_argument("--time-scales", nargs="+", type=float, default=[1.0, 1.2, 1.3, 1.4, 1.5])
    parser.add_argument("--com-mode", choices=("stance", "source"), default="stance")
    parser.add_argument("--leg-gains", nargs=2, type=float, metavar=("KP", "KD"))
    parser.add_argument("--ankle-gains", nargs=2, type=float, metavar=("KP", "KD"))
    args = parser.parse_args()
    motion = load_motion(args.kick, params=args.params)

    class World(T1KickWorld):
        def __init__(self, config=None) -> None:
            super().__init__(config)
            legs = np.array([n[1:3] == "le" for n in self.joint_names])
            ankles = legs & np.array([n[-1] in "56" for n in self.joint_names])
            if args.leg_gains:
                self.kp[legs], self.kd[legs] = args.leg_gains
            if args.ankle_gains:
                self.kp[ankles], self.kd[ankles] = args.ankle_gains

    offsets = args.offsets if args.com_mode == "stance" else [0.0]
    for offset in offsets:
        config = RetargetConfig(com_mode=args.com_mode, com_forward_offset_m=offset)
        for scale in args.time_scales:
            kick = retarget_to_t1(motion, config, time_scale=scale)
            report = evaluate(
                keyframe_source(kick.motion), T1WorldConfig(), trials=args.trials, seed=0, make_world=World, workers=2
            )
            row = {"com_mode": args.com_mode, "com_forward_offset_m": offset, "time_scale": scale}
            row.update({k: round(getattr(report, k), 3) for k in ("accuracy", "distance_mean_m", "fall_rate")})
            print(json.dumps(row), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
