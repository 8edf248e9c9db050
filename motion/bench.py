"""Throughput of the kick world: control cycles per second with the keyframe player versus the
bare ``mj_step`` rate of the same model, on one thread and on several (MuJoCo releases the GIL
inside ``mj_step``, so threads overlap the physics; the per-cycle Python work does not); and
the same kick in the league's server in sync mode (one server process per thread): the
``SimSparkWorld`` rate (agent, monitor with the full scene every cycle, our client's parsing)
and the bare server rate (one robot that only answers ``(syn)``).
"""

from __future__ import annotations

import math
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass

import mujoco

from .keyframe import Keyframe, KeyframeMotion
from .player import KeyframePlayer
from .world.config import WorldConfig
from .world.kick_world import KickWorld


def bench_motion(robot_type: int = 0) -> KeyframeMotion:
    """A small built-in kick-like motion (shift, wind up, swing, recover) that exercises the
    player and contacts; not a tuned kick."""

    def deg(**kw: float) -> dict[str, float]:
        return {k: math.radians(v) for k, v in kw.items()}

    fast = dict.fromkeys(("rlj3", "rlj4", "rlj5"), 8.3)
    return KeyframeMotion(
        frames=(
            Keyframe(0.4, deg(llj2=-6, rlj2=-6, llj6=6, rlj6=6)),
            Keyframe(0.3, deg(rlj3=0, rlj4=-70, rlj5=35)),
            Keyframe(0.12, deg(rlj3=45, rlj4=-5, rlj5=5), scales=fast),
            Keyframe(0.5, deg(rlj3=20, rlj4=-40, rlj5=20, llj2=0, rlj2=0, llj6=0, rlj6=0)),
        ),
        robot_type=robot_type,
        name="bench-kick",
    )


@dataclass(frozen=True)
class BenchResult:
    threads: int
    substeps: int
    world_cycles_per_s: float
    """Kick-world control cycles (20 ms each) per second, player included, all threads."""
    bare_cycles_per_s: float
    """``mj_step(model, data, substeps)`` calls per second on the same model, all threads."""
    bare_mj_steps_per_s: float
    ratio: float
    """world / bare: the share of the bare physics rate the full world keeps."""
    realtime_factor: float
    """Simulated seconds per wall second (world)."""
    simspark_cycles_per_s: float | None = None
    """SimSparkWorld cycles per second with the same player, all threads (None: not measured)."""
    simspark_bare_cycles_per_s: float | None = None
    """Sync-mode server cycles per second with a robot that only answers ``(syn)``."""
    world_over_simspark: float | None = None
    """world / SimSparkWorld: how many times faster our kick world runs the same kick."""

    def to_dict(self) -> dict:
        return asdict(self)


def world_rate(
    config: WorldConfig, motion: KeyframeMotion, seconds: float, world: KickWorld | None = None
) -> tuple[int, float]:
    """(cycles, wall seconds) of ``motion``'s episodes in one kick world (``world``, or a new one
    of ``config``), for about ``seconds``; the world's one-off settling is not timed."""
    world = world or KickWorld(config)
    player = KeyframePlayer(motion)
    world.reset()  # settles the start pose once (cached): every timed reset is a copy
    episode = player.total_cycles + 50
    cycles, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        obs = world.reset()
        player.reset(obs)
        for _ in range(episode):
            obs = world.step(player.act(obs))
        cycles += episode
    return cycles, time.perf_counter() - t0


def _bare_rate(config: WorldConfig, seconds: float) -> tuple[int, float]:
    world = KickWorld(config)
    world.reset()
    m, d = world.model, world.data
    start = mujoco.MjData(m)
    mujoco.mj_copyData(start, m, d)
    cycles, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        mujoco.mj_copyData(d, m, start)
        for _ in range(100):
            mujoco.mj_step(m, d, nstep=config.substeps)
        cycles += 100
    return cycles, time.perf_counter() - t0


def _simspark_rate(config: WorldConfig, motion: KeyframeMotion, seconds: float) -> tuple[int, float]:
    from .simspark import SimSparkWorld

    with SimSparkWorld(config) as world:
        player = KeyframePlayer(motion)
        episode = player.total_cycles + 50
        cycles, busy = 0, 0.0
        while busy < seconds:
            obs = world.reset()
            player.reset(obs)
            t0 = time.perf_counter()
            for _ in range(episode):
                obs = world.step(player.act(obs))
            busy += time.perf_counter() - t0
            cycles += episode
    return cycles, busy


def _simspark_bare_rate(config: WorldConfig, seconds: float) -> tuple[int, float]:
    from .simspark import AgentConnection, LocalServer

    with LocalServer() as server:
        agent = AgentConnection.connect(port=server.agent_port, robot_type=config.robot_type)
        try:
            cycles, t0 = 0, time.perf_counter()
            while time.perf_counter() - t0 < seconds:
                for _ in range(100):
                    agent.step(None)
                cycles += 100
            return cycles, time.perf_counter() - t0
        finally:
            agent.close()


def _parallel(fn, threads: int, *args) -> float:
    if threads == 1:
        n, t = fn(*args)
        return n / t
    with ThreadPoolExecutor(max_workers=threads) as pool:
        results = [f.result() for f in [pool.submit(fn, *args) for _ in range(threads)]]
    return sum(n for n, _ in results) / max(t for _, t in results)


def run_bench(
    config: WorldConfig | None = None,
    motion: KeyframeMotion | None = None,
    *,
    threads: int = 1,
    seconds: float = 2.0,
    simspark: bool = False,
) -> BenchResult:
    """Measure the world with the keyframe player and the bare physics, ``seconds`` each; with
    ``simspark`` also the same kick in the league's server (``ServerError`` if it is missing)."""
    config = config or WorldConfig()
    motion = motion or bench_motion(config.robot_type)
    world = _parallel(world_rate, threads, config, motion, seconds)
    bare = _parallel(_bare_rate, threads, config, seconds)
    server = server_bare = None
    if simspark:
        server = _parallel(_simspark_rate, threads, config, motion, seconds)
        server_bare = _parallel(_simspark_bare_rate, threads, config, seconds)
    return BenchResult(
        threads=threads,
        substeps=config.substeps,
        world_cycles_per_s=float(world),
        bare_cycles_per_s=float(bare),
        bare_mj_steps_per_s=float(bare * config.substeps),
        ratio=float(world / bare),
        realtime_factor=float(world * 0.02),
        simspark_cycles_per_s=None if server is None else float(server),
        simspark_bare_cycles_per_s=None if server_bare is None else float(server_bare),
        world_over_simspark=None if server is None else float(world / server),
    )


__all__ = ["BenchResult", "bench_motion", "run_bench"]
