"""Protocol trials of candidate motions, spread over worker processes.

A candidate's trials are the protocol's (``motion.evaluate.run_trial`` from the ball offsets
``trial_ball_offset(seed, i, range)``), so a candidate scored here is scored as ``k2p eval``
would score it with that seed and number of trials. Jobs are (candidate, trial) pairs, so a
search that asks for one candidate at a time (dual annealing) still uses every worker. Worker
processes, not threads: the per-cycle Python of a trial holds the GIL. Each process keeps one
simulator per (simulator, world configuration) for its life (a world is built and settled
once, as ``evaluate`` does per worker) and closes it when the process ends.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor

from k2p.motion.errors import ConfigError
from k2p.motion.evaluate import Protocol, run_trial, trial_ball_offset
from k2p.motion.keyframe import KeyframeMotion
from k2p.motion.player import KeyframePlayer
from k2p.motion.report import TrialResult
from k2p.motion.simulator import WorldFactory
from k2p.motion.world import WorldConfig

SIMULATORS: tuple[str, ...] = ("mujoco", "simspark")


def world_factory(sim: str) -> WorldFactory:
    """The simulator of a name: our MuJoCo kick world, or the league's server (one local
    rcssserver3d per worker process)."""
    if sim == "mujoco":
        from k2p.motion.world.kick_world import KickWorld

        return KickWorld
    if sim == "simspark":
        from k2p.motion.simspark import SimSparkWorld

        return SimSparkWorld
    raise ConfigError(f"simulator {sim!r}; valid: {', '.join(SIMULATORS)}")


Job = tuple[KeyframeMotion, str, WorldConfig, tuple[float, float], Protocol]

_worlds: dict[tuple[str, WorldConfig], object] = {}
"""This process's simulators (see the module docstring); filled by ``run_job`` only."""


def run_job(job: Job) -> TrialResult:
    """One protocol trial of one motion (in a worker process or in-process)."""
    motion, sim, config, offset, protocol = job
    key = (sim, config)
    world = _worlds.get(key)
    if world is None:
        world = _worlds[key] = world_factory(sim)(config)
        multiprocessing.util.Finalize(world, world.close, exitpriority=10)
    return run_trial(world, KeyframePlayer(motion), offset, protocol)


def _watch_parent(parent_pid: int) -> None:
    """Worker initializer: end this worker (closing its simulators, so no server is left behind)
    when the parent process is gone, e.g. killed with SIGKILL. A pool worker would otherwise
    wait for work forever: it holds both ends of its job queue, so it never sees the parent go."""

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(0.5)
        try:
            close_worlds()
        finally:
            os._exit(1)

    threading.Thread(target=watch, daemon=True, name="k2p-parent-watch").start()


def close_worlds() -> None:
    """Close this process's simulators (the in-process ones at the end of a command)."""
    while _worlds:
        _, world = _worlds.popitem()
        world.close()


class TrialRunner:
    """Runs every candidate of a batch on the same ``trials`` ball offsets (common random
    numbers: candidates differ by their motion only)."""

    def __init__(
        self,
        world_config: WorldConfig,
        *,
        sim: str = "mujoco",
        trials: int,
        trial_seed: int,
        workers: int = 1,
        protocol: Protocol | None = None,
    ) -> None:
        world_factory(sim)  # a bad name fails here, not in a worker
        if workers < 1:
            raise ConfigError(f"workers must be >= 1, got {workers}")
        self.world_config = world_config
        self.sim = sim
        self.protocol = Protocol() if protocol is None else protocol
        self.offsets = [trial_ball_offset(trial_seed, i, world_config.ball_offset_range_m) for i in range(trials)]
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None

    def run(
        self,
        motions: Sequence[KeyframeMotion],
        progress: Callable[[int], None] | None = None,
        offsets: Sequence[tuple[float, float]] | None = None,
        configs: Sequence[WorldConfig] | None = None,
    ) -> list[list[TrialResult]]:
        """The trials of each motion, in order: ``result[k][i]`` is motion k's trial i; motion k
        runs in a world of ``configs[k]`` (default: the runner's) from each of ``offsets``
        (default: the runner's)."""
        offsets = list(self.offsets if offsets is None else offsets)
        configs = list(configs) if configs is not None else [self.world_config] * len(motions)
        flat = self.run_trials([(m, c, o) for m, c in zip(motions, configs, strict=False) for o in offsets], progress)
        n = len(offsets)
        return [flat[k * n : (k + 1) * n] for k in range(len(motions))]

    def run_trials(
        self,
        trials: Sequence[tuple[KeyframeMotion, WorldConfig, tuple[float, float]]],
        progress: Callable[[int], None] | None = None,
    ) -> list[TrialResult]:
        """One protocol trial per (motion, world configuration, ball offset), in order."""
        jobs: list[Job] = [(m, self.sim, c, o, self.protocol) for m, c, o in trials]
        flat: list[TrialResult] = []
        if self.workers > 1 and len(jobs) > 1:
            if self._pool is None:
                self._pool = ProcessPoolExecutor(
                    self.workers,
                    mp_context=multiprocessing.get_context("spawn"),
                    initializer=_watch_parent,
                    initargs=(os.getpid(),),
                )
            results = (f.result() for f in [self._pool.submit(run_job, j) for j in jobs])
        else:
            results = (run_job(j) for j in jobs)
        for r in results:
            flat.append(r)
            if progress is not None:
                progress(1)
        return flat

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None
        close_worlds()

    def __enter__(self) -> TrialRunner:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
