"""The paired experiments in the league's server: ``SimSparkSimulator`` offers the primitives of
``backend.Simulator`` over ``simspark.SimSparkWorld`` (one local server per robot type, stopped
by ``close``).

The server cannot weld a torso in the air; the in-the-air probes move the robot (trainer
``move``, upright, torso centre at 1 m) every cycle instead. The server processes trainer
commands every second cycle and a move zeroes every body's velocity, so between moves the robot
falls for up to 40 ms (8 mm) and the motors take the commanded velocity up again in the next
step (the motor reaches it in one 20 ms step below the cap). The ball is placed by the trainer
(``(ball (pos ...)(vel ...))``, no spin) and its track starts in the cycle it is seen there.
"""

from __future__ import annotations

import numpy as np

from ..simspark import LocalServer, ServerAddress, SimSparkWorld
from ..simspark.world import GAME_TIME_MATCH_S
from ..world.config import WorldConfig
from ..world.stand import hold_velocity_rad_s
from .backend import AIR_TORSO_HEIGHT_M, KickTrial, StandTrace, kick_trial, probe_trace, stand_trace

PLACED_WITHIN_M: float = 0.3
"""The ball counts as placed once it is seen this close to where it was put."""
PLACE_CYCLES: int = 6
"""Cycles to wait for a trainer command to take effect."""


class _PairingWorld(SimSparkWorld):
    """SimSparkWorld, pairing a percept with the first monitor message at or after its game
    time that shows the robot (the merged client raises when the monitor is one message ahead,
    which the real server does after a robot connects; k-server owns the fix)."""

    def _pair(self) -> None:
        want = self.percept.game_time_s  # type: ignore[union-attr]
        while True:
            snap = self.monitor.receive()  # type: ignore[union-attr]
            t = snap.game_time_s
            if t is None or t < want - GAME_TIME_MATCH_S or not snap.robot_parts:
                continue
            self.snapshot = snap
            return


class SimSparkSimulator:
    name = "simspark"

    def __init__(self, config: WorldConfig | None = None) -> None:
        self.config = config or WorldConfig()
        self._server: LocalServer | None = None
        self._world: SimSparkWorld | None = None

    def world(self, robot_type: int = 0) -> SimSparkWorld:
        """The world of ``robot_type`` on our one local server (a world of another type is
        closed first: the server holds one robot of ours at a time)."""
        if self._world is not None and self._world.robot_type == robot_type:
            return self._world
        if self._world is not None:
            self._world.close()
            self._world = None
        if self._server is None:
            self._server = LocalServer().start()
        address = ServerAddress("127.0.0.1", self._server.agent_port, self._server.monitor_port)
        config = WorldConfig(**{**self.config.__dict__, "robot_type": robot_type})
        self._world = _PairingWorld(config, server=address)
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
        field = np.asarray(pos_world, dtype=float) + world.spot_field
        text = "(ball (pos {:.6g} {:.6g} {:.6g})(vel {:.6g} {:.6g} {:.6g}))".format(*field, *vel_world)
        world._cycle(_hold_velocity(world, obs), [text])
        obs = world.step(_hold_velocity(world, world._observe()))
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
        j = world.joint_names.index(joint)
        obs = world.reset()
        move = world._move_text(AIR_TORSO_HEIGHT_M)
        if in_air:
            for _ in range(PLACE_CYCLES):
                world._cycle(_hold_velocity(world, obs), [move])
                obs = world._observe()

        def step(cmd: np.ndarray):
            world._cycle(cmd, [move] if in_air else [])
            world.step_count += 1
            return world._observe()

        return probe_trace(world, obs, j, command_rad_s, step)

    def stand(self, cycles: int) -> StandTrace:
        return stand_trace(self.world(), cycles)

    def kick(self, make_policy, robot_type: int, ball_offset_m: tuple[float, float]) -> KickTrial:
        return kick_trial(self.world(robot_type), make_policy, ball_offset_m)


def _hold_velocity(world: SimSparkWorld, obs) -> np.ndarray:
    return hold_velocity_rad_s(world.stand_pose_rad, obs.q_rad)
