"""The kick world: standing, the ball's bounce and roll-out, and the SimSpark actuation rules."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from k2p.motion.errors import ConfigError
from k2p.motion.joints import CYCLE_S, MAX_SPEED_RAD_S, joint_names
from k2p.motion.world import KickWorld, WorldConfig
from k2p.motion.world import ball as B
from k2p.motion.world.actuation import Actuation
from k2p.motion.world.stand import hold_velocity_rad_s


@pytest.fixture(scope="module")
def world() -> KickWorld:
    return KickWorld(WorldConfig())


def _hold(world: KickWorld, obs):
    return hold_velocity_rad_s(world.stand_pose_rad, obs.q_rad)


def test_robot_stands_for_10_s(world):
    obs = world.reset()
    z0 = obs.torso_pos_world[2]
    tilt_max, z_min = 0.0, z0
    for _ in range(500):
        obs = world.step(_hold(world, obs))
        tilt_max = max(tilt_max, math.degrees(world.torso_tilt_rad()))
        z_min = min(z_min, obs.torso_pos_world[2])
    drift = np.linalg.norm(obs.torso_pos_world[:2])
    assert tilt_max < 3.0, f"torso tilted up to {tilt_max:.2f} deg while standing"
    assert z_min > z0 - 0.01, f"torso sank from {z0:.4f} to {z_min:.4f} m"
    assert drift < 0.02, f"torso drifted {drift * 1000:.1f} mm in 10 s"
    assert world.foot_contacts().all()


def _drop_apex(world: KickWorld, height_m: float) -> float:
    obs = world.reset()
    world.set_ball([1.0, 0.0, height_m + B.BALL_RADIUS_M])
    obs = world.observe()
    z, vz = [], []
    for _ in range(round((2.2 * math.sqrt(2 * height_m / 9.81) + 0.3) / CYCLE_S)):
        obs = world.step(_hold(world, obs))
        z.append(obs.ball_pos_world[2] - B.BALL_RADIUS_M)
        vz.append(obs.ball_vel_world[2])
    vz_a = np.array(vz)
    up = int(np.argmax(vz_a > 0))
    down = up + int(np.argmax(vz_a[up:] < 0))
    return float(max(z[down - 1], z[down]))


def test_ball_bounce_consistent_with_restitution_0_8(world):
    apex = _drop_apex(world, 1.0)
    expected = B.bounce_height_m(1.0, 0.8)
    e_equiv = brentq(lambda e: B.bounce_height_m(1.0, e) - apex, 0.3, 1.0)
    assert abs(apex - expected) < 0.1 * expected, (
        f"ball dropped from 1 m bounced to {apex:.3f} m; restitution 0.8 with the drag law gives {expected:.3f} m "
        f"(measured restitution {e_equiv:.3f})"
    )
    # Without drag the apex would be 0.64 m: the drag law is acting in the air.
    assert apex < 0.55


def test_ball_at_rest_stays_at_rest(world):
    obs = world.reset()
    for _ in range(50):
        obs = world.step(_hold(world, obs))
    assert np.linalg.norm(obs.ball_vel_world) < 1e-6
    assert np.allclose(obs.ball_pos_world, world.ball_start_world, atol=1e-6)


@pytest.mark.parametrize("speed, expected_m", [(3.0, 4.5), (5.0, 8.4), (7.0, 12.5)])
def test_rolling_ball_stops_after_drag_law_distance(world, speed, expected_m):
    assert B.rolling_stop_distance_m(speed) == pytest.approx(expected_m, abs=0.05)
    obs = world.reset()
    x0 = 0.5
    world.set_ball([x0, 0.0, obs.ball_pos_world[2]], [speed, 0.0, 0.0], [0.0, speed / B.BALL_RADIUS_M, 0.0])
    obs = world.observe()
    for _ in range(1500):
        obs = world.step(_hold(world, obs))
        if np.linalg.norm(obs.ball_vel_world) < 0.01:
            break
    travelled = obs.ball_pos_world[0] - x0
    assert travelled == pytest.approx(expected_m, rel=0.15), (
        f"ball rolled off at {speed} m/s stopped after {travelled:.3f} m; the drag law gives {expected_m} m"
    )
    assert abs(obs.ball_pos_world[1]) < 0.01


def test_roll_out_matches_stop_distance():
    d, t = B.roll_out(5.0, 100.0, 1e-6)
    assert d == pytest.approx(B.rolling_stop_distance_m(5.0), rel=1e-3)
    d_cap, t_cap = B.roll_out(5.0, 1.0, 0.01)
    assert t_cap == pytest.approx(1.0) and d_cap < d


def test_drag_law_values():
    assert B.drag_coefficient(0.0) == pytest.approx(0.018 * 2.5)
    assert B.drag_coefficient(1.0) == pytest.approx(0.018 * (1 + 1.5 / 3))
    f = B.drag_force(np.array([3.0, 4.0, 0.0]))
    assert f == pytest.approx(-0.018 * (1 + 1.5 * 3.0**-5) * np.array([3.0, 4.0, 0.0]))


# ---- actuation rules (no physics) ----------------------------------------------------------

def test_command_lags_exactly_one_cycle():
    act = Actuation(0)
    n = len(act.lower_rad)
    q = np.zeros(n)
    cmd = np.full(n, 0.5)
    assert np.all(act.advance(cmd, q) == 0.0)
    assert np.all(act.advance(np.zeros(n), q) == 0.5)
    assert np.all(act.advance(np.zeros(n), q) == 0.0)


def test_clamp_to_speed_limit_and_type2_ankles():
    act = Actuation(0)
    n = len(act.lower_rad)
    act.advance(np.full(n, 100.0), np.zeros(n))
    assert act.advance(np.zeros(n), np.zeros(n)) == pytest.approx(np.full(n, MAX_SPEED_RAD_S))
    act2 = Actuation(2)
    names = joint_names(2)
    act2.advance(np.full(n, -100.0), np.zeros(n))
    v = act2.advance(np.zeros(n), np.zeros(n))
    assert v[names.index("rlj5")] == pytest.approx(-8.80667)
    assert v[names.index("llj6")] == pytest.approx(-3.47234)
    assert v[names.index("rlj3")] == pytest.approx(-MAX_SPEED_RAD_S)


def test_stop_rule_keeps_previous_velocity_at_a_stop():
    act = Actuation(0)
    n = len(act.lower_rad)
    j = joint_names(0).index("rlj4")  # knee, range -130..1 deg
    q = np.zeros(n)
    q[j] = act.upper_rad[j]  # at the upper stop
    act.motor_velocity_rad_s[j] = 0.3
    act.pending_rad_s[j] = 1.0  # pushes further into the stop: not taken
    assert act.advance(np.zeros(n), q)[j] == pytest.approx(0.3)
    act.pending_rad_s[j] = -1.0  # back into range: taken
    assert act.advance(np.zeros(n), q)[j] == pytest.approx(-1.0)
    off = Actuation(0, stop_rule="off")
    off.pending_rad_s[j] = 1.0
    assert off.advance(np.zeros(n), q)[j] == pytest.approx(1.0)


def test_world_applies_command_one_cycle_late():
    world = KickWorld(WorldConfig())
    obs = world.reset()
    j = world.joint_names.index("laj1")
    cmd = _hold(world, obs)
    cmd[j] = 5.0
    obs1 = world.step(cmd)  # in flight: the shoulder still holds
    assert abs(obs1.qd_rad_s[j]) < 0.2, f"shoulder moved at {obs1.qd_rad_s[j]:.3f} rad/s before its command arrived"
    obs2 = world.step(_hold(world, obs1))
    assert 3.5 < obs2.qd_rad_s[j] <= 5.05, f"shoulder at {obs2.qd_rad_s[j]:.3f} rad/s after a cycle at 5 rad/s"
    obs3 = world.step(_hold(world, obs2))
    assert obs3.qd_rad_s[j] < 0.5  # the hold command arrived: no overshoot, no chatter


def test_saturated_servo_does_not_chatter():
    """A capped step on a light link changes qd by ~3.6 rad/s; the shaped servo must not
    overshoot a 5 rad/s command (MuJoCo's plain clamp swings between 3.4 and 7.2 rad/s)."""
    world = KickWorld(WorldConfig())
    obs = world.reset()
    j = world.joint_names.index("laj1")
    speeds = []
    for _ in range(4):
        cmd = _hold(world, obs)
        cmd[j] = 5.0
        obs = world.step(cmd)
        speeds.append(obs.qd_rad_s[j])
    assert max(speeds) <= 5.05, f"shoulder speeds {speeds}"
    assert speeds[-1] == pytest.approx(5.0, abs=0.05)


def test_torque_cap_while_kicking():
    from k2p.motion.bench import bench_motion
    from k2p.motion.player import KeyframePlayer

    world = KickWorld(WorldConfig())
    obs = world.reset()
    player = KeyframePlayer(bench_motion(0))
    player.reset(obs)
    peak, saturated = 0.0, 0
    for _ in range(60):
        obs = world.step(player.act(obs))
        tau = np.abs(world.servo_torque_nm())
        peak = max(peak, float(tau.max()))
        saturated += int((tau >= 10.0 - 1e-9).sum())
    assert saturated > 0, "the kick never reached the torque cap"
    # the cap is exact when MuJoCo clamps; the implicit zone may exceed it under shocks
    assert peak < 15.0, f"servo torque peaked at {peak:.2f} N·m"


def test_reset_is_deterministic():
    a, b = KickWorld(WorldConfig()), KickWorld(WorldConfig())
    for w in (a, b):
        obs = w.reset(seed=3)
        for _ in range(20):
            obs = w.step(_hold(w, obs) + 0.5)
    assert np.array_equal(a.data.qpos, b.data.qpos)
    first = a.reset(seed=3)
    again = a.reset(seed=3)
    assert np.array_equal(first.ball_pos_world, again.ball_pos_world)
    assert np.array_equal(first.q_rad, again.q_rad)


def test_ball_starts_in_front_of_right_foot(world):
    obs = world.reset(ball_offset_m=(0.0, 0.0))
    rfoot = world.data.xpos[world.model.body("rfoot").id]
    assert obs.ball_pos_world[0] > rfoot[0] + 0.08
    assert obs.ball_pos_world[1] == pytest.approx(rfoot[1], abs=0.005)
    shifted = world.reset(ball_offset_m=(0.01, -0.02))
    assert shifted.ball_pos_world[:2] - obs.ball_pos_world[:2] == pytest.approx([0.01, -0.02], abs=1e-9)


def test_config_validation_names_choices():
    with pytest.raises(ConfigError, match="valid: implicitfast"):
        WorldConfig(integrator="rk5")
    with pytest.raises(ConfigError, match="below 2 timesteps"):
        WorldConfig(robot_solref=(0.005, 1.0))
    with pytest.raises(ConfigError, match="robot type"):
        WorldConfig(robot_type=7)
