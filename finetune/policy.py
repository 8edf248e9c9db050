"""A fine-tuned kick as a ``k2p.motion.policy.Policy``: the actor's mean action each cycle,
turned into commands by the run's own ``Commander`` (the env's, so eval and training agree): a
Nao's velocity commands, or a PD robot's q* and dq* (``Action.q_target_rad``,
``joint_velocity_rad_s``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from k2p.motion.errors import ConfigError
from k2p.motion.policy import Action, Observation

from .checkpoint import Checkpoint, load_checkpoint
from .commands import Commander
from .observation import Observer


class FinetunedPolicy:
    def __init__(self, ckpt: Checkpoint, name: str = "finetuned") -> None:
        self.config = ckpt.config
        self.robot_type = ckpt.config.world.robot_type
        from k2p.motion.joints import joint_names

        self.joint_names = joint_names(self.robot_type)
        self.name = name
        self.model = ckpt.model.eval()
        self.commander = Commander(
            ckpt.config.action, self.robot_type, ckpt.reference.kick_cycles, ckpt.reference.start_rad
        )
        self._observer = Observer(ckpt.config.obs, self.robot_type)

    def reset(self, obs: Observation) -> None:
        self.commander.reset()
        self._observer.reset(obs)

    @torch.no_grad()
    def act(self, obs: Observation) -> Action:
        step = int(obs.step)
        action = None
        if not self.commander.done(step):
            # Two identical rows: the clone's policy evaluates its net on two rows, and torch's
            # float32 kernels round a one-row batch differently; so the hybrid start's commands
            # are bit-identical to the clone's.
            x = torch.from_numpy(np.repeat(self._observer.vector(obs)[None], 2, axis=0))
            action = self.model(x)[0].numpy().astype(float)
        v, target = self.commander.command(step, action, np.asarray(obs.q_rad, dtype=float))
        return Action(joint_velocity_rad_s=v, q_target_rad=np.array(target), done=self.commander.done(step))


def finetune_source(path: str | Path, robot_type: int | None = None):
    """(name, make_policy, robot_type) for ``k2p eval``/``view`` (k2p.sources)."""
    path = Path(path)
    ckpt = load_checkpoint(path)
    rt = ckpt.config.world.robot_type
    if robot_type is not None and robot_type != rt:
        raise ConfigError(f"{path} is a fine-tuned kick for robot {rt!r}, not {robot_type!r}")
    name = path.parent.name if path.name == "checkpoint.pt" else path.name
    return name, (lambda: FinetunedPolicy(load_checkpoint(path), name=name)), rt
