"""The world fine-tuning trains in, per robot and simulator: its config class, the world, the
kicking foot (its position and its sole's lowest point).

A row (``RobotWorld``) is one robot in one simulator: the Nao in our MuJoCo kick world or in the
league's server (rcssserver3d, ``SimSparkWorld``: one local server per env), the T1 in its own
fast world of ``motion/t1``. So the env, the config and the command line take the T1 like a Nao
body type, and the server like our world. The T1's world is imported when it is made (it reads
the model files of the installed ``rcsssmj``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from k2p.motion.errors import ConfigError
from k2p.motion.joints import check_robot, is_nao

SIMULATORS: tuple[str, ...] = ("mujoco", "simspark", "mujoco+simspark")
"""Where a run trains: our MuJoCo kick world (the T1's own world for the T1), the league's server
rcssserver3d (the Nao only: the server has no T1), or both, half the envs in each
(``env_simulator``), so that one update's kicks come from both worlds."""
WORLDS: tuple[str, ...] = ("mujoco", "simspark")
"""The simulators one env kicks in."""


def env_simulator(sim: str, env_index: int, workers: int) -> str:
    """The simulator env ``env_index`` of a run kicks in: ``sim`` itself, or for
    ``mujoco+simspark`` every other env of each worker's round-robin share (envs ``w``,
    ``w + workers``, ...), so each worker holds as many envs of one world as of the other."""
    if sim != "mujoco+simspark":
        return sim
    return WORLDS[(env_index // workers) % 2]


@dataclass(frozen=True)
class RobotWorld:
    """How one robot's kick world is configured and made."""

    config_class: Callable[[], type]
    """The world's frozen config dataclass (it has ``robot_type`` and ``ball_offset_range_m``)."""
    make: Callable[[Any], Any]
    """The world for a config (a ``KickSimulator``)."""
    right_foot: Callable[[Any], Callable[[], np.ndarray]]
    """For a world, a reader of its right foot's position (3,) [m, world] (the kicking foot the env
    puts the ball before)."""
    right_sole_z: Callable[[Any], Callable[[], float]]
    """For a world, a reader of the lowest point of its right foot's colliders above the field [m]
    (the ``clearance`` reward)."""


def _nao_config() -> type:
    from k2p.motion.world.config import WorldConfig

    return WorldConfig


def _nao_world(config):
    from k2p.motion.world.kick_world import KickWorld

    return KickWorld(config)


def _nao_foot(world) -> Callable[[], np.ndarray]:
    i = world.model.body("rfoot").id
    return lambda: world.data.xpos[i]


def _nao_sole_z(world) -> Callable[[], float]:
    """The lowest corner of our right foot (and toe) boxes, where our joints put them."""
    from k2p.motion.world.placement import lowest_point_z

    m, d, geoms = world.model, world.data, world.foot_geoms[1]
    return lambda: min(lowest_point_z(m, d, g) for g in geoms)


def _simspark_world(config):
    from k2p.motion.simspark.world import SimSparkWorld

    return SimSparkWorld(config)


def _simspark_foot(world) -> Callable[[], np.ndarray]:
    """The centre of the server's right foot part (its full scene, every cycle), in the world frame."""
    return lambda: world.snapshot.robot_parts["rfoot"][:3, 3] - world.spot_field


def _simspark_sole_z(world) -> Callable[[], float]:
    """The lowest corner of the server's right foot (and toe) boxes above the field."""
    from k2p.motion.simspark.frames import box_corners_world
    from k2p.motion.simspark.world import sole_sizes

    sizes = {p: s for p, s in sole_sizes(world.config.robot_type).items() if p.startswith("r")}

    def lowest() -> float:
        parts = world.snapshot.robot_parts
        field_z = float(world.spot_field[2])
        return min(float(box_corners_world(parts[p], s)[:, 2].min()) - field_z for p, s in sizes.items())

    return lowest


def _t1_config() -> type:
    from k2p.motion.t1.sim import T1WorldConfig

    return T1WorldConfig


def _t1_world(config):
    from k2p.motion.t1.world import T1KickWorld

    return T1KickWorld(config)


def _t1_foot(world) -> Callable[[], np.ndarray]:
    i = world.foot_body_id("right")
    return lambda: world.data.xpos[i]


def _t1_sole_z(world) -> Callable[[], float]:
    from k2p.motion.world.placement import lowest_point_z

    g = world.foot_geom_id("right")
    return lambda: lowest_point_z(world.model, world.data, g)


NAO = RobotWorld(_nao_config, _nao_world, _nao_foot, _nao_sole_z)
NAO_SIMSPARK = RobotWorld(_nao_config, _simspark_world, _simspark_foot, _simspark_sole_z)
T1 = RobotWorld(_t1_config, _t1_world, _t1_foot, _t1_sole_z)


def check_simulator(sim: str, robot=0) -> str:
    """``sim`` if it is one of ``SIMULATORS`` and has ``robot``, else a ConfigError."""
    if sim not in SIMULATORS:
        raise ConfigError(f"simulator {sim!r} is not known; valid: {', '.join(SIMULATORS)}")
    if "simspark" in sim and not is_nao(check_robot(robot)):
        raise ConfigError(f"SimSpark has no robot {robot!r}: it simulates the Nao (body types 0-4)")
    return sim


def robot_world(robot, sim: str = "mujoco") -> RobotWorld:
    """The row of a robot (a Nao body type 0-4 or ``"t1"``) in simulator ``sim`` (one of ``WORLDS``)."""
    check_simulator(sim, robot)
    if sim not in WORLDS:
        raise ConfigError(f"one env kicks in one simulator, not {sim!r}; valid: {', '.join(WORLDS)}")
    if not is_nao(check_robot(robot)):
        return T1
    return NAO_SIMSPARK if sim == "simspark" else NAO


def world_config(robot, **fields):
    """The default world config of ``robot`` with ``fields`` changed."""
    return robot_world(robot).config_class()(robot_type=check_robot(robot), **fields)


def world_config_from_dict(data: dict):
    """A world config from its JSON form (``dataclasses.asdict``), the class from its robot."""
    cls = robot_world(data.get("robot_type", 0)).config_class()
    return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})
