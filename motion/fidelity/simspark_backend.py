"""The paired experiments in the league's server: ``SimSparkSimulator`` offers the primitives of
``backend.Simulator`` over ``simspark.SimSparkWorld`` (one local server for every body type,
one world on it at a time, all stopped by ``close``).

The in-the-air probes put the robot upright at rest ``AIR_TORSO_HEIGHT_M`` up with one trainer
``move`` and run while it falls, as the MuJoCo side does (backend.py). The ball is placed by the trainer
(``SimSparkWorld.set_ball``: no spin) and its track starts in the cycle it is seen there.
"""

from __future__ import annotations

import numpy as np

from ..simspark import LocalServer, ServerAddress, SimSparkWorld
from ..world.config import WorldConfig
from ..world.stand import hold_velocity_rad_s
from .backend import AIR_SETTLE_CYCLES, AIR_TORSO_HEIGHT_M, KickTrial, StandTrace, kick_trial, probe_trace, stand_trace

PLACED_WITHIN_M: float = 0.3
"""The ball counts as placed once it is seen this close to where it was put."""
PLACE_CYCLES: int = 6
"""Cycles to wait for a trainer command to take effect."""


class SimSparkSimulator:
    name = "simspark"

    def __init__(self, config: WorldConfig | None = None) -> None:
        self.config = config or WorldConfig()
        self._server: LocalServer | None = None
        self._world: SimSparkWorld | None = None

    def world(self, robot_type: int = 0) -> SimSparkWorld:
        """The world of ``robot_type`` on our local server. A world of another type gets a
        fresh server: the server holds one robot of ours at a time, and a robot whose agent has
        just left is not always taken off the field (rcssserver3d 0.7.3 kept it, running free,
        in 4 of 5 runs here after three UT t0 kicks), so the next agent's wait for an empty field
        would time out."""
        if self._world is not None and self._world.robot_type == robot_type:
            return self._world
        if self._world is not None:
            self._world.close()
            self._world = None
            if self._server is not None:
                self._server.stop()
                self._server = None
        if self._server is None:
            self._server = LocalServer().start()
        address = ServerAddress("127.0.0.1", self._server.agent_port, self._server.monitor_port)
        config = WorldConfig(**{**self.config.__dict__, "robot_type": robot_type})
        self._world = SimSparkWorld(config, server=address)
        return self._world

    def close(self) -> None:
        if self._world is not None:
            self._world.close()
            self._world = None
        if self._server is not None:
            self._server.stop()
            self._server = None

    def ball_track(self, pos_world: np.ndarray, vel_world: np.ndarray, cycles: int) -> np.ndarray:
        world = self.world()
        obs = world.reset()
        world.set_ball(pos_world, vel_world)
        obs = world.step(_hold_velocity(world, obs))
        for _ in range(PLACE_CYCLES):
            if np.linalg.norm(obs.ball_pos_world - pos_world) < PLACED_WITHIN_M:
                break
            obs = world.step(_hold_velocity(world, obs))
        out = np.empty((cycles, 3))
        for n in range(cycles):
            out[n] = obs.ball_pos_world
            obs = world.step(_hold_velocity(world, obs))
        return out

    def joint_trace(self, joint: str, command_rad_s: np.ndarray, in_air: bool) -> np.ndarray:
        world = self.world()
        obs = world.reset()
        if in_air:  # put upright at rest AIR_TORSO_HEIGHT_M up once, then the probe while it falls
            world._trainer.append(world._move_text(AIR_TORSO_HEIGHT_M))
            for _ in range(1 + AIR_SETTLE_CYCLES):
                obs = world.step(_hold_velocity(world, obs))
        return probe_trace(world, obs, world.joint_names.index(joint), command_rad_s, world.step)

    def stand(self, cycles: int) -> StandTrace:
        return stand_trace(self.world(), cycles)

    def kick(self, make_policy, robot_type: int, ball_offset_m: tuple[float, float]) -> KickTrial:
        return kick_trial(self.world(robot_type), make_policy, ball_offset_m)


def _hold_velocity(world: SimSparkWorld, obs) -> np.ndarray:
    return hold_velocity_rad_s(world.stand_pose_rad, obs.q_rad)
