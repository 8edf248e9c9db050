"""k2p.imitation: the cloning network, its training and the cloned policy (imports motion, torch).

See docs/cloning.md. The main names are re-exported here, imported on first use (PEP 562), so
that ``k2p.imitation.sources`` (the kick-source kinds this package registers) can be imported
without torch; each name lives in its own module (``train`` is the module ``k2p.imitation.train``:
its function of the same name is imported from there).
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "Clone": "checkpoint",
    "load_checkpoint": "checkpoint",
    "save_checkpoint": "checkpoint",
    "CloneSamples": "data",
    "samples_from_arrays": "data",
    "samples_from_dataset": "data",
    "CloneConfig": "network",
    "CloneNet": "network",
    "ClonePolicy": "policy",
    "load_clone_policy": "policy",
    "TrainConfig": "train",
    "TrainResult": "train",
    "clone_dataset": "train",
    "fit": "train",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
