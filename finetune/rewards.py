"""Reward terms: small pure functions of one cycle's ``StepState``, chosen by name.

Each term returns a float for the cycle; the env sums them with the run's weights and logs each
one as ``reward/<term>``. Distances are along the kick direction (world +x from the ball's start,
toward the target); a ball still moving at the end of an episode is credited with the rest of its
roll under the drag law (``roll_left_m``), so RNR's return is the predicted kick distance.

* ``rnr``: ball progress toward the target this cycle [m] (the ball's velocity toward the target
  times the cycle), plus the predicted rest of the roll at the episode's end;
* ``rrr``: exp(−Σ w_j (q_j − q_ref_j)²): closeness to the reference kick's joint angles, in [0, 1];
* ``lateral``: −|predicted sideways miss| at the episode's end [m];
* ``height``: −(torso drop below its standing height beyond 2 cm) [m];
* ``fall``: −1 on the cycle the robot is found fallen;
* ``backswing``: the team paper's curriculum term: kicking-foot travel backward and up this cycle
  while the ball is untouched [m];
* ``clearance``: −(how far the kicking foot's lowest point is below ``CLEARANCE_M``) [m], each
  cycle of its fast swing (the foot faster than ``SWING_M_S``, the ball not yet touched). Our
  world's swinging toe passes 7–9 mm higher than the server's (docs/fidelity.md, "Kicking-toe
  clearance"; the drift grows with the swing's speed squared): a kick that brushes our field by
  less digs its toe into the server's, and falls. A foot set down slowly is not charged.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from k2p.motion.joints import CYCLE_S

HEIGHT_MARGIN_M: float = 0.02
CLEARANCE_M: float = 0.010
"""The kicking foot's lowest point in its swing, here, that keeps the server's clear of the field:
the server's is 7–9 mm lower at the bottom of the downswing (k2p's kick: +8 mm here, +1 mm there)."""
SWING_M_S: float = 1.0
"""A foot this fast is swinging (k2p's kick: 1.5–2.3 m/s over the last cycles before the ball,
below 0.5 m/s where it sets the foot down before the swing)."""


@dataclass(frozen=True)
class StepState:
    """What a reward term may look at for one cycle (world frame, x toward the target)."""

    ball_prev_world: np.ndarray
    ball_world: np.ndarray
    ball_start_world: np.ndarray
    target_dir: np.ndarray
    """Unit vector (2,) from the ball's start toward the target."""
    q_rad: np.ndarray
    q_ref_rad: np.ndarray
    joint_weights: np.ndarray
    torso_height_m: float
    stand_height_m: float
    foot_prev_world: np.ndarray
    foot_world: np.ndarray
    foot_lowest_m: float
    """The kicking foot's lowest point above the field [m]."""
    ball_touched: bool
    fell: bool
    terminal: bool
    roll_left_m: np.ndarray
    """Predicted further roll of the ball (2,) [m] if it were left alone now (only read on the
    terminal cycle)."""


def rnr(s: StepState) -> float:
    progress = float((s.ball_world[:2] - s.ball_prev_world[:2]) @ s.target_dir)
    if s.terminal:
        progress += float(s.roll_left_m @ s.target_dir)
    return progress


def rrr(s: StepState) -> float:
    e = s.q_rad - s.q_ref_rad
    return float(np.exp(-float(s.joint_weights @ (e * e))))


def lateral(s: StepState) -> float:
    if not s.terminal:
        return 0.0
    end = s.ball_world[:2] + s.roll_left_m - s.ball_start_world[:2]
    side = np.array([-s.target_dir[1], s.target_dir[0]])
    return -abs(float(end @ side))


def height(s: StepState) -> float:
    return -max(0.0, s.stand_height_m - s.torso_height_m - HEIGHT_MARGIN_M)


def fall(s: StepState) -> float:
    return -1.0 if s.fell else 0.0


def backswing(s: StepState) -> float:
    if s.ball_touched:
        return 0.0
    d = s.foot_world - s.foot_prev_world
    return float(-d[:2] @ s.target_dir + d[2])


def clearance(s: StepState) -> float:
    speed = float(np.linalg.norm(s.foot_world - s.foot_prev_world)) / CYCLE_S
    if s.ball_touched or speed < SWING_M_S:
        return 0.0
    return -max(0.0, CLEARANCE_M - s.foot_lowest_m)


TERMS: dict[str, Callable[[StepState], float]] = {
    "rnr": rnr,
    "rrr": rrr,
    "lateral": lateral,
    "height": height,
    "fall": fall,
    "backswing": backswing,
    "clearance": clearance,
}


def curriculum_weights(progress: float) -> dict[str, float]:
    """The three-phase curriculum of the from-scratch team kick, by training progress in [0, 1]:
    first the back swing (and balance), then the back swing and the ball, then the ball alone."""
    if progress < 1 / 3:
        return {"backswing": 1.0, "rnr": 0.0}
    if progress < 2 / 3:
        return {"backswing": 0.5, "rnr": 1.0}
    return {"backswing": 0.0, "rnr": 1.0}
