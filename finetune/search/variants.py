"""The three kick parameters of a look-up table, defined precisely.

* strength ``s`` (no unit): a scale on the kick phase's joint excursions. The kick phase is a
  run of frames (``--kick-frames F-G``; by default the one frame whose targets move the kicking
  leg the most: the largest sum of |target − the target carried from the frame before| over the
  right leg's joints). Each target t of those frames becomes p + s·(t − p), p the joint's target
  carried into the phase, clamped to the joint range; s = 1 is the file's kick, s < 1 a shorter
  swing (and, where the runtime ties speed to distance, a slower one).
* offset ``o`` [m]: the ball's lateral offset from the kicking foot's centre line, + to the left
  (``WorldConfig.ball_lateral_m``; the protocol's random ± offset comes on top).
* approach angle ``a`` [rad]: the robot's yaw relative to the x axis of the target frame (+ turned
  left). The ball rests at R(a)·p where p is its rest point in the robot's frame (x forward). This
  one is applied, not simulated: a yawed robot on a flat field is the same kick turned. (It is
  exact for isotropic contact; MuJoCo's pyramidal friction cones and ODE's friction pyramid are
  not quite isotropic, which this does not model.)
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from k2p.motion.errors import ConfigError
from k2p.motion.joints import joint_info
from k2p.motion.keyframe import KeyframeMotion

_LEGS = {"right": tuple(f"rlj{i}" for i in range(1, 8)), "left": tuple(f"llj{i}" for i in range(1, 8))}


def _carried(motion: KeyframeMotion) -> np.ndarray:
    from k2p.motion.world.stand import standing_pose_rad  # lazy: the world imports MuJoCo

    start = standing_pose_rad(motion.robot_type)
    return np.vstack([start, motion.target_table_rad(start)])


def kick_frame(motion: KeyframeMotion, leg: str = "right") -> int:
    """Index (from 0) of the frame that moves the kicking leg the most (module docstring)."""
    if leg not in _LEGS:
        raise ConfigError(f"kicking leg {leg!r}; valid: {', '.join(_LEGS)}")
    table = _carried(motion)
    names = motion.joint_names
    cols = [names.index(j) for j in _LEGS[leg] if j in names]
    excursion = np.abs(np.diff(table[:, cols], axis=0)).sum(axis=1)
    return int(np.argmax(excursion))


def scaled_kick(motion: KeyframeMotion, strength: float, frame: int, last: int | None = None) -> KeyframeMotion:
    """The motion with the kick phase, frames ``frame``..``last`` (from 0, inclusive; default
    the one frame), scaled by ``strength``: each of their targets t becomes p + s·(t − p), p the
    target carried into the phase (module docstring), clamped to the joint range."""
    last = frame if last is None else last
    if not (math.isfinite(strength) and strength >= 0):
        raise ConfigError(f"strength must be a number >= 0, got {strength!r}")
    if not 0 <= frame <= last < len(motion.frames):
        raise ConfigError(f"kick frames {frame + 1}-{last + 1} are not in 1..{len(motion.frames)}")
    prev = _carried(motion)[frame]
    index = {j: i for i, j in enumerate(motion.joint_names)}
    frames = list(motion.frames)
    for k in range(frame, last + 1):
        targets = {}
        for joint, target in motion.frames[k].targets_rad.items():
            info = joint_info(motion.robot_type, joint)
            p = prev[index[joint]]
            targets[joint] = min(info.max_rad, max(info.min_rad, (1.0 - strength) * p + strength * target))
        frames[k] = replace(frames[k], targets_rad=targets)
    return replace(motion, frames=tuple(frames))


def parse_frames(text: str, n_frames: int) -> tuple[int, int]:
    """``F`` or ``F-G`` (from 1, inclusive) -> (first, last) from 0."""
    try:
        a, _, b = text.partition("-")
        first, last = int(a), int(b or a)
    except ValueError:
        raise ConfigError(f"--kick-frames {text!r}: expected F or F-G (frame numbers from 1)") from None
    if not 1 <= first <= last <= n_frames:
        raise ConfigError(f"--kick-frames {text!r}: frames must be in 1..{n_frames}, first <= last")
    return first - 1, last - 1


def turned(point_xy: np.ndarray, angle_rad: np.ndarray | float) -> np.ndarray:
    """R(a)·p for points (..., 2) and angles broadcast against them."""
    p = np.asarray(point_xy, dtype=float)
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    return np.stack([c * p[..., 0] - s * p[..., 1], s * p[..., 0] + c * p[..., 1]], axis=-1)
