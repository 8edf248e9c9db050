"""Where the sources stand and where the camera looks: lanes, ghosts, camera presets, colours.

Pure numbers, no server: ``lane_offsets_m`` shifts source i sideways (world y) in "lanes"
layout and not at all in "overlay" (ghosts: every source at its true position, all but the
first drawn translucent); ``camera_pose`` gives (position, look_at) for a preset.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError

LAYOUTS: tuple[str, ...] = ("lanes", "overlay")
CAMERA_PRESETS: tuple[str, ...] = ("side", "behind", "top")
LANE_SPACING_M: float = 1.0
"""Sideways distance between lanes: a Nao is 0.3 m wide, a kick swings the leg ±0.15 m."""
GHOST_OPACITY: float = 0.45
PANEL_PAN: float = 0.15
"""Camera pan to the right, per metre of viewing distance (the control panel covers the right)."""

PALETTE: tuple[tuple[int, int, int], ...] = (
    (228, 26, 28),  # red
    (40, 110, 220),  # blue
    (160, 60, 200),  # purple
    (200, 105, 50),  # orange (a fully saturated orange turns yellow under the browser's lighting)
    (0, 190, 200),  # cyan
    (240, 80, 170),  # pink
    (140, 90, 40),  # brown
    (120, 120, 120),  # grey
)
"""Source colours, far in hue from each other, from the field's green and the ball's white. The
legend and the robots use these same numbers; each keeps its hue on the lit robot in the browser
(tests/test_viewer_browser.py compares the legend's swatch with the robot's pixels)."""
BACKGROUND_RGB: tuple[int, int, int] = (149, 209, 143)
"""Behind the scene: the field's green as the browser draws it at the horizon, so that the field
seems to go on instead of ending in a white strip."""
LABEL_LIFT_M: float = 0.12
"""A source's name floats this far above its robot's highest geom at the start."""
LABEL_ROW_M: float = 0.1
"""Overlaid sources stack their names this far apart."""


def source_color(index: int) -> tuple[int, int, int]:
    return PALETTE[index % len(PALETTE)]


def check_layout(layout: str) -> str:
    if layout not in LAYOUTS:
        raise ConfigError(f"layout {layout!r}; valid: {', '.join(LAYOUTS)}")
    return layout


def lane_offsets_m(n_sources: int, layout: str, spacing_m: float = LANE_SPACING_M) -> np.ndarray:
    """(n, 3) world offsets: source 0 leftmost (+y), lanes centred on y = 0; zeros for overlay."""
    check_layout(layout)
    out = np.zeros((n_sources, 3))
    if layout == "lanes":
        out[:, 1] = spacing_m * ((n_sources - 1) / 2 - np.arange(n_sources))
    return out


def camera_pose(preset: str, offsets_m: np.ndarray, focus_x_m: float = 0.3) -> tuple[np.ndarray, np.ndarray]:
    """(camera position, look-at point) [m] for ``preset`` framing all lanes in ``offsets_m``."""
    if preset not in CAMERA_PRESETS:
        raise ConfigError(f"camera preset {preset!r}; valid: {', '.join(CAMERA_PRESETS)}")
    y = np.asarray(offsets_m, dtype=float)[:, 1] if len(offsets_m) else np.zeros(1)
    y_c, half = float((y.max() + y.min()) / 2), float((y.max() - y.min()) / 2)
    look = np.array([focus_x_m, y_c, 0.25])
    if preset == "side":  # from the right of the kick, raised so that farther lanes show above nearer ones
        pos = np.array([focus_x_m, y.min() - 1.9 - 0.6 * half, 1.6 + 0.5 * half])
    elif preset == "behind":  # from behind the kickers, looking along the kick
        pos = np.array([focus_x_m - 2.4 - 1.4 * half, y_c, 1.0 + 0.2 * half])
    else:  # top: from above, the kick direction pointing up the screen
        pos = np.array([focus_x_m + 0.5 - 0.05, y_c, 3.5 + 1.5 * half])
        look = np.array([focus_x_m + 0.5, y_c, 0.0])
    # pan right, so that the lanes sit in the middle of what the control panel leaves visible
    forward = look - pos
    right = np.cross(forward, [0.0, 0.0, 1.0])
    shift = PANEL_PAN * np.linalg.norm(forward) * right / np.linalg.norm(right)
    return pos + shift, look + shift
