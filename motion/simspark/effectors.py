"""What the robot's agent says: the server's effector messages, formatted.

Joint commands go to the hinge effectors (perceptor name with ``j`` → ``e``: ``llj3`` → ``lle3``,
``hj1`` → ``he1``) as angular velocities in rad/s, with the perceptor's sign: the canonical
joint ids and signs are the server's (motion/joints.py), so a command passes unchanged. The
server clamps it to the joint's speed limit and applies it one cycle later.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigError
from ..joints import check_robot_type

SYN: str = "(syn)"
"""Sync mode: "this agent is done with the cycle"."""


def effector_name(joint: str) -> str:
    """The hinge effector of a perceptor id: ``llj3`` → ``lle3``, ``hj2`` → ``he2``."""
    if len(joint) < 3 or joint[-2] != "j" or not joint[-1].isdigit():
        raise ConfigError(f"joint {joint!r} is not a perceptor id such as llj3 or hj1")
    return joint[:-2] + "e" + joint[-1]


def scene_message(robot_type: int) -> str:
    return f"(scene rsg/agent/nao/nao_hetero.rsg {check_robot_type(robot_type)})"


def init_message(unum: int, team: str) -> str:
    if not (1 <= unum <= 11) or not team or not team.isalnum():
        raise ConfigError(f"init needs a uniform number 1-11 and an alphanumeric team name, got {unum!r}, {team!r}")
    return f"(init (unum {unum})(teamname {team}))"


def beam_message(x_m: float, y_m: float, yaw_deg: float) -> str:
    """Beam to field (x, y), facing ``yaw_deg`` (0 = field +x); only before kick-off."""
    return f"(beam {_num(x_m)} {_num(y_m)} {_num(yaw_deg)})"


def joint_velocity_message(effectors: tuple[str, ...], velocity_rad_s: np.ndarray) -> str:
    """One command per joint: ``(he1 0.1)(he2 -0.3)…`` [rad/s]."""
    v = np.asarray(velocity_rad_s, dtype=float)
    if v.shape != (len(effectors),) or not np.all(np.isfinite(v)):
        raise ConfigError(f"joint velocity command must be {len(effectors)} finite numbers, got {v!r}")
    return "".join(f"({e} {_num(x)})" for e, x in zip(effectors, v.tolist(), strict=True))


def _num(x: float) -> str:
    if not math.isfinite(x):
        raise ConfigError(f"a server message needs finite numbers, got {x!r}")
    return f"{x:.6g}"
