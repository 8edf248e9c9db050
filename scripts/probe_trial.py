"""One trial of any kick source (a keyframe file, a clone, a ``k2p finetune`` checkpoint) in our
kick world and in the league's server, side by side, cycle by cycle: the torso's pitch and roll,
the kicking foot's centre and lowest corner, the ball, and the kicking leg's joints around the first ball contact
(docs/finetune.md, "Why a long-trained kick falls in the server").

    K2P_SIMSPARK_PREFIX=~/.cache/k2p/simspark-0.7.3 \\
        .venv/bin/python scripts/probe_trial.py RUN/checkpoint.pt [--offset X Y] [--every 10]
"""

from __future__ import annotations

import argparse
import math

import numpy as np
import torch

import k2p.finetune.sources  # noqa: F401 (registers the fine-tuned kick kind)
from k2p.motion.evaluate import Protocol, run_trial
from k2p.motion.sources import load_source
from k2p.motion.world import WorldConfig

KICK_LEG = ("rlj3", "rlj4", "rlj5")  # hip pitch, knee, ankle pitch


def pitch_roll_deg(q_wxyz: np.ndarray) -> tuple[float, float]:
    """The torso's z axis tilted forward (pitch) and to the left (roll), in degrees."""
    w, x, y, z = q_wxyz
    zx, zy, zz = 2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)
    return math.degrees(math.atan2(zx, zz)), math.degrees(math.atan2(-zy, zz))


def _world(sim: str, config: WorldConfig):
    """The world and a function of its kicking foot: (centre x, y, z, lowest corner z, and here
    the lowest corner of the server's foot as the ball contact put it at this cycle's start) [m]."""
    if sim == "mujoco":
        from k2p.motion.world.foot_ground import foot_colliders
        from k2p.motion.world.kick_world import KickWorld
        from k2p.motion.world.placement import box_corners, lowest_point_z

        world = KickWorld(config)
        m, d = world.model, world.data
        if world.ball_contact is not None and world.ball_contact.pose is not None:
            world.ball_contact.record_poses(foot_colliders(m))
        g = m.geom("rfoot_geom").id
        i = int(np.flatnonzero(foot_colliders(m) == g)[0])

        def foot_here() -> np.ndarray:
            contact = world.ball_contact
            posed = np.nan
            if contact is not None and len(contact.posed_geoms):
                rot = contact.posed_xmat[i].reshape(3, 3)
                posed = float(box_corners(contact.posed_xpos[i], rot, m.geom_size[g])[:, 2].min())
            return np.append(d.geom_xpos[g], [lowest_point_z(m, d, g), posed])

        return world, foot_here
    from k2p.motion.simspark.frames import box_corners_world
    from k2p.motion.simspark.world import SimSparkWorld, sole_sizes

    world = SimSparkWorld(config)
    size = sole_sizes(config.robot_type)["rfoot"]

    def foot_simspark() -> np.ndarray:
        part = world.snapshot.robot_parts["rfoot"]  # the spot's z is 0: heights are the field's
        return np.append(part[:3, 3] - world.spot_field, box_corners_world(part, size)[:, 2].min())

    return world, foot_simspark


def trial(sim: str, source, offset: tuple[float, float], foot_ground: str = "joints"):
    config = WorldConfig(robot_type=source.robot_type, foot_ground=foot_ground if sim == "mujoco" else "joints")
    world, foot = _world(sim, config)
    rows: list[dict] = []

    def record(obs, _action) -> None:
        rows.append(
            {
                "q": obs.q_rad.copy(),
                "tilt": pitch_roll_deg(obs.torso_quat_wxyz),
                "foot": foot(),
                "ball": obs.ball_pos_world.copy(),
            }
        )

    try:
        result = run_trial(world, source.make_policy(), offset, Protocol(), on_cycle=record)
        names = list(world.joint_names)
    finally:
        close = getattr(world, "close", None)
        if close is not None:
            close()
    return result, rows, names


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("kick", help="a kick source file (or a k2p finetune run folder)")
    p.add_argument("--offset", type=float, nargs=2, default=(0.0, 0.0), metavar=("X", "Y"), help="ball offset [m]")
    p.add_argument("--every", type=int, default=10, help="cycles between rows of the overview")
    p.add_argument(
        "--foot-ground", choices=("joints", "server"), default="joints", help="our world's WorldConfig.foot_ground"
    )
    args = p.parse_args()
    torch.set_num_threads(1)  # torch's idle threads spin and starve the server on a 2-core machine
    source = load_source(args.kick)
    runs = {}
    for sim in ("mujoco", "simspark"):
        result, rows, names = trial(sim, source, tuple(args.offset), args.foot_ground)
        runs[sim] = rows
        print(f"{sim:8s}: distance {result.distance_m:.2f} m, lateral {result.lateral_m:+.2f} m, fell {result.fell}")
    ours, server = runs["mujoco"], runs["simspark"]
    n = min(len(ours), len(server))
    print("cycle | pitch, roll here | in the server | foot z here / server | ball x here / server | max |dq|")
    for k in range(0, n, args.every):
        dq = np.abs(ours[k]["q"] - server[k]["q"])
        j = int(dq.argmax())
        print(
            f"{k:5d} | {ours[k]['tilt'][0]:6.1f} {ours[k]['tilt'][1]:6.1f} | {server[k]['tilt'][0]:6.1f} "
            f"{server[k]['tilt'][1]:6.1f} | {ours[k]['foot'][2]:.3f} {server[k]['foot'][2]:.3f} | "
            f"{ours[k]['ball'][0]:.3f} {server[k]['ball'][0]:.3f} | {dq[j]:.3f} {names[j]}"
        )

    def first_touch(rows: list[dict]) -> int:
        moved = [k for k, r in enumerate(rows) if abs(r["ball"][0] - rows[0]["ball"][0]) > 1e-3]
        return moved[0] if moved else len(rows) - 1

    touch = (first_touch(ours), first_touch(server))
    print(f"first ball motion: cycle {touch[0]} here, {touch[1]} in the server")
    leg = [names.index(j) for j in KICK_LEG]
    print(
        "cycle | hip, knee, ankle pitch here [rad] | server | foot centre x, z, lowest corner z, "
        "the server's as predicted here [m] | server | pitch"
    )
    for k in range(max(0, min(touch) - 8), min(n - 1, max(touch) + 3)):
        o, s = ours[k], server[k]
        predicted = ours[k + 1]["foot"][4]  # the pose the next cycle starts from: the server's after this one
        print(
            f"{k:5d} | {np.array2string(o['q'][leg], precision=3)} | {np.array2string(s['q'][leg], precision=3)} | "
            f"{o['foot'][0]:+.3f} {o['foot'][2]:.3f} {o['foot'][3]:+.3f} {predicted:+.3f} | "
            f"{s['foot'][0]:+.3f} {s['foot'][2]:.3f} {s['foot'][3]:+.3f} | "
            f"{o['tilt'][0]:5.1f} {s['tilt'][0]:5.1f}"
        )


if __name__ == "__main__":
    main()
