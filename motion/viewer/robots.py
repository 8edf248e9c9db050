"""The robots the viewer draws and simulates: per robot, the scene its rollouts replay in and the
world its sources run in.

A robot is a row of ``ROBOTS``: the Nao's kick world (a body type 0-4, the field lines on), or
the T1's (``motion/t1``: rcsssmj's soccer world with the T1 attached as the server attaches it).
The viewer draws whatever the scene's robot geoms are (geometry.py), so a robot is the model it
comes in, not a case of the viewer's.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mujoco

from ..joints import RobotId, check_robot, is_nao, nao_type
from ..t1.sim import BALL_RADIUS_M as T1_BALL_RADIUS_M
from ..world.ball import BALL_RADIUS_M as NAO_BALL_RADIUS_M


@dataclass(frozen=True)
class RobotScene:
    """How a robot's rollouts are drawn and its sources simulated."""

    build: Callable[[RobotId], mujoco.MjModel]
    """The compiled scene (field, robot, ball) whose ``qpos`` a rollout of the robot records."""
    torso_body: str
    """The robot's root body in that scene (everything under it is the robot)."""
    make_world: Callable[[Any], Any]
    """The simulator (``KickSimulator``) of a world config."""
    plot_joint: str
    """The joint plotted unless told otherwise: the right hip pitch (the kicking leg's swing)."""
    ball_radius_m: float
    """The scene's ball (a recording's ball height is measured from its bottom)."""
    ball_body: str = "ball"


def _nao_scene(robot: RobotId) -> mujoco.MjModel:
    from ..world.config import WorldConfig
    from ..world.scene import build_model

    return build_model(WorldConfig(robot_type=nao_type(robot), field_lines=True))


def _nao_world(config):
    from ..world.kick_world import KickWorld

    return KickWorld(config)


def _t1_scene(robot: RobotId) -> mujoco.MjModel:
    from ..t1.world import build_model

    return build_model()


def _t1_world(config):
    from ..t1.world import T1KickWorld

    return T1KickWorld(config)


NAO = RobotScene(_nao_scene, "torso", _nao_world, "rlj3", ball_radius_m=NAO_BALL_RADIUS_M)
T1 = RobotScene(_t1_scene, "r-1-1-torso", _t1_world, "rle1", ball_radius_m=T1_BALL_RADIUS_M)
"""The T1's torso: ``t1.world.PREFIX`` + ``torso``, the server's name for player 1's."""


def robot_scene(robot: RobotId) -> RobotScene:
    """The row of a robot (a Nao body type 0-4 or ``"t1"``)."""
    return NAO if is_nao(check_robot(robot)) else T1
