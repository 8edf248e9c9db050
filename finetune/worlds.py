"""The kick world fine-tuning trains in, per robot: its config class, the world, the kicking foot.

A robot is a row of ``WORLDS`` (the Nao's kick world, the T1's own fast world of ``motion/t1``),
so the env, the config and the command line take the T1 like a Nao body type. The T1's world is
imported when it is made (it reads the model files of the installed ``rcsssmj``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from k2p.motion.joints import check_robot, is_nao


@dataclass(frozen=True)
class RobotWorld:
    """How one robot's kick world is configured and made."""

    config_class: Callable[[], type]
    """The world's frozen config dataclass (it has ``robot_type`` and ``ball_offset_range_m``)."""
    make: Callable[[Any], Any]
    """The world for a config (a ``KickSimulator``)."""
    right_foot_body: Callable[[Any], int]
    """The model body id of the right foot (the kicking foot the env puts the ball before)."""


def _nao_config() -> type:
    from k2p.motion.world.config import WorldConfig

    return WorldConfig


def _nao_world(config):
    from k2p.motion.world.kick_world import KickWorld

    return KickWorld(config)


def _t1_config() -> type:
    from k2p.motion.t1.sim import T1WorldConfig

    return T1WorldConfig


def _t1_world(config):
    from k2p.motion.t1.world import T1KickWorld

    return T1KickWorld(config)


NAO = RobotWorld(_nao_config, _nao_world, lambda world: world.model.body("rfoot").id)
T1 = RobotWorld(_t1_config, _t1_world, lambda world: world.foot_body_id("right"))


def robot_world(robot) -> RobotWorld:
    """The row of a robot (a Nao body type 0-4 or ``"t1"``)."""
    return NAO if is_nao(check_robot(robot)) else T1


def world_config(robot, **fields):
    """The default world config of ``robot`` with ``fields`` changed."""
    return robot_world(robot).config_class()(robot_type=check_robot(robot), **fields)


def world_config_from_dict(data: dict):
    """A world config from its JSON form (``dataclasses.asdict``), the class from its robot."""
    cls = robot_world(data.get("robot_type", 0)).config_class()
    return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})
