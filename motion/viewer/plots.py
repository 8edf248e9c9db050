"""What the joint plots show: the time window where the kick happens and a value range with room
for the axis labels.

A kick moves the joints for about a second of an episode that runs on until the ball has
stopped (several seconds); plotted over the whole episode the kick is a thin spike. The window
is where any executed joint angle moves faster than ``ACTIVE_SPEED_RAD_S`` in any source (keyframe
targets jump and then hold, so the executed motion says where the kick is), widened by a margin,
the same for every source so that their plots line up.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..rollout import Rollout

ACTIVE_SPEED_RAD_S: float = 0.5
"""A joint moving faster than this (29 deg/s) is the motion at work; standing still and a
network's small corrections stay below it."""
MARGIN_BEFORE_S: float = 0.3
MARGIN_AFTER_S: float = 0.6
"""After the last target move the joints still settle and the robot may fall: show that too."""
RANGE_PAD: float = 0.12
"""Headroom above and below the plotted values, as a fraction of their span."""
MIN_PAD_DEG: float = 3.0


def kick_window_s(rollouts: Sequence[Rollout]) -> tuple[float, float]:
    """(start, end) [s] of the plotted window: every source's active motion with the margins,
    clamped to the episodes; the whole episode when no joint ever moves."""
    end_s = max(float(r.time_s[-1]) for r in rollouts)
    starts, ends = [], []
    for r in rollouts:
        active = _active_steps(r)
        if active.size:
            starts.append(float(r.time_s[active[0]]))
            ends.append(float(r.time_s[min(active[-1] + 1, r.steps - 1)]))
    if not starts:
        return 0.0, end_s
    return max(0.0, min(starts) - MARGIN_BEFORE_S), min(end_s, max(ends) + MARGIN_AFTER_S)


def _active_steps(rollout: Rollout) -> np.ndarray:
    q = np.asarray(rollout.q_rad, dtype=float)
    if len(q) < 2:
        return np.zeros(0, dtype=int)
    dt_s = float(rollout.dt_s) if rollout.dt_s else float(np.diff(rollout.time_s).mean())
    speed = np.abs(np.diff(q, axis=0)).max(axis=1) / dt_s
    return np.flatnonzero(speed > ACTIVE_SPEED_RAD_S)


def padded_range(values: Sequence[np.ndarray]) -> tuple[float, float]:
    """(low, high) holding every finite value with ``RANGE_PAD`` headroom (at least
    ``MIN_PAD_DEG``) on both sides, so that the top and bottom tick labels sit inside the plot."""
    finite = np.concatenate([np.asarray(v, dtype=float).ravel() for v in values])
    finite = finite[np.isfinite(finite)]
    if not finite.size:
        return -1.0, 1.0
    lo, hi = float(finite.min()), float(finite.max())
    pad = max(RANGE_PAD * (hi - lo), MIN_PAD_DEG)
    return lo - pad, hi + pad
