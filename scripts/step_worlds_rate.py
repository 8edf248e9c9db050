"""Cycles per second of N worlds stepped in turn (``world.step``) and together
(``step_simulators``, as fine-tuning's workers step their envs), on one thread, the two taken in
turn ``--pairs`` times so both see the same CPU; and whether both give the same observations,
bit for bit. ``--sim mujoco``: our kick worlds (the motor's vector work once for all);
``--sim simspark``: one local rcssserver3d per world (all sent their command before any is read).

Each world plays the bench kick (``bench_motion``) with its own ball offset, restarted when it
ends.

    .venv/bin/python scripts/step_worlds_rate.py [--worlds 8] [--cycles 300] [--pairs 5] [--sim simspark]
"""

from __future__ import annotations

import argparse
import hashlib
import statistics
import time

from k2p.motion.bench import bench_motion
from k2p.motion.player import KeyframePlayer
from k2p.motion.simulator import step_simulators
from k2p.motion.world import WorldConfig
from k2p.motion.world.kick_world import KickWorld


def make_world(sim: str):
    if sim == "simspark":
        from k2p.motion.simspark import SimSparkWorld

        world = SimSparkWorld(WorldConfig())
        world.reset()  # connect now: a server with no robot of ours yet runs freely
        return world
    return KickWorld(WorldConfig())


def run(worlds: list, cycles: int, together: bool) -> tuple[float, str]:
    """(world cycles per second, a digest of every world's observation after every cycle)."""
    n_worlds = len(worlds)
    players = [KeyframePlayer(bench_motion()) for _ in worlds]
    obs = [w.reset(ball_offset_m=(0.005 * k, -0.005 * k)) for k, w in enumerate(worlds)]
    for player, o in zip(players, obs, strict=True):
        player.reset(o)
    episode = players[0].total_cycles + 50
    digest = hashlib.sha256()
    elapsed = 0.0
    for n in range(cycles):
        if n and n % episode == 0:
            obs = [w.reset(ball_offset_m=(0.005 * k, -0.005 * k)) for k, w in enumerate(worlds)]
            for player, o in zip(players, obs, strict=True):
                player.reset(o)
        actions = [player.act(o) for player, o in zip(players, obs, strict=True)]
        t0 = time.perf_counter()
        if together:
            obs = step_simulators(worlds, actions)
        else:
            obs = [w.step(a) for w, a in zip(worlds, actions, strict=True)]
        elapsed += time.perf_counter() - t0
        for o in obs:
            digest.update(o.q_rad.tobytes() + o.torso_pos_world.tobytes() + o.ball_pos_world.tobytes())
    return n_worlds * cycles / elapsed, digest.hexdigest()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=8)
    parser.add_argument("--cycles", type=int, default=300)
    parser.add_argument("--pairs", type=int, default=5)
    parser.add_argument("--sim", choices=("mujoco", "simspark"), default="mujoco")
    args = parser.parse_args()
    rates: dict[bool, list[float]] = {False: [], True: []}
    digests = set()
    worlds = [make_world(args.sim) for _ in range(args.worlds)]  # a server's start is not timed
    try:
        for _ in range(args.pairs):
            for together in (False, True):
                rate, digest = run(worlds, args.cycles, together)
                rates[together].append(rate)
                digests.add(digest)
    finally:
        for w in worlds:
            w.close()
    alone, joint = statistics.median(rates[False]), statistics.median(rates[True])
    head = f"{args.worlds} {args.sim} worlds, {args.cycles} cycles each, {args.pairs} pairs"
    print(f"{head} (cycles/s, the stepping alone):")
    print(f"  in turn  (world.step):       median {alone:,.0f}  ({', '.join(f'{r:,.0f}' for r in rates[False])})")
    print(f"  together (step_simulators):  median {joint:,.0f}  ({', '.join(f'{r:,.0f}' for r in rates[True])})")
    print(f"  together / in turn: {joint / alone:.2f}x; observations bit for bit the same: {len(digests) == 1}")


if __name__ == "__main__":
    main()
