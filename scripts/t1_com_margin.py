"""The retargeted T1 kick's CoM over its support foot (docs/t1.md).

    .venv/bin/python scripts/t1_com_margin.py KICK [--params P ...] [--lift-m 0.02]

Retargets the Nao kick to the T1 (``motion.t1.retarget``), then, kinematically over the whole
retargeted path: the CoM's ground projection in the support sole's frame, and its smallest margin
to the edges of the support foot's box (0.223 × 0.100 m) over the samples where the kicking foot
is clearly in the air (its lowest point above ``--lift-m``, 20 mm: when the Nao kick puts its foot
back it hovers a few millimetres above the ground while the CoM moves back, 5-16 mm on the T1).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def main() -> int:
    from k2p.motion.formats import load_motion
    from k2p.motion.interpolate import interpolate
    from k2p.motion.retarget import support_world
    from k2p.motion.t1.model import FOOT_GEOMS, mujoco_robot, t1_adapter
    from k2p.motion.t1.retarget import retarget_trajectory_to_t1

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("kick", type=Path)
    parser.add_argument("--params", nargs="*", type=Path, default=[])
    parser.add_argument("--lift-m", type=float, default=0.02)
    args = parser.parse_args()
    trajectory, report = retarget_trajectory_to_t1(interpolate(load_motion(args.kick, params=args.params)))
    world = support_world(t1_adapter(), trajectory.q_rad, report.support_foot)
    kick = "left" if report.support_foot == "right" else "right"
    lifted = world.contact_points_m[kick][..., 2].min(axis=1) > args.lift_m
    half = mujoco_robot().geom(FOOT_GEOMS[report.support_foot]).size[:2]
    com = world.com_m[:, :2]
    margin = np.minimum(half[0] - np.abs(com[:, 0]), half[1] - np.abs(com[:, 1]))
    print(
        json.dumps(
            {
                "support_foot": report.support_foot,
                "single_support_samples": int(lifted.sum()),
                "com_x_range_m": [round(float(com[lifted, 0].min()), 4), round(float(com[lifted, 0].max()), 4)],
                "com_y_range_m": [round(float(com[lifted, 1].min()), 4), round(float(com[lifted, 1].max()), 4)],
                "min_margin_to_foot_edge_m": round(float(margin[lifted].min()), 4),
            }
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
