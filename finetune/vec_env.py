"""Many kick worlds sampled together: in this process, or in worker processes over pipes.

The per-cycle Python of a kick world holds the GIL, so threads gain nothing; ``ProcessVecEnv``
starts ``workers`` processes, each holding its slice of the envs and a copy of the policy. Per
update the learner sends the policy once and each worker runs its envs for the whole update on
its own, the policy batched over its envs (``_EnvGroup.rollout``), and sends back its part of the
rollout: one exchange per update, no lockstep between the processes in between. Within a worker
the envs' world cycles are stepped together (``step_simulators``: for our kick worlds the capped
motor's per-substep vector work done once for all of them, the same physics bit for bit, so a
worker's sample costs less Python than a cycle of one world alone; the league's servers all sent
their commands before any percept is read, so they run their cycles side by side).
``SerialVecEnv`` runs the same rollout in this process. Env i's episodes are seeded from (seed, update, i,
episode) and its action noise comes from its own generator seeded with (seed, update, i), so a
run's samples depend on the seed, the env count and how the envs are batched (the worker count:
a batched matrix product rounds differently at another batch size), and on nothing else.

An env whose episode ends is reset at once; its next row is the new episode's first, and the
finished episode's summary comes back in ``infos``.
"""

from __future__ import annotations

import io
import multiprocessing as mp
from dataclasses import dataclass

import numpy as np
import torch

from k2p.motion.simulator import step_simulators

from .config import FinetuneConfig
from .reference import Reference


def episode_seed(seed: int, update: int, env_index: int, episode: int) -> int:
    return int(np.random.SeedSequence([seed, update, env_index, episode]).generate_state(1)[0])


def noise_seed(seed: int, update: int, env_index: int) -> int:
    return int(np.random.SeedSequence([seed, update, env_index, 11]).generate_state(1)[0])


@dataclass
class RolloutPart:
    """One update's transitions of some envs, (T, n, ...) arrays (storage.py's rows), the value of
    the observation after the last row, and the episodes that ended (env index, info)."""

    obs: np.ndarray
    actions: np.ndarray
    log_probs: np.ndarray
    values: np.ndarray
    rewards: np.ndarray
    dones: np.ndarray
    last_value: np.ndarray
    infos: list


class _EnvGroup:
    """Envs ``indices`` of a run, stepped together (the body of a worker)."""

    def __init__(self, config: FinetuneConfig, reference: Reference, indices: list[int], progress: float) -> None:
        from .env import KickEnv
        from .worlds import env_simulator

        self.config = config
        self.indices = indices
        self.envs = [
            KickEnv(config, reference, curriculum_progress=progress, sim=env_simulator(config.sim, i, config.workers))
            for i in indices
        ]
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

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def rollout(self, model, update: int, steps: int) -> RolloutPart:
        """``steps`` cycles of every env under ``model`` (an ActorCritic), from fresh episodes."""
        c = self.config
        gens = [torch.Generator().manual_seed(noise_seed(c.seed, update, i)) for i in self.indices]
        episodic = c.noise == "episode"
        n = len(self.envs)
        obs = torch.from_numpy(self.reset(update))
        z = torch.stack([model.draw_noise(g) for g in gens]) if episodic else None
        rows: list[tuple] = []
        infos: list = []
        for _ in range(steps):
            noise = z if episodic else torch.stack([model.draw_noise(g) for g in gens])
            with torch.inference_mode():  # no autograd bookkeeping: the same kernels, a little faster
                action, log_prob = model.act(obs, noise)
                value = model.value(obs)
            actions = action.numpy()
            next_obs, rewards, dones = [], np.empty(n, dtype=np.float32), np.zeros(n, dtype=bool)
            for k, (o, rewards[k], terminated, truncated, info) in enumerate(self._step_all(actions)):
                if terminated or truncated:
                    dones[k] = True
                    infos.append((self.indices[k], info))
                    o = self._reset(k)
                    if episodic:
                        z[k] = model.draw_noise(gens[k])
                next_obs.append(o)
            rows.append((obs.numpy(), actions, log_prob.numpy(), value.numpy(), rewards, dones))
            obs = torch.from_numpy(np.stack(next_obs))
        with torch.inference_mode():
            last_value = model.value(obs).numpy()
        return RolloutPart(*(np.stack(column) for column in zip(*rows, strict=True)), last_value, infos)

    def _step_all(self, actions: np.ndarray) -> list[tuple]:
        """``env.step(actions[k])`` of every env, their world cycles stepped together."""
        cycles = [env.step_cycles(a) for env, a in zip(self.envs, actions, strict=True)]
        pending = {k: next(c) for k, c in enumerate(cycles)}  # env -> its next world action
        results: list = [None] * len(cycles)
        while pending:
            ks = list(pending)
            percepts = step_simulators([self.envs[k].world for k in ks], [pending[k] for k in ks])
            for k, percept in zip(ks, percepts, strict=True):
                try:
                    pending[k] = cycles[k].send(percept)
                except StopIteration as done:
                    results[k] = done.value
                    del pending[k]
        return results


def _split(n_envs: int, workers: int) -> list[list[int]]:
    return [list(range(w, n_envs, workers)) for w in range(workers)]


class SerialVecEnv:
    def __init__(self, config: FinetuneConfig, reference: Reference, progress: float = 0.0, offset: int = 0) -> None:
        self.group = _EnvGroup(config, reference, [offset + i for i in range(config.n_envs)], progress)
        self.n_envs = config.n_envs

    def rollout(self, model, update: int, steps: int) -> RolloutPart:
        return self.group.rollout(model, update, steps)

    def set_progress(self, progress: float) -> None:
        self.group.set_progress(progress)

    def close(self) -> None:
        self.group.close()


def _worker(conn, config_json: str, reference: dict, indices: list[int], progress: float) -> None:
    import os

    os.environ.setdefault("OMP_NUM_THREADS", "1")
    torch.set_num_threads(1)
    group = None
    try:
        group = _EnvGroup(FinetuneConfig.from_json(config_json), Reference(**reference), indices, progress)
        conn.send(("ready", None))
        while True:
            cmd, payload = conn.recv()
            if cmd == "rollout":
                model_bytes, update, steps = payload
                model = torch.load(io.BytesIO(model_bytes), weights_only=False)
                conn.send(("ok", group.rollout(model, update, steps)))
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
        if group is not None:
            group.close()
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

    def rollout(self, model, update: int, steps: int) -> RolloutPart:
        buffer = io.BytesIO()
        torch.save(model, buffer)
        parts = self._all("rollout", [(buffer.getvalue(), update, steps)] * len(self.conns))
        order = np.argsort(np.concatenate(self.slices))  # the parts' env columns back in env order

        def join(name: str, axis: int) -> np.ndarray:
            return np.concatenate([getattr(p, name) for p in parts], axis=axis).take(order, axis=axis)

        return RolloutPart(
            *(join(name, 1) for name in ("obs", "actions", "log_probs", "values", "rewards", "dones")),
            last_value=join("last_value", 0),
            infos=[item for p in parts for item in p.infos],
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
