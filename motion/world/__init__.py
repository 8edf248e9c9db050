"""The SimSpark-like MuJoCo kick world: scene, ball drag, actuation, standing start."""

from .config import WorldConfig
from .kick_world import KickWorld
from .scene import build_model, build_spec

__all__ = ["KickWorld", "WorldConfig", "build_model", "build_spec"]
