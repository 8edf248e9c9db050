"""k2p.imitation: the cloning network, its training and the cloned policy (imports motion, torch).

See docs/cloning.md. The main names are re-exported here; each lives in its own module.
"""

from .checkpoint import Clone, load_checkpoint, save_checkpoint
from .data import CloneSamples, samples_from_arrays, samples_from_dataset
from .network import CloneConfig, CloneNet
from .policy import ClonePolicy, load_clone_policy
from .train import TrainConfig, TrainResult, clone_dataset, fit, train

__all__ = [
    "Clone",
    "CloneConfig",
    "CloneNet",
    "ClonePolicy",
    "CloneSamples",
    "TrainConfig",
    "TrainResult",
    "clone_dataset",
    "fit",
    "load_checkpoint",
    "load_clone_policy",
    "samples_from_arrays",
    "samples_from_dataset",
    "save_checkpoint",
    "train",
]
