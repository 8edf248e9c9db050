"""The SimSpark client against the real server (``-m simspark``; .ci/run builds it with
../shared/simspark/build.sh). In CI a missing server fails these tests; elsewhere they skip.

What they hold: the local server starts on its own ports and always stops; sync mode (one
cycle per ``(syn)``); the perceptors (joint order and sign against the scene's body transforms);
the trainer's ball and robot placement; the standing start against the kick world's; a dying
server as a one-line error; and UT Austin Villa's kick distance as measured by hand."""

from __future__ import annotations

import math
import os
import signal

import numpy as np
import pytest

from k2p.motion.errors import ServerError
from k2p.motion.joints import CYCLE_S, JOINTS_22, limits_rad
from k2p.motion.simspark import AgentConnection, LocalServer, MonitorConnection, SimSparkWorld
from k2p.motion.world import KickWorld, WorldConfig

pytestmark = pytest.mark.simspark


@pytest.fixture(scope="module")
def server(simspark_install):
    with LocalServer(simspark_install) as s:
        yield s


def _ut_kick():
    import warnings

    from k2p.motion.sources import SourceOptions, load_source
    from tests._formats_files import external, ut_params

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # UT's kick has targets beyond the joint ranges (clipped)
        source = load_source(
            external("utaustinvilla/skills/kick.skl"),
            SourceOptions(robot_type=0, params=tuple(ut_params(0)), skill="SKILL_KICK_RIGHT_LEG"),
        )
    return source.make_policy


def test_local_server_own_ports_and_always_stopped(simspark_install):
    server = LocalServer(simspark_install).start()
    process, folder = server.process, server.log_path.parent
    assert server.alive() and {server.agent_port, server.monitor_port}.isdisjoint({3100, 3200})
    server.stop()
    assert process.poll() is not None and not folder.exists() and not server.alive()
    with pytest.raises(ServerError):
        with LocalServer(simspark_install) as s:
            process = s.process
            raise ServerError("boom")
    assert process.poll() is not None


def test_sync_mode_one_cycle_per_syn(server):
    agent = AgentConnection.connect(port=server.agent_port)
    try:
        times = [agent.step(None).time_s for _ in range(6)]
    finally:
        agent.close()
    np.testing.assert_allclose(np.diff(times), CYCLE_S, atol=1e-6)


def _full_scene_now(agent, monitor, command=None):
    """(percept, full scene) of one cycle: a command sent with a cycle's ``(syn)`` acts in it,
    its scene is sent after its physics, its percept arrives after the next ``(syn)``."""
    monitor.request_full_state()
    agent.step(command)
    percept = agent.step(command)
    while True:
        snap = monitor.receive()
        if snap.full and abs(snap.game_time_s - percept.game_time_s) < 0.006:
            return percept, snap


def _angle_about(r: np.ndarray, axis: tuple[float, float, float]) -> float:
    a = np.asarray(axis) / np.linalg.norm(axis)
    sin = 0.5 * a @ np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    return math.atan2(sin, 0.5 * (np.trace(r) - 1.0))


def test_perceptors_match_the_scene_joint_by_joint(server):
    """Drive every joint (robot held in the air by the trainer), then check each HJ angle, in
    our canonical order, against the rotation between its two bodies in the monitor's scene
    about the RSG joint axis: joint order, sign and units of perceptors and effectors at once."""
    from k2p.motion.robot.nao_tables import nao_table

    monitor = MonitorConnection.connect(port=server.monitor_port)
    monitor.play_mode("PlayOn")  # the game clock runs: percepts and scenes pair by game time
    agent = AgentConnection.connect(port=server.agent_port)
    try:
        lower, upper = limits_rad(0)
        # distinct speeds [rad/s], each towards the middle of its joint's range
        speed = np.where(lower + upper >= 0, 1.0, -1.0) * (0.4 + 0.05 * np.arange(len(JOINTS_22)))
        for _ in range(12):
            monitor.place_agent(np.array([-3.0, 2.0, 0.8]), 0.0)
            percept = agent.step(speed)
        percept, snap = _full_scene_now(agent, monitor, np.zeros(len(JOINTS_22)))
        parts = snap.robot_parts
        table = nao_table(0)
        for row in table.joints:
            sides = ("l", "r") if row.sided else ("",)
            for side in sides:
                name = side + row.base if row.sided else row.base
                axis = row.axis_left_ss if (side == "l" and row.axis_left_ss) else row.axis_ss
                parent = parts[side + row.parent if row.parent != "torso" else "torso"]
                child = parts[side + row.child]
                measured = _angle_about(parent[:3, :3].T @ child[:3, :3], axis)
                q = percept.q_rad[JOINTS_22.index(name)]
                assert abs(q) > math.radians(3), name  # it moved
                assert measured == pytest.approx(q, abs=math.radians(0.2)), name
    finally:
        agent.close()
        monitor.close()


def test_trainer_places_ball_and_robot(server):
    monitor = MonitorConnection.connect(port=server.monitor_port)
    monitor.play_mode("PlayOn")
    agent = AgentConnection.connect(port=server.agent_port)
    try:
        monitor.place_ball(np.array([1.0, 2.0, 0.5]))
        monitor.place_agent(np.array([-3.0, 1.0, 0.8]), 0.0)
        _percept, snap = _full_scene_now(agent, monitor)  # the commands act in the first of its cycles
        ball = snap.ball_world_ss[:3, 3]
        # one 20 ms step of free fall from rest (semi-implicit Euler): z = 0.5 - g dt^2
        np.testing.assert_allclose(ball, [1.0, 2.0, 0.5 - 9.81 * CYCLE_S**2], atol=2e-4)
        torso = snap.robot_parts["torso"]
        np.testing.assert_allclose(torso[:2, 3], [-3.0, 1.0], atol=1e-4)
        from k2p.motion.simspark.frames import body_rotation_ours

        np.testing.assert_allclose(body_rotation_ours(torso), np.eye(3), atol=1e-3)  # upright, facing +x
    finally:
        agent.close()
        monitor.close()


def test_standing_start_matches_the_kick_world(simspark_install):
    kick = KickWorld(WorldConfig()).reset(ball_offset_m=(0.01, -0.02))
    with SimSparkWorld(WorldConfig()) as world:
        first = world.reset(ball_offset_m=(0.01, -0.02))
        again = world.reset(ball_offset_m=(0.01, -0.02))
        assert world.torso_tilt_rad() < math.radians(1.0)
    assert first.time_s == 0.0 and first.step == 0
    for obs in (first, again):
        assert obs.torso_pos_world[2] == pytest.approx(kick.torso_pos_world[2], abs=3e-3)
        np.testing.assert_allclose(obs.torso_pos_world[:2], kick.torso_pos_world[:2], atol=2e-3)
        np.testing.assert_allclose(obs.q_rad, kick.q_rad, atol=math.radians(0.5))
        np.testing.assert_allclose(
            obs.ball_pos_world[:2] - obs.torso_pos_world[:2],
            kick.ball_pos_world[:2] - kick.torso_pos_world[:2],
            atol=1e-3,
        )
        assert np.linalg.norm(obs.ball_vel_world) < 0.05
    np.testing.assert_allclose(again.q_rad, first.q_rad, atol=math.radians(0.05))
    np.testing.assert_allclose(again.ball_pos_world, first.ball_pos_world, atol=2e-4)


def test_dead_server_is_one_line_error(simspark_install):
    world = SimSparkWorld(WorldConfig())
    try:
        world.reset()
        os.kill(world.local.process.pid, signal.SIGKILL)
        with pytest.raises(ServerError, match="exited") as info:
            for _ in range(5):
                world.step(np.zeros(len(JOINTS_22)))
        assert "\n" not in str(info.value)
    finally:
        world.close()
    assert world.local is None


def test_ut_kick_distance_as_measured_by_hand(simspark_install):
    """UT Austin Villa's kick (t0 right leg), no ball offset: 4.22 m in the server by hand
    (../shared/simspark/README.md); our client's protocol run must agree within 3 %."""
    from k2p.motion.evaluate import evaluate

    report = evaluate(_ut_kick(), WorldConfig(ball_offset_range_m=0.0), trials=2, make_world=SimSparkWorld)
    for trial in report.results:
        assert trial.distance_m == pytest.approx(4.22, rel=0.03)
        assert trial.lateral_m == pytest.approx(0.28, abs=0.05)
        assert not trial.fell and trial.counted


def test_ut_kick_with_ball_offsets_as_measured_by_hand(simspark_install):
    """The same with the protocol's ±2 cm offsets, seed 0: 4.65 m by hand (the server README);
    our first 10 trials give 4.58 m (over 100: 4.12 ± 1.18 m, docs/simspark.md)."""
    from k2p.motion.evaluate import evaluate

    report = evaluate(_ut_kick(), WorldConfig(), trials=10, seed=0, make_world=SimSparkWorld, workers=2)
    assert report.distance_mean_m == pytest.approx(4.65, rel=0.03)
    assert report.fall_rate == 0.0 and report.accuracy == 1.0


def test_bench_measures_the_server(simspark_install):
    from k2p.motion.bench import run_bench

    r = run_bench(seconds=0.3, simspark=True)
    assert r.simspark_cycles_per_s > 0 and r.simspark_bare_cycles_per_s > 0
    assert r.world_over_simspark == pytest.approx(r.world_cycles_per_s / r.simspark_cycles_per_s)


def test_set_ball_velocity_by_difference_starts_at_the_placement(simspark_install):
    with SimSparkWorld(WorldConfig()) as world:
        obs = world.reset()
        zero = np.zeros(len(JOINTS_22))
        world.set_ball(obs.ball_pos_world + [0.0, 1.0, 0.5], [1.0, 0.0, 0.0])
        world.step(zero)  # sends it: acts in this cycle
        obs = world.step(zero)  # one cycle after the placement
    # one semi-implicit Euler step from the placement: v = v0·(1 − c·dt/m) + g·dt, with the
    # server's linear ball drag c = 0.01 N·s/m (ball.rsg) and m = 0.026 kg
    np.testing.assert_allclose(obs.ball_vel_world, [1.0 - 0.01 * CYCLE_S / 0.026, 0.0, -9.81 * CYCLE_S], atol=3e-4)
