"""How far the server's kicking foot is from where its joint angles put it, cycle by cycle.

ODE keeps a joint as a constraint corrected one 20 ms step at a time, so a fast leg drifts off its
joints; our MuJoCo joints are exact. For each cycle of one kick (no ball offset) this prints the
server's right-foot body position (the monitor's) and the forward kinematics of the percept's
joint angles on the same torso pose in our model (docs/fidelity.md).

    K2P_SIMSPARK_PREFIX=~/.cache/k2p/simspark-0.7.3 \\
        .venv/bin/python scripts/server_leg_drift.py keyframes/k2p_kick_right.kf.toml [FIRST LAST]
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np

from k2p.motion.evaluate import Protocol, run_trial
from k2p.motion.formats import load_motion
from k2p.motion.player import KeyframePlayer
from k2p.motion.simspark.world import SimSparkWorld
from k2p.motion.world import WorldConfig
from k2p.motion.world.kick_world import KickWorld


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("kick")
    p.add_argument("cycles", type=int, nargs="*", default=[0, 10**6], help="first and last cycle printed")
    args = p.parse_args()
    first, last = (args.cycles + [10**6])[:2]
    server = SimSparkWorld(WorldConfig())
    seen = {}

    def record(obs, _action) -> None:
        seen[obs.step] = (obs, server.snapshot.robot_parts["rfoot"][:3, 3] - server.spot_field)  # type: ignore[union-attr]

    try:
        run_trial(server, KeyframePlayer(load_motion(args.kick)), (0.0, 0.0), Protocol(), on_cycle=record)
    finally:
        server.close()
    ours = KickWorld(WorldConfig())
    ours.reset(seed=0)
    m, d = ours.model, ours.data
    foot = m.body("rfoot").id
    np.set_printoptions(precision=4, suppress=True)
    for n in sorted(k for k in seen if first <= k <= last):
        obs, server_foot = seen[n]
        d.qpos[0:3], d.qpos[3:7] = obs.torso_pos_world, obs.torso_quat_wxyz
        d.qpos[ours._jq] = obs.q_rad
        mujoco.mj_kinematics(m, d)
        gap = d.xpos[foot] - server_foot
        print(
            f"cycle {n:4d}  server foot {server_foot}  kinematics - server {gap}  |{np.linalg.norm(gap) * 100:.1f} cm|"
        )


if __name__ == "__main__":
    main()
