"""The Viser web viewer (`k2p view`): kicks side by side, read from Rollouts only (docs/viewer.md)."""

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
