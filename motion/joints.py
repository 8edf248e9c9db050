"""Canonical joints of every robot: ids, order, ranges and speed limits per Nao body type and the T1.

Ids are the server's perceptor names in one fixed order (DESIGN.md): hj1 hj2, laj1-4, raj1-4,
llj1-6, rlj1-6, and llj7 rlj7 on type 4. Ranges are the server's, in degrees in the table and
radians everywhere else (nao-model-facts.md §1.2, §2.1).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from .errors import ConfigError
from .t1 import table as t1_table
from .t1.table import ROBOT as T1

ROBOT_TYPES: tuple[int, ...] = (0, 1, 2, 3, 4)
"""The simulated Nao's body types."""

RobotId = int | str
"""A robot: a Nao body type 0-4, or a named robot of another server (``"t1"``, RCSSServerMJ's
Booster T1, ``motion/t1``). Every table below takes either."""

ROBOTS: tuple[RobotId, ...] = (*ROBOT_TYPES, T1)

ACTUATIONS: tuple[str, ...] = ("velocity", "pd")
"""How a robot's server takes a joint command: ``velocity`` (SimSpark: one angular velocity per
joint and cycle, ``Action.joint_velocity_rad_s``), ``pd`` (RCSSServerMJ: a PD servo towards
``Action.q_target_rad`` and ``Action.joint_velocity_rad_s``, gains per joint)."""

CYCLE_S: float = 0.02
"""The server's control cycle [s]."""

MAX_SPEED_RAD_S: float = math.radians(351.77)
"""The server's joint speed limit, 6.1395 rad/s (7.035 deg per cycle)."""

MAX_TORQUE_NM: float = 10.0
"""ODE hinge motor force cap (dParamFMax) [N·m]."""

# id: (min_deg, max_deg), raw SimSpark convention.
_RANGES_DEG: dict[str, tuple[float, float]] = {
    "hj1": (-120.0, 120.0),
    "hj2": (-45.0, 45.0),
    "laj1": (-120.0, 120.0),
    "laj2": (-1.0, 95.0),
    "laj3": (-120.0, 120.0),
    "laj4": (-90.0, 1.0),
    "raj1": (-120.0, 120.0),
    "raj2": (-95.0, 1.0),
    "raj3": (-120.0, 120.0),
    "raj4": (-1.0, 90.0),
    "llj1": (-90.0, 1.0),
    "llj2": (-25.0, 45.0),
    "llj3": (-25.0, 100.0),
    "llj4": (-130.0, 1.0),
    "llj5": (-45.0, 75.0),
    "llj6": (-45.0, 25.0),
    "rlj1": (-90.0, 1.0),
    "rlj2": (-45.0, 25.0),
    "rlj3": (-25.0, 100.0),
    "rlj4": (-130.0, 1.0),
    "rlj5": (-45.0, 75.0),
    "rlj6": (-25.0, 45.0),
    "llj7": (-1.0, 70.0),
    "rlj7": (-1.0, 70.0),
}

JOINTS_22: tuple[str, ...] = tuple(j for j in _RANGES_DEG if not j.endswith("7"))
JOINTS_24: tuple[str, ...] = JOINTS_22 + ("llj7", "rlj7")

UT_ARMS_DEG: Mapping[str, float] = MappingProxyType(
    {"laj1": -50.0, "laj2": 30.0, "laj3": 0.0, "laj4": -50.0, "raj1": -50.0, "raj2": -30.0, "raj3": 0.0, "raj4": 50.0}
)
"""UT Austin Villa's default arms, raw SimSpark angles [deg] (nao-model-facts.md §6.1): its
`reset` pose for the arms and our standing start's."""

# Type 2's ankle exceptions [rad/s] (nao-model-facts.md §2.1).
_TYPE2_SPEED_RAD_S = {"llj5": 8.80667, "rlj5": 8.80667, "llj6": 3.47234, "rlj6": 3.47234}


@dataclass(frozen=True)
class JointInfo:
    """One hinge of one body type."""

    name: str
    min_rad: float
    max_rad: float
    max_speed_rad_s: float


def check_robot_type(robot_type: int) -> int:
    """A Nao body type 0-4 (the T1 is not one: use ``check_robot`` where any robot will do)."""
    if robot_type not in ROBOT_TYPES or isinstance(robot_type, (bool, str)):
        raise ConfigError(f"robot type {robot_type!r} does not exist; valid: 0, 1, 2, 3, 4")
    return int(robot_type)


def check_robot(robot: RobotId) -> RobotId:
    """Any robot k2p knows: a Nao body type 0-4 or ``"t1"``."""
    if isinstance(robot, str):
        if robot.lower() == T1:
            return T1
        raise ConfigError(f"robot {robot!r} does not exist; valid: 0, 1, 2, 3, 4 (Nao body types), t1")
    return check_robot_type(robot)


def is_nao(robot: RobotId) -> bool:
    return not isinstance(robot, str)


def nao_type(robot: RobotId, what: str = "this") -> int:
    """The Nao body type of ``robot``; a one-line error naming ``what`` needs one otherwise."""
    if isinstance(robot, str):
        raise ConfigError(f"{what} needs a Nao body type (0-4); robot {robot!r} is not a Nao")
    return check_robot_type(robot)


def robot_label(robot: RobotId) -> str:
    """ "type-0 Nao" or "T1", for messages."""
    return "T1" if check_robot(robot) == T1 else f"type-{robot} Nao"


def actuation_kind(robot: RobotId) -> str:
    """``velocity`` for the Nao (SimSpark), ``pd`` for the T1 (RCSSServerMJ); see ``ACTUATIONS``."""
    return "pd" if check_robot(robot) == T1 else "velocity"


def joint_names(robot_type: RobotId) -> tuple[str, ...]:
    """Joint ids of a robot in canonical order (Nao: 22, or 24 with toes on type 4; T1: 23)."""
    robot = check_robot(robot_type)
    if robot == T1:
        return t1_table.JOINT_NAMES
    return JOINTS_24 if robot == 4 else JOINTS_22


def joint_info(robot_type: RobotId, name: str) -> JointInfo:
    names = joint_names(robot_type)
    if name not in names:
        raise ConfigError(f"joint {name!r} is not on a {robot_label(robot_type)}; valid: {' '.join(names)}")
    if robot_type == T1:
        j = t1_table.joint(name)
        return JointInfo(name, j.min_rad, j.max_rad, t1_table.MAX_SPEED_RAD_S)
    lo, hi = _RANGES_DEG[name]
    speed = _TYPE2_SPEED_RAD_S.get(name, MAX_SPEED_RAD_S) if robot_type == 2 else MAX_SPEED_RAD_S
    return JointInfo(name, math.radians(lo), math.radians(hi), speed)


def joint_table(robot_type: RobotId) -> tuple[JointInfo, ...]:
    return tuple(joint_info(robot_type, n) for n in joint_names(robot_type))


def limits_rad(robot_type: RobotId) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) joint limits [rad], canonical order."""
    table = joint_table(robot_type)
    return np.array([j.min_rad for j in table]), np.array([j.max_rad for j in table])


def max_speed_rad_s(robot_type: RobotId) -> np.ndarray:
    """Per-joint speed limit [rad/s], canonical order."""
    return np.array([j.max_speed_rad_s for j in joint_table(robot_type)])


def mirror_name(name: str) -> str:
    """The joint on the other side (hj* map to themselves)."""
    if name[0] == "l":
        return "r" + name[1:]
    if name[0] == "r":
        return "l" + name[1:]
    return name


MIRROR_NEGATED: frozenset[str] = frozenset(
    ["laj2", "laj3", "laj4", "raj2", "raj3", "raj4", "llj2", "llj6", "rlj2", "rlj6", "hj1"]
)
"""Joints whose raw angle changes sign under a physical left/right mirror (nao-model-facts §6.2;
hj1, the neck yaw, too, since a full mirror turns the head the other way)."""
