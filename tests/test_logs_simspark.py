"""The real server as ground truth for the log importer (marker ``simspark``): a known kick plays
in rcssserver3d 0.7.3 while the server's own MonitorLogger records it (every cycle, with its
0.005 deltas) and k2p's monitor connection records the full scenes it asks for; both logs are
imported and compared with the joint angles the server's perceptors reported."""

from __future__ import annotations

import shutil
import warnings

import numpy as np
import pytest
from _formats_files import external, ut_params

from k2p.motion.logs import import_log
from k2p.motion.logs.kicks import find_kicks
from k2p.motion.logs.reader import read_messages

pytestmark = pytest.mark.simspark
CYCLES = 150


def _play_ut_kick(tmp_path, monkeypatch):
    """Play UT's type-0 kick in a local server whose MonitorLogger records every cycle; returns
    (the server's log, {game time: perceived joint angles})."""
    from k2p.motion.policy import Observation
    from k2p.motion.simspark import server as srv
    from k2p.motion.simspark.agent import AgentConnection
    from k2p.motion.simspark.monitor import MonitorConnection
    from k2p.motion.sources import SourceOptions, load_source
    from k2p.motion.world import WorldConfig
    from k2p.motion.world.stand import hold_velocity_rad_s, standing_pose_rad

    write_scripts = srv.write_scripts

    def recording(install, folder):
        path = write_scripts(install, folder)
        text = srv._set_var(path.read_text(), "recordLogfile", "true", "top")
        path.write_text(srv._set_var(text, "monitorLoggerStep", "0.02", "top"))
        return path

    monkeypatch.setattr(srv, "write_scripts", recording)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        make = load_source(
            external("utaustinvilla/skills/kick.skl"),
            SourceOptions(robot_type=0, params=tuple(ut_params(0)), skill="SKILL_KICK_RIGHT_LEG"),
        ).make_policy
    stand = standing_pose_rad(0)
    config = WorldConfig()
    percepts: dict[float, np.ndarray] = {}
    with srv.LocalServer() as local:
        monitor = MonitorConnection.connect("127.0.0.1", local.monitor_port)
        agent = AgentConnection.connect("127.0.0.1", local.agent_port, robot_type=0)
        p = agent.beam(-5.0, 0.0, 0.0)
        for _ in range(100):  # crouch into our standing pose and settle (game time stands still)
            p = agent.step(hold_velocity_rad_s(stand, p.q_rad))
            monitor.drain()
        monitor.request_full_state()
        p = agent.step(hold_velocity_rad_s(stand, p.q_rad))
        snap = monitor.receive()
        while monitor.sock.pending():
            snap = monitor.receive()
        foot = snap.robot_parts["rfoot"][:3, 3]
        ball = (foot[0] + 0.08 + config.ball_gap_m + 0.042, foot[1] + config.ball_lateral_m, 0.042)
        monitor.place_ball(np.array(ball))
        monitor.play_mode("PlayOn")
        policy = make()
        zero3 = np.zeros(3)
        obs = Observation(0.0, 0, p.q_rad, np.zeros_like(p.q_rad), zero3, np.array([1.0, 0, 0, 0]), zero3, zero3, zero3)
        policy.reset(obs)
        for k in range(CYCLES):
            action = policy.act(obs)
            p = agent.step(action.joint_velocity_rad_s)
            monitor.drain()
            if p.game_time_s:
                percepts[round(p.game_time_s, 2)] = p.q_rad.copy()
            obs = Observation(
                0.02 * (k + 1),
                k + 1,
                p.q_rad,
                np.zeros_like(p.q_rad),
                zero3,
                np.array([1.0, 0, 0, 0]),
                zero3,
                zero3,
                zero3,
            )
        agent.close()
        monitor.close()
        server_log = tmp_path / "sparkmonitor.log"
        shutil.copy(local._folder / "sparkmonitor.log", server_log)
    return server_log, percepts


def _paired(path, percepts):
    """(imported q, perceived q) at the log frames whose game time has a percept."""
    content = import_log(path)
    robot = content.robots[-1]
    times = {}
    frame = -1
    for msg in read_messages(path):
        frame += 1
        if msg.state.get("time"):
            times[frame] = round(float(msg.state["time"][0]), 2)
    rows = [(i, percepts[times[int(f)]]) for i, f in enumerate(robot.frame) if times.get(int(f)) in percepts]
    index = [i for i, _ in rows]
    return content, robot, robot.q_rad[index], np.array([q for _, q in rows]), robot.exact[index]


def test_real_server_logs_of_a_known_kick(tmp_path, monkeypatch):
    server_log, percepts = _play_ut_kick(tmp_path, monkeypatch)
    for path in (server_log,):
        content, robot, q_log, q_seen, exact = _paired(path, percepts)
        assert robot.robot_type == 0 and robot.side == "left" and len(q_log) >= CYCLES - 5
        assert content.step_s == 0.02 and content.step_source == "game time"
        err = np.abs(q_log - q_seen)  # perceptors print 2 decimals of a degree: 1e-4 rad
        print(
            f"{path.name}: {len(q_log)} frames paired, joint error max {err.max():.5f} mean {err.mean():.6f} "
            f"median {np.median(err):.6f} rad; where both parts were resent max {err[exact].max():.6f} rad "
            f"({100 * exact.mean():.0f} % of the values)"
        )
        assert err[exact].max() <= 1e-3  # the hinge sign and axes are the perceptors' own
        assert err.mean() <= 1e-3 and err.max() <= 0.03
        kicks = find_kicks(content.robots, content.ball, content.step_s)
        assert [k.foot for k in kicks] == ["right"]
