"""The two command laws every kick source shares: joint targets to one velocity command per joint.

* ``reach_velocity`` (FC Portugal's runtime): v = (target − q_pred) / (cycles · dt), where
  q_pred = q + v_prev·dt is where the joint will be once the command already in flight has acted,
  so the target is reached after ``cycles`` cycles.
* ``UTHold`` (UT Austin Villa's runtime): v[rad/s] = scale·(0.15·e + 0.01·(e − e_prev)), e =
  target − measured in degrees; the keyframe player's ``pcontrol`` frames and the hold of the last
  target after a motion's end (keyframe player and cloned policy alike).

Both are plain numpy; the speed clamp is the caller's (it knows the robot type).
"""

from __future__ import annotations

import math

import numpy as np

from .joints import CYCLE_S

UT_P: float = 0.15
"""UT's proportional gain [(rad/s) per degree of error]."""
UT_D: float = 0.01
"""UT's gain on the change of the error since the last cycle [(rad/s) per degree]."""
_DEG = 180.0 / math.pi


def reach_velocity(
    target_rad: np.ndarray,
    q_rad: np.ndarray,
    v_prev_rad_s: np.ndarray,
    cycles: int,
    cycle_s: float = CYCLE_S,
) -> np.ndarray:
    """The velocity that reaches ``target_rad`` in ``cycles`` cycles from the predicted pose."""
    return (target_rad - (q_rad + v_prev_rad_s * cycle_s)) / (cycles * cycle_s)


class UTHold:
    """UT's P-D law with its memory of the last error (degrees, as UT computes it)."""

    def __init__(self) -> None:
        self.e_prev_deg: np.ndarray | None = None

    def reset(self) -> None:
        self.e_prev_deg = None

    def velocity(self, target_rad: np.ndarray, q_rad: np.ndarray, scale: np.ndarray | float = 1.0) -> np.ndarray:
        """The command for this cycle; remembers this cycle's error for the next."""
        e = (target_rad - q_rad) * _DEG
        de = np.zeros_like(e) if self.e_prev_deg is None else e - self.e_prev_deg
        self.e_prev_deg = e
        return scale * (UT_P * e + UT_D * de)

    def track(self, target_rad: np.ndarray, q_rad: np.ndarray) -> None:
        """Remember this cycle's error while another law commands, so that a later hold starts
        from the right error change (UT's controller sees every cycle)."""
        self.e_prev_deg = (target_rad - q_rad) * _DEG
