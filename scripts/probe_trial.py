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
    if sim == "mujoco":
        from k2p.motion.world.kick_world import KickWorld

        world = KickWorld(config)
        g = world.model.geom("rfoot_geom").id  # the foot's box, half sizes in geom_size

        def foot_mujoco() -> np.ndarray:
            d = world.data
            corners = box_corners(d.geom_xpos[g], d.geom_xmat[g].reshape(3, 3), world.model.geom_size[g])
            return np.append(d.geom_xpos[g], corners[:, 2].min())

        return world, foot_mujoco
    from k2p.motion.simspark.world import SimSparkWorld, sole_sizes

    world = SimSparkWorld(config)
    half = np.asarray(sole_sizes(config.robot_type)["rfoot"]) / 2  # the server's frame: y along the foot

    def foot_simspark() -> np.ndarray:
        part = world.snapshot.robot_parts["rfoot"]
        centre = part[:3, 3] - world.spot_field
        return np.append(centre, box_corners(centre, part[:3, :3], half)[:, 2].min())

    return world, foot_simspark


def box_corners(centre: np.ndarray, rotation: np.ndarray, half: np.ndarray) -> np.ndarray:
    """The 8 corners (8, 3) of a box, half sizes ``half`` in its own frame, at ``centre``, turned by ``rotation``."""
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
    return centre + (signs * half) @ rotation.T


def trial(sim: str, source, offset: tuple[float, float]):
    world, foot = _world(sim, WorldConfig(robot_type=source.robot_type))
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
    args = p.parse_args()
    torch.set_num_threads(1)  # torch's idle threads spin and starve the server on a 2-core machine
    source = load_source(args.kick)
    runs = {}
    for sim in ("mujoco", "simspark"):
        result, rows, names = trial(sim, source, tuple(args.offset))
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
    print("cycle | hip, knee, ankle pitch here [rad] | server | foot centre x, z, lowest corner z [m] | server | pitch")
    for k in range(max(0, min(touch) - 8), min(n, max(touch) + 3)):
        o, s = ours[k], server[k]
        print(
            f"{k:5d} | {np.array2string(o['q'][leg], precision=3)} | {np.array2string(s['q'][leg], precision=3)} | "
            f"{o['foot'][0]:+.3f} {o['foot'][2]:.3f} {o['foot'][3]:+.3f} | {s['foot'][0]:+.3f} {s['foot'][2]:.3f} "
            f"{s['foot'][3]:+.3f} | "
            f"{o['tilt'][0]:5.1f} {s['tilt'][0]:5.1f}"
        )


if __name__ == "__main__":
    main()
