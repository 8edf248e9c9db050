"""Cycles per second of N kick worlds stepped in turn (``KickWorld.step``) and together
(``step_worlds``), on one thread, the two taken in turn ``--pairs`` times so both see the same
CPU; and a check that both give the same states, bit for bit.

Each world plays the bench kick (``bench_motion``) with its own ball offset, restarted when it
ends, as fine-tuning's workers step their envs.

    .venv/bin/python scripts/step_worlds_rate.py [--worlds 8] [--cycles 300] [--pairs 5]
"""

from __future__ import annotations

import argparse
import hashlib
import statistics
import time

from k2p.motion.bench import bench_motion
from k2p.motion.player import KeyframePlayer
from k2p.motion.world import WorldConfig
from k2p.motion.world.kick_world import KickWorld, step_worlds


def run(n_worlds: int, cycles: int, together: bool) -> tuple[float, str]:
    """(world cycles per second, a digest of every world's state after every cycle)."""
    worlds = [KickWorld(WorldConfig()) for _ in range(n_worlds)]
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
            obs = step_worlds(worlds, actions)
        else:
            obs = [w.step(a) for w, a in zip(worlds, actions, strict=True)]
        elapsed += time.perf_counter() - t0
        for w in worlds:
            digest.update(w.data.qpos.tobytes() + w.data.qvel.tobytes())
    return n_worlds * cycles / elapsed, digest.hexdigest()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=8)
    parser.add_argument("--cycles", type=int, default=300)
    parser.add_argument("--pairs", type=int, default=5)
    args = parser.parse_args()
    rates: dict[bool, list[float]] = {False: [], True: []}
    digests = set()
    for _ in range(args.pairs):
        for together in (False, True):
            rate, digest = run(args.worlds, args.cycles, together)
            rates[together].append(rate)
            digests.add(digest)
    alone, joint = statistics.median(rates[False]), statistics.median(rates[True])
    print(f"{args.worlds} worlds, {args.cycles} cycles each, {args.pairs} pairs (world cycles/s, the stepping alone):")
    print(f"  in turn  (KickWorld.step): median {alone:,.0f}  ({', '.join(f'{r:,.0f}' for r in rates[False])})")
    print(f"  together (step_worlds):    median {joint:,.0f}  ({', '.join(f'{r:,.0f}' for r in rates[True])})")
    print(f"  together / in turn: {joint / alone:.2f}x; states bit for bit the same: {len(digests) == 1}")


if __name__ == "__main__":
    main()
