"""Clone checkpoints: one ``torch.save``'d dict of plain values, tensors and JSON strings.

    {"kind": "k2p-clone", "schema_version": 1,
     "config": CloneConfig as JSON, "meta": training provenance as JSON,
     "state_dict": {name: tensor}}

Nothing in it needs pickled classes, so it loads with ``torch.load(weights_only=True)``; it is
written atomically (k2p.motion.fileio). A file that is not such a dict, or whose weights do not
fit its config, raises a one-line ``FormatError`` naming the file and what is wrong.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import torch

from k2p.motion.errors import ConfigError, FormatError
from k2p.motion.fileio import write_with
from k2p.motion.joints import is_nao, robot_label

from .network import CloneConfig, CloneNet

CHECKPOINT_KIND = "k2p-clone"
CHECKPOINT_SCHEMA_VERSION = 1
_EXPECTED = "a .pt checkpoint written by `k2p clone`"


@dataclass(frozen=True)
class Clone:
    """A loaded (or freshly trained) clone: its net (in eval mode) and provenance."""

    net: CloneNet
    meta: dict = field(default_factory=dict, compare=False)

    @property
    def config(self) -> CloneConfig:
        return self.net.config


def save_checkpoint(path: str | Path, net: CloneNet, meta: dict | None = None) -> None:
    """Write ``net`` (config + weights + normalisation) and ``meta`` (JSON-able) to ``path``."""
    payload = {
        "kind": CHECKPOINT_KIND,
        "schema_version": CHECKPOINT_SCHEMA_VERSION,
        "config": net.config.to_json(),
        "meta": json.dumps(meta or {}, sort_keys=True),
        "state_dict": {k: v.detach().clone().contiguous() for k, v in net.state_dict().items()},
    }
    write_with(path, lambda f: torch.save(payload, f))


def load_checkpoint(path: str | Path) -> Clone:
    """Read a checkpoint with ``weights_only=True``; see the module docstring for the errors."""
    path = Path(path)
    if path.is_dir():
        raise FormatError(path, None, "is a folder", _EXPECTED)
    if not path.is_file():
        raise FormatError(path, None, "no such file", _EXPECTED)
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises RuntimeError, UnpicklingError, EOFError, zip errors...
        raise FormatError(path, None, _load_failure(exc), _EXPECTED) from None
    if not isinstance(payload, dict) or payload.get("kind") != CHECKPOINT_KIND:
        kind = payload.get("kind") if isinstance(payload, dict) else type(payload).__name__
        raise FormatError(path, None, f"checkpoint kind is {kind!r}", f"kind {CHECKPOINT_KIND!r} ({_EXPECTED})")
    if payload.get("schema_version") != CHECKPOINT_SCHEMA_VERSION:
        raise FormatError(
            path, None, f"schema version {payload.get('schema_version')!r}", f"version {CHECKPOINT_SCHEMA_VERSION}"
        )
    try:
        config = CloneConfig.from_json(payload["config"])
        meta = json.loads(payload.get("meta", "{}"))
    except (KeyError, TypeError, json.JSONDecodeError, ConfigError) as exc:
        raise FormatError(path, None, f"bad clone config ({exc})", "the JSON of a CloneConfig") from None
    state = payload.get("state_dict")
    if not isinstance(state, dict):
        raise FormatError(path, None, "no state_dict", _EXPECTED)
    net = CloneNet(config)
    _check_state(path, net, state)
    net.load_state_dict(state)
    net.eval()
    return Clone(net, meta)


def _load_failure(exc: Exception) -> str:
    """What is wrong with a file torch.load refused, in our words (torch's own messages give
    advice about its internals: weights_only, inline_container.cc)."""
    import pickle

    text = str(exc)
    if isinstance(exc, pickle.UnpicklingError) or "weights_only" in text or "Weights only" in text:
        return (
            "it holds Python objects other than tensors and plain values, which k2p does not load "
            "(a k2p checkpoint never does)"
        )
    if isinstance(exc, PermissionError):
        return "cannot read it (permission denied)"
    if (
        isinstance(exc, (EOFError, OSError))
        or "inline_container" in text
        or "PytorchStreamReader" in text
        or "zip" in text.lower()
    ):
        return "not a complete torch checkpoint (truncated, or not a torch zip archive)"
    return f"not a readable torch checkpoint ({type(exc).__name__})"


def _check_state(path: Path, net: CloneNet, state: dict) -> None:
    expected = net.state_dict()
    missing = sorted(set(expected) - set(state))
    unexpected = sorted(set(state) - set(expected))
    if missing or unexpected:
        parts = []
        if missing:
            parts.append(f"missing {', '.join(missing)}")
        if unexpected:
            parts.append(f"unexpected {', '.join(unexpected)}")
        raise FormatError(path, None, f"weights do not match the config ({'; '.join(parts)})", _EXPECTED)
    for name, value in expected.items():
        got = state[name]
        if not isinstance(got, torch.Tensor) or got.shape != value.shape:
            shape = tuple(got.shape) if isinstance(got, torch.Tensor) else type(got).__name__
            raise FormatError(
                path,
                None,
                f"weight {name} has shape {shape} but the config ({config_summary(net.config)}) "
                f"needs {tuple(value.shape)}",
                _EXPECTED,
            )
        if not torch.isfinite(got).all() and not name.startswith("in_"):
            raise FormatError(path, None, f"weight {name} has non-finite values", _EXPECTED)


def config_summary(config: CloneConfig) -> str:
    """``type 0, input time, 1-75-50-23`` (``T1, ...`` for the T1)."""
    sizes = "-".join(str(s) for s in (config.n_inputs, *config.hidden, config.n_outputs))
    robot = f"type {config.robot_type}" if is_nao(config.robot_type) else robot_label(config.robot_type)
    return f"{robot}, input {config.input}, {sizes}"


def describe_checkpoint(path: str | Path) -> dict:
    """JSON-able summary of a checkpoint for ``k2p info``."""
    clone = load_checkpoint(path)
    c = clone.config
    training = clone.meta.get("training", {})
    return {
        "file": str(path),
        "kind": "checkpoint",
        "architecture": config_summary(c),
        "parameters": clone.net.n_parameters(),
        "robot_type": c.robot_type,
        "input": c.input,
        "duration_s": c.duration_s,
        "source": c.source,
        **{k: training[k] for k in ("epochs", "mae_rad", "max_error_rad", "wall_s", "seed") if k in training},
    }
