"""The Viser web viewer (`k2p view`): kicks side by side, read from Rollouts only (docs/viewer.md).

The names are imported lazily (``motion/_lazy.py``), so that a light module of the viewer
does not load viser and MuJoCo.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .app import KickViewer, update_rate
    from .geometry import GeomTrack, Shapes, robot_shapes, track_geoms
    from .layout import CAMERA_PRESETS, LAYOUTS, PALETTE, camera_pose, lane_offsets_m, source_color
    from .sources import EpisodeStats, ViewerSource, rollout_source, simulate_source

__all__ = [
    "CAMERA_PRESETS",
    "EpisodeStats",
    "GeomTrack",
    "KickViewer",
    "LAYOUTS",
    "PALETTE",
    "Shapes",
    "ViewerSource",
    "camera_pose",
    "lane_offsets_m",
    "robot_shapes",
    "rollout_source",
    "simulate_source",
    "source_color",
    "track_geoms",
    "update_rate",
]

_EXPORTS = {
    "CAMERA_PRESETS": ".layout",
    "EpisodeStats": ".sources",
    "GeomTrack": ".geometry",
    "KickViewer": ".app",
    "LAYOUTS": ".layout",
    "PALETTE": ".layout",
    "Shapes": ".geometry",
    "ViewerSource": ".sources",
    "camera_pose": ".layout",
    "lane_offsets_m": ".layout",
    "robot_shapes": ".geometry",
    "rollout_source": ".sources",
    "simulate_source": ".sources",
    "source_color": ".layout",
    "track_geoms": ".geometry",
    "update_rate": ".app",
}

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
