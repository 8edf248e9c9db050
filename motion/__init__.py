"""k2p.motion: robot models, keyframe formats, interpolation, retargeting, datasets, the MuJoCo
kick world, the evaluation protocol and the viewer. Never imports torch.

The shared types are re-exported here; everything else is imported from its own module.
"""

from .errors import ConfigError, FormatError, K2PError
from .keyframe import Execution, Keyframe, KeyframeMotion
from .policy import Action, Observation, Policy
from .report import KickReport, TrialResult
from .rollout import Rollout
from .trajectory import Trajectory

__all__ = [
    "Action",
    "ConfigError",
    "Execution",
    "FormatError",
    "K2PError",
    "Keyframe",
    "KeyframeMotion",
    "KickReport",
    "Observation",
    "Policy",
    "Rollout",
    "Trajectory",
    "TrialResult",
]
