"""Many kick worlds stepped together: in this process, or in worker processes over pipes.

The per-cycle Python of a kick world holds the GIL, so threads gain nothing; ``ProcessVecEnv``
starts ``workers`` processes, each stepping its slice of the envs in turn, and the learner sends
one batch of actions per cycle (the policy runs batched, in the learner). ``SerialVecEnv`` steps
the same envs in this process. Both behave identically: env i's episodes are seeded from
(seed, update, i, episode), so a run's samples depend on the seed and the env count only, not on
how the envs are spread over workers.

An env whose episode ends is reset at once; the observation returned for it is the new
episode's first, and its finished episode's summary comes back in ``infos``.
"""

from __future__ import annotations

import multiprocessing as mp
from dataclasses import dataclass

import numpy as np

from .config import FinetuneConfig
from .reference import Reference


def episode_seed(seed: int, update: int, env_index: int, episode: int) -> int:
    return int(np.random.SeedSequence([seed, update, env_index, episode]).generate_state(1)[0])


@dataclass
class StepResult:
    obs: np.ndarray  # (N, obs) float32
    rewards: np.ndarray  # (N,)
    dones: np.ndarray  # (N,) bool
    infos: list  # (env index, info) of the episodes that ended


class _EnvGroup:
    """Envs ``indices`` of a run, stepped in turn (the body of a worker)."""

    def __init__(self, config: FinetuneConfig, reference: Reference, indices: list[int], progress: float) -> None:
        from .env import KickEnv

        self.config = config
        self.indices = indices
        self.envs = [KickEnv(config, reference, curriculum_progress=progress) for _ in indices]
        self.episode = [0] * len(indices)
        self.update = 0

    def set_progress(self, progress: float) -> None:
        if self.config.actor == "curriculum":
            from .rewards import curriculum_weights

            for env in self.envs:
                env.weights.update(curriculum_weights(progress))

    def reset(self, update: int) -> np.ndarray:
        self.update = update
        self.episode = [0] * len(self.indices)
        return np.stack([self._reset(k) for k in range(len(self.envs))])

    def _reset(self, k: int) -> np.ndarray:
        seed = episode_seed(self.config.seed, self.update, self.indices[k], self.episode[k])
        self.episode[k] += 1
        return self.envs[k].reset(seed=seed)[0]

    def step(self, actions: np.ndarray) -> StepResult:
        obs, rewards, dones, infos = [], [], [], []
        for k, env in enumerate(self.envs):
            o, r, terminated, truncated, info = env.step(actions[k])
            if terminated or truncated:
                infos.append((self.indices[k], info))
                o = self._reset(k)
            obs.append(o)
            rewards.append(r)
            dones.append(terminated or truncated)
        return StepResult(np.stack(obs), np.array(rewards), np.array(dones), infos)


def _split(n_envs: int, workers: int) -> list[list[int]]:
    return [list(range(w, n_envs, workers)) for w in range(workers)]


class SerialVecEnv:
    def __init__(self, config: FinetuneConfig, reference: Reference, progress: float = 0.0, offset: int = 0) -> None:
        self.group = _EnvGroup(config, reference, [offset + i for i in range(config.n_envs)], progress)
        self.n_envs = config.n_envs

    def reset(self, update: int) -> np.ndarray:
        return self.group.reset(update)

    def step(self, actions: np.ndarray) -> StepResult:
        return self.group.step(actions)

    def set_progress(self, progress: float) -> None:
        self.group.set_progress(progress)

    def close(self) -> None:
        pass


def _worker(conn, config_json: str, reference: dict, indices: list[int], progress: float) -> None:
    import os

    os.environ.setdefault("OMP_NUM_THREADS", "1")
    try:
        group = _EnvGroup(FinetuneConfig.from_json(config_json), Reference(**reference), indices, progress)
        conn.send(("ready", None))
        while True:
            cmd, payload = conn.recv()
            if cmd == "step":
                conn.send(("ok", group.step(payload)))
            elif cmd == "reset":
                conn.send(("ok", group.reset(payload)))
            elif cmd == "progress":
                group.set_progress(payload)
                conn.send(("ok", None))
            else:
                break
    except (EOFError, KeyboardInterrupt, BrokenPipeError):
        pass
    except Exception as exc:  # report to the learner as one line
        try:
            conn.send(("error", f"{type(exc).__name__}: {exc}"))
        except Exception:
            pass
    finally:
        conn.close()


class ProcessVecEnv:
    """``config.workers`` processes (spawned, so torch is never forked), envs split round-robin."""

    def __init__(self, config: FinetuneConfig, reference: Reference, progress: float = 0.0, offset: int = 0) -> None:
        ctx = mp.get_context("spawn")
        self.n_envs = config.n_envs
        self.slices = _split(config.n_envs, config.workers)
        self.conns, self.procs = [], []
        for indices in self.slices:
            parent, child = ctx.Pipe()
            proc = ctx.Process(
                target=_worker,
                daemon=True,
                args=(child, config.to_json(), reference.to_arrays(), [offset + i for i in indices], progress),
            )
            proc.start()
            child.close()
            self.conns.append(parent)
            self.procs.append(proc)
        for conn in self.conns:
            self._receive(conn)

    def _receive(self, conn):
        from k2p.motion.errors import K2PError

        try:
            status, payload = conn.recv()
        except EOFError:
            raise K2PError("a sampling worker died") from None
        if status == "error":
            raise K2PError(f"sampling worker: {payload}")
        return payload

    def _all(self, cmd: str, payloads: list) -> list:
        for conn, payload in zip(self.conns, payloads, strict=True):
            conn.send((cmd, payload))
        return [self._receive(conn) for conn in self.conns]

    def reset(self, update: int) -> np.ndarray:
        return self._gather(self._all("reset", [update] * len(self.conns)))

    def _gather(self, parts: list[np.ndarray]) -> np.ndarray:
        out = np.empty((self.n_envs, *parts[0].shape[1:]), dtype=parts[0].dtype)
        for indices, part in zip(self.slices, parts, strict=True):
            out[indices] = part
        return out

    def step(self, actions: np.ndarray) -> StepResult:
        parts = self._all("step", [actions[indices] for indices in self.slices])
        infos = [item for p in parts for item in p.infos]
        return StepResult(
            self._gather([p.obs for p in parts]),
            self._gather([p.rewards for p in parts]),
            self._gather([p.dones for p in parts]),
            infos,
        )

    def set_progress(self, progress: float) -> None:
        self._all("progress", [progress] * len(self.conns))

    def close(self) -> None:
        for conn in self.conns:
            try:
                conn.send(("close", None))
            except (BrokenPipeError, OSError):
                pass
        for proc in self.procs:
            proc.join(timeout=5)
            if proc.is_alive():
                proc.terminate()


def make_vec_env(config: FinetuneConfig, reference: Reference, progress: float = 0.0, offset: int = 0):
    cls = SerialVecEnv if config.workers == 1 else ProcessVecEnv
    return cls(config, reference, progress, offset)
