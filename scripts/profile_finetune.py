"""Where a fine-tuning update's time goes: MuJoCo, the kick world's Python, the env's Python, the learner.

Runs PPO updates of the hybrid model (``k2p finetune``'s defaults from the clone) with the envs in this process
(``--workers 1``), so every part is timed on one clock, and prints each part's share of the wall
time. Timing wrappers go around ``mujoco.mj_step`` (as the kick world calls it), ``step_worlds``
(the envs' world cycles, stepped together by ``step_simulators``), the envs' steps around it (``_EnvGroup._step_all``)
and ``PPO.update``; the rest of the update is the learner's per-cycle work (batched inference,
storage, GAE, the observation statistics).

    .venv/bin/python scripts/profile_finetune.py CLONE.pt [--envs 16] [--updates 2]
"""

from __future__ import annotations

import argparse
import tempfile
import time
import types
from collections import defaultdict

import mujoco

import k2p.finetune.ppo as ppo_module
import k2p.finetune.vec_env as vec_env_module
import k2p.motion.world.kick_world as world_module
from k2p.finetune.config import HYBRID_DEFAULTS
from k2p.finetune.reference import clone_reference, default_steps_per_env
from k2p.finetune.runner import Runner
from k2p.imitation.checkpoint import load_checkpoint

SECONDS: dict[str, float] = defaultdict(float)


def timed(key: str, fn):
    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            SECONDS[key] += time.perf_counter() - t0

    return wrapper


def instrument() -> None:
    shim = types.SimpleNamespace(**{k: getattr(mujoco, k) for k in dir(mujoco) if not k.startswith("__")})
    shim.mj_step = timed("mj_step", mujoco.mj_step)
    world_module.mujoco = shim
    vec_env_module.step_simulators = timed("world", vec_env_module.step_simulators)
    vec_env_module._EnvGroup._step_all = timed("env", vec_env_module._EnvGroup._step_all)
    ppo_module.PPO.update = timed("update", ppo_module.PPO.update)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("clone", help="clone checkpoint (k2p clone)")
    parser.add_argument("--envs", type=int, default=16)
    parser.add_argument("--updates", type=int, default=2, help="updates timed (after one untimed)")
    args = parser.parse_args()
    clone = load_checkpoint(args.clone).net
    instrument()
    steps = default_steps_per_env(clone_reference(clone))
    config = HYBRID_DEFAULTS.config(
        workers=1, envs_per_worker=args.envs, steps_per_env=steps, samples=args.envs * steps * (args.updates + 1)
    )
    with tempfile.TemporaryDirectory() as tmp:
        updates = Runner(config, clone, tmp).iterate()
        next(updates)
        SECONDS.clear()
        t0 = time.perf_counter()
        for _ in range(args.updates):
            next(updates)
        wall = time.perf_counter() - t0
    s = SECONDS
    parts = (
        ("MuJoCo (mj_step)", s["mj_step"]),
        ("kick world Python (step_simulators minus mj_step)", s["world"] - s["mj_step"]),
        ("env Python (the envs' steps minus the worlds)", s["env"] - s["world"]),
        ("learner per cycle (inference, storage, GAE, statistics)", wall - s["env"] - s["update"]),
        ("learner PPO update", s["update"]),
    )
    samples = args.updates * args.envs * steps
    print(f"{samples} samples in {wall:.2f} s ({samples / wall:,.0f} samples/s, one process)")
    for name, seconds in parts:
        print(f"  {name:58s} {seconds:7.2f} s {100 * seconds / wall:5.1f} %")


if __name__ == "__main__":
    main()
