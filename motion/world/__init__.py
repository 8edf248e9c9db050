"""The SimSpark-like MuJoCo kick world: scene, ball drag, actuation, standing start.

The names below are imported lazily (``motion/_lazy.py``): importing the numpy-only
``motion.world.actuation`` does not load MuJoCo.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .config import WorldConfig
    from .kick_world import KickWorld
    from .scene import build_model, build_spec

__all__ = ["KickWorld", "WorldConfig", "build_model", "build_spec"]

_EXPORTS = {"KickWorld": ".kick_world", "WorldConfig": ".config", "build_model": ".scene", "build_spec": ".scene"}

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
