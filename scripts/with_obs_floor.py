"""A copy of a ``k2p finetune`` checkpoint whose observation normaliser has another std floor
(``FinetuneConfig.obs_min_std``), the weights unchanged: to see what the floor does to a kick
trained without it (the ``ball`` observation's height is constant in our world, so without the
floor the server's 0.4 mm difference reaches the policy as about 4 standard units).

    .venv/bin/python scripts/with_obs_floor.py RUN/checkpoint.pt 0.01 floored.pt
    .venv/bin/k2p eval floored.pt --sim simspark --trials 20
"""

from __future__ import annotations

import argparse
import sys

from k2p.finetune.checkpoint import load_checkpoint, save_checkpoint
from k2p.motion.errors import K2PError


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("checkpoint")
    p.add_argument("min_std", type=float, help="the floor [the features' own units]; 0: none")
    p.add_argument("output")
    args = p.parse_args()
    try:
        ckpt = load_checkpoint(args.checkpoint)
        ckpt.config = ckpt.config.with_(obs_min_std=args.min_std)
        save_checkpoint(args.output, ckpt)
    except K2PError as exc:
        print(f"with_obs_floor: {exc}", file=sys.stderr)
        return 2
    print(f"{args.output}: {args.checkpoint} with obs_min_std {args.min_std:g} (the same weights)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
