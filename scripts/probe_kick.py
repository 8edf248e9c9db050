"""One shared kick of ``k2p fidelity``, cycle by cycle, in either simulator: where the feet, the
torso and the ball are around the first ball contact (the check behind docs/simulation.md's
timestep and ball–robot contact rows, and docs/fidelity.md's joint lead: the kick leg's angles in
the cycles before the contact).

    .venv/bin/python scripts/probe_kick.py "UT t0" --sim mujoco
    .venv/bin/python scripts/probe_kick.py "UT t0" --sim simspark   # K2P_SIMSPARK_PREFIX set
    .venv/bin/python scripts/probe_kick.py "UT t0" --set torque_cap_rule=cycle   # a WorldConfig field changed
"""

from __future__ import annotations

import argparse
from dataclasses import replace

import numpy as np

from k2p.commands.fidelity import world_config
from k2p.motion.evaluate import Protocol, run_trial
from k2p.motion.fidelity.kicks import DEFAULT_EXTERNAL, SHARED_KICKS
from k2p.motion.world.config import WorldConfig


def _mujoco(config: WorldConfig):
    from k2p.motion.world.kick_world import KickWorld

    world = KickWorld(config)
    m, d = world.model, world.data
    ids = {name: m.body(name).id for name in ("lfoot", "rfoot")}
    return world, lambda: {name: (d.xpos[i].copy(), d.xmat[i].reshape(3, 3).copy()) for name, i in ids.items()}


def _simspark(config: WorldConfig):
    from k2p.motion.simspark.frames import body_rotation_ours
    from k2p.motion.simspark.world import SimSparkWorld

    world = SimSparkWorld(config)

    def feet():
        parts = world.snapshot.robot_parts  # type: ignore[union-attr]
        return {n: (parts[n][:3, 3] - world.spot_field, body_rotation_ours(parts[n])) for n in ("lfoot", "rfoot")}

    return world, feet


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("kick", choices=[k.label for k in SHARED_KICKS])
    p.add_argument("--sim", choices=("mujoco", "simspark"), default="mujoco")
    p.add_argument("--offset", type=float, nargs=2, default=(0.0, 0.0), metavar=("X", "Y"))
    p.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE", help="a WorldConfig field (repeatable)")
    args = p.parse_args()
    kick = next(k for k in SHARED_KICKS if k.label == args.kick)
    config = replace(world_config(args.set), robot_type=kick.robot_type)
    world, feet = (_mujoco if args.sim == "mujoco" else _simspark)(config)
    kick_leg = [world.joint_names.index(j) for j in ("rlj3", "rlj4", "rlj5")]  # hip pitch, knee, ankle pitch
    rows = []

    def record(obs, _action) -> None:
        f = feet()
        rows.append(
            (
                obs.step,
                f["rfoot"][0],
                f["rfoot"][1][:, 0],
                f["lfoot"][0],
                obs.torso_pos_world,
                obs.ball_pos_world,
                np.degrees(obs.q_rad[kick_leg]),
            )
        )

    try:
        result = run_trial(world, kick.make_policy(DEFAULT_EXTERNAL)(), tuple(args.offset), Protocol(), on_cycle=record)
    finally:
        world.close()
    np.set_printoptions(precision=3, suppress=True)
    print(
        f"{args.kick} in {args.sim}: distance {result.distance_m:.2f} m, lateral {result.lateral_m:+.2f} m, "
        f"height {result.height_max_m:.2f} m, fell {result.fell}"
    )
    ball = np.array([r[5] for r in rows])
    moved = np.flatnonzero(np.linalg.norm(ball[:, :2] - ball[0, :2], axis=1) > 1e-3)  # (the server's ball settles in z)
    first = int(moved[0]) if moved.size else len(rows) - 1
    for n in (0, 10, 20, 60):
        if n < len(rows):
            s, _rf, _ax, lf, torso, _b, _q = rows[n]
            print(f"cycle {s:4d}  support foot {lf}  torso {torso}")
    np.set_printoptions(precision=1, suppress=True)
    for n in range(max(0, first - 6), first):
        s, *_rest, q = rows[n]
        print(f"cycle {s:4d}  kick hip, knee, ankle pitch {q} deg")
    np.set_printoptions(precision=3, suppress=True)
    for n in range(max(0, first - 4), min(len(rows) - 1, first + 3)):
        s, rf, ax, _lf, torso, b, _q = rows[n]
        v = (rows[n + 1][5] - b) / 0.02
        print(f"cycle {s:4d}  kick foot {rf} toe axis {ax}  torso {torso}  ball {b}  ball velocity next {v}")


if __name__ == "__main__":
    main()
