"""A kick played in the league's server while the server's own MonitorLogger records it, as it
records a match: full scenes now and then, 0.005 deltas in between (``sparkmonitor.log``).

The robot is beamed to (-5, 0), crouches into our standing pose and settles while game time
stands still, the ball is put in front of its right foot where ``SimSparkWorld`` puts it (``world.ball_spot``:
the front edge of the sole boxes + ``ball_gap_m`` + radius + offset in x, ``ball_lateral_m`` +
offset in y, as the kick world places it), then PlayOn and the
kick source plays for ``cycles`` cycles. The monitor connection only places the ball and drains
the stream: a full scene asked for on it would reset the deltas the logger writes (the two share
the server's cache of what was last sent), so the log is the one a match's observer gets.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..joints import CYCLE_S
from ..policy import Observation, Policy
from ..world.config import WorldConfig
from ..world.stand import hold_velocity_rad_s, standing_pose_rad
from .agent import AgentConnection
from .monitor import MonitorConnection
from .server import LocalServer
from .world import ball_spot, sole_sizes

SETTLE_CYCLES: int = 100


@dataclass(frozen=True)
class Recording:
    """What a recorded kick left: the server's log and the joint angles the robot perceived."""

    log_path: Path
    percepts_by_game_time: dict[float, np.ndarray]
    """Joint angles [rad] of each percept, keyed by its game time rounded to 0.01 s."""


def record_kick(
    policy: Policy,
    out_path: str | Path,
    *,
    cycles: int,
    robot_type: int = 0,
    log_step_s: float = CYCLE_S,
    ball_offset_m: tuple[float, float] = (0.0, 0.0),
) -> Recording:
    """Play ``policy`` in a local server recording its monitor log at ``log_step_s``; the log
    is copied to ``out_path``."""
    stand = standing_pose_rad(robot_type)
    config = WorldConfig(robot_type=robot_type)
    percepts: dict[float, np.ndarray] = {}
    with LocalServer(monitor_log_step_s=log_step_s) as local:
        monitor = MonitorConnection.connect("127.0.0.1", local.monitor_port)
        agent = AgentConnection.connect("127.0.0.1", local.agent_port, robot_type=robot_type)
        try:
            p = agent.beam(-5.0, 0.0, 0.0)
            for _ in range(SETTLE_CYCLES):  # crouch into our standing pose and settle (game time stands still)
                p = agent.step(hold_velocity_rad_s(stand, p.q_rad))
                monitor.drain()
            monitor.request_full_state()
            p = agent.step(hold_velocity_rad_s(stand, p.q_rad))
            snap = monitor.receive()
            while monitor.sock.pending():
                snap = monitor.receive()
            monitor.place_ball(ball_spot(snap.robot_parts, sole_sizes(robot_type), config, ball_offset_m))
            monitor.play_mode("PlayOn")
            zero3 = np.zeros(3)

            def observation(k: int, q: np.ndarray) -> Observation:
                return Observation(
                    CYCLE_S * k, k, q, np.zeros_like(q), zero3, np.array([1.0, 0, 0, 0]), zero3, zero3, zero3
                )

            obs = observation(0, p.q_rad)
            policy.reset(obs)
            for k in range(cycles):
                action = policy.act(obs)
                p = agent.step(action.joint_velocity_rad_s)
                monitor.drain()
                if p.game_time_s:
                    percepts[round(p.game_time_s, 2)] = p.q_rad.copy()
                obs = observation(k + 1, p.q_rad)
        finally:
            agent.close()
            monitor.close()
        assert local.monitor_log_path is not None
        out = Path(out_path)
        shutil.copy(local.monitor_log_path, out)
    return Recording(out, percepts)
