"""Fine-tuning checkpoints: one ``torch.save``'d dict of plain values, tensors and JSON strings.

    {"kind": "k2p-finetune", "schema_version": 1,
     "config": FinetuneConfig as JSON, "clone_config": CloneConfig as JSON (or ""),
     "kick_cycles": int, "reference_targets_rad": tensor (K, J),
     "reference_start_rad": tensor (J,) (a PD robot's only: where its first PD slope starts),
     "model": state_dict, "optimizer": state_dict, "update": int, "samples": int,
     "history": JSON list of per-update figures, "meta": JSON}

It loads with ``torch.load(weights_only=True)`` and is written atomically (k2p.motion.fileio), so
a run killed at any moment leaves the previous checkpoint whole. Everything a resumed run needs
is in it: every update's randomness is drawn from (seed, update), so the update index is the
whole of the sampling state.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch

from k2p.imitation.network import CloneConfig, CloneNet
from k2p.motion.errors import ConfigError, FormatError
from k2p.motion.fileio import write_with
from k2p.motion.joints import CYCLE_S
from k2p.motion.world.stand import standing_pose_rad

from .commands import action_size
from .config import FinetuneConfig
from .model import ActorCritic, ModelSpec
from .observation import obs_size
from .reference import Reference

KIND = "k2p-finetune"
SCHEMA_VERSION = 1
_EXPECTED = "a .pt checkpoint written by `k2p finetune`"


def build_model(config: FinetuneConfig, clone: CloneNet | None, n_joints: int, kick_cycles: int = 0) -> ActorCritic:
    """The run's actor-critic; episode noise spans ``kick_cycles`` (the reference kick's length)."""
    if config.noise == "episode" and kick_cycles < 1:
        raise ConfigError("episode noise needs the kick's length")
    spec = ModelSpec(
        actor=config.actor,
        obs_size=obs_size(config.obs, n_joints),
        critic_obs_size=obs_size(config.env_obs, n_joints),
        n_joints=n_joints,
        action=config.action,
        hidden=config.hidden,
        init_std=config.init_std,
        noise=config.noise,
        noise_features=config.noise_features,
        kick_s=kick_cycles * CYCLE_S,
        obs_min_std=config.obs_min_std,
    )
    assert spec.action_size == action_size(config.action, n_joints)
    stand = torch.as_tensor(standing_pose_rad(config.world.robot_type), dtype=torch.float32)
    return ActorCritic(spec, clone, stand)


@dataclass
class Checkpoint:
    config: FinetuneConfig
    clone_config: CloneConfig | None
    reference: Reference
    model: ActorCritic
    optimizer_state: dict | None = None
    update: int = 0
    samples: int = 0
    history: list = field(default_factory=list)
    meta: dict = field(default_factory=dict)


def save_checkpoint(path: str | Path, ckpt: Checkpoint, optimizer: torch.optim.Optimizer | None = None) -> None:
    payload = {
        "kind": KIND,
        "schema_version": SCHEMA_VERSION,
        "config": ckpt.config.to_json(),
        "clone_config": ckpt.clone_config.to_json() if ckpt.clone_config is not None else "",
        "kick_cycles": int(ckpt.reference.kick_cycles),
        "reference_targets_rad": torch.from_numpy(np.ascontiguousarray(ckpt.reference.targets_rad)),
        **(
            {}
            if ckpt.reference.start_rad is None
            else {"reference_start_rad": torch.from_numpy(np.ascontiguousarray(ckpt.reference.start_rad))}
        ),
        "model": {k: v.detach().clone() for k, v in ckpt.model.state_dict().items()},
        "optimizer": optimizer.state_dict() if optimizer is not None else (ckpt.optimizer_state or {}),
        "update": int(ckpt.update),
        "samples": int(ckpt.samples),
        "history": json.dumps(ckpt.history),
        "meta": json.dumps(ckpt.meta, sort_keys=True),
    }
    write_with(path, lambda f: torch.save(payload, f))


def _read(path: Path) -> dict:
    if not path.is_file():
        raise FormatError(path, None, "no such file", _EXPECTED)
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:
        reason = " ".join(str(exc).split())[:160] or type(exc).__name__
        raise FormatError(path, None, f"not a readable torch checkpoint ({reason})", _EXPECTED) from None
    if not isinstance(payload, dict):
        raise FormatError(path, None, f"checkpoint is a {type(payload).__name__}", _EXPECTED)
    return payload


def is_finetune_checkpoint(path: str | Path) -> bool:
    try:
        return _read(Path(path)).get("kind") == KIND
    except FormatError:
        return False


def load_checkpoint(path: str | Path) -> Checkpoint:
    path = Path(path)
    payload = _read(path)
    if payload.get("kind") != KIND:
        raise FormatError(path, None, f"checkpoint kind is {payload.get('kind')!r}", f"kind {KIND!r} ({_EXPECTED})")
    if payload.get("schema_version") != SCHEMA_VERSION:
        raise FormatError(path, None, f"schema version {payload.get('schema_version')!r}", f"version {SCHEMA_VERSION}")
    try:
        config = FinetuneConfig.from_json(payload["config"])
        clone_config = CloneConfig.from_json(payload["clone_config"]) if payload["clone_config"] else None
        targets = payload["reference_targets_rad"].numpy().astype(float)
        start = payload.get("reference_start_rad")
        reference = Reference(
            config.world.robot_type,
            int(payload["kick_cycles"]),
            targets,
            None if start is None else start.numpy().astype(float),
        )
        model = build_model(
            config, CloneNet(clone_config) if clone_config else None, targets.shape[1], reference.kick_cycles
        )
        model.load_state_dict(payload["model"])
        history = json.loads(payload.get("history", "[]"))
        meta = json.loads(payload.get("meta", "{}"))
    except (KeyError, TypeError, ValueError, RuntimeError, ConfigError, json.JSONDecodeError) as exc:
        reason = " ".join(str(exc).split())[:200]
        raise FormatError(path, None, f"bad fine-tuning checkpoint ({reason})", _EXPECTED) from None
    model.eval()
    return Checkpoint(
        config,
        clone_config,
        reference,
        model,
        payload.get("optimizer") or None,
        int(payload.get("update", 0)),
        int(payload.get("samples", 0)),
        history,
        meta,
    )
