"""The kick world: standing, the ball's bounce and roll-out, and the SimSpark actuation rules."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from k2p.motion.errors import ConfigError
from k2p.motion.fidelity.backend import MujocoSimulator
from k2p.motion.fidelity.experiments import ball_rollout, drop_apexes
from k2p.motion.joints import MAX_SPEED_RAD_S, joint_names
from k2p.motion.world import KickWorld, WorldConfig
from k2p.motion.world import ball as B
from k2p.motion.world.actuation import Actuation
from k2p.motion.world.stand import hold_velocity_rad_s

DEFAULT_KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_right.kf.toml"


@pytest.fixture(scope="module")
def world() -> KickWorld:
    return KickWorld(WorldConfig())


def _hold(world: KickWorld, obs):
    return hold_velocity_rad_s(world.stand_pose_rad, obs.q_rad)


def test_robot_stands_for_10_s(world):
    """docs/simulation.md: tilt ≤ 0.104°, height constant to 1.1 µm, drift 0.011 mm, joint errors ≤ 0.13°."""
    obs = world.reset()
    p0 = obs.torso_pos_world.copy()
    tilt_max, z, err = 0.0, [], 0.0
    for _ in range(500):
        obs = world.step(_hold(world, obs))
        tilt_max = max(tilt_max, math.degrees(world.torso_tilt_rad()))
        z.append(obs.torso_pos_world[2])
        err = max(err, float(np.abs(obs.q_rad - world.stand_pose_rad).max()))
    drift = np.linalg.norm(obs.torso_pos_world[:2] - p0[:2])
    assert tilt_max < 0.15, f"torso tilted up to {tilt_max:.3f} deg while standing"
    assert max(z) - min(z) < 5e-6, f"torso height varied by {(max(z) - min(z)) * 1e6:.1f} µm"
    assert drift < 5e-5, f"torso drifted {drift * 1000:.3f} mm in 10 s"
    assert math.degrees(err) < 0.2
    assert world.foot_contacts().all()


# The server's figures (/work/shared/simspark/README.md, measured in rcssserver3d 0.7.3).
SERVER_SLIDING_M = {3.0: 2.03, 5.0: 3.39, 7.0: 4.74}
SERVER_ROLLING_M = {3.0: 2.84, 5.0: 4.74, 7.0: 6.64}
SERVER_APEX_M = (0.389, 0.156)


def test_drop_apexes_match_the_server():
    """docs/simulation.md: 0.391 / 0.162 m from 1 m; the server 0.389 / 0.156 (within 10 %)."""
    first, second = (v for _n, v in drop_apexes(MujocoSimulator()))
    assert first == pytest.approx(0.391, abs=0.003) and second == pytest.approx(0.162, abs=0.003)
    assert first == pytest.approx(SERVER_APEX_M[0], rel=0.10)
    assert second == pytest.approx(SERVER_APEX_M[1], rel=0.10)
    # the drag acts in the air: even a lossless bounce would return to 0.803 m only
    assert B.bounce_height_m(1.0, 1.0) == pytest.approx(0.803, abs=0.001)


def test_ball_at_rest_stays_at_rest(world):
    obs = world.reset()
    for _ in range(50):
        obs = world.step(_hold(world, obs))
    assert np.linalg.norm(obs.ball_vel_world) < 1e-9
    assert np.allclose(obs.ball_pos_world, world.ball_start_world, atol=1e-9)


@pytest.mark.parametrize("speed", [3.0, 5.0, 7.0])
def test_rolling_ball_follows_the_drag_law(world, speed):
    """A ball rolling at v stops after the law's distance (to 0.01 m/s) within 0.3 %
    (docs: 2.835 / 4.731 / 6.627 m against 2.838 / 4.737 / 6.635), and within 1 % of the server."""
    obs = world.reset()
    x0 = 0.5
    world.set_ball([x0, 2.0, obs.ball_pos_world[2]], [speed, 0.0, 0.0], [0.0, speed / B.BALL_RADIUS_M, 0.0])
    obs = world.observe()
    for _ in range(1500):
        obs = world.step(_hold(world, obs))
        if np.linalg.norm(obs.ball_vel_world) < 0.01:
            break
    travelled = obs.ball_pos_world[0] - x0
    law, _t = B.roll_out(speed, 100.0, 0.01)
    assert travelled == pytest.approx(law, rel=0.003), f"rolled {travelled:.4f} m, the law gives {law:.4f} m"
    assert travelled == pytest.approx(SERVER_ROLLING_M[speed], rel=0.01)
    assert abs(obs.ball_pos_world[1] - 2.0) < 1e-3


def test_sliding_ball_rolls_at_five_sevenths():
    """Set moving without spin (as the trainer does), the ball rolls at 5/7 of its speed and stops
    after 5/7·v/k within 1 % (docs: 2.032 / 3.396 / 4.767 m), within 1 % of the server."""
    rollout = dict(ball_rollout(MujocoSimulator()))
    for v, server in SERVER_SLIDING_M.items():
        measured = rollout[f"sliding {v:g} m/s"]
        assert measured == pytest.approx(B.sliding_stop_distance_m(v), rel=0.01)
        assert measured == pytest.approx(server, rel=0.01)


def test_rolling_decay_rate():
    """k = (c + c_w/r²) / (7/5·m) = (0.01 + 5e-5/0.042²) / 0.0364 = 1.0534 /s."""
    assert B.ROLLING_DECAY_PER_S == pytest.approx((0.01 + 5e-5 / 0.042**2) / (1.4 * 0.026), rel=1e-12)
    assert B.ROLLING_DECAY_PER_S == pytest.approx(1.0534, abs=1e-4)
    assert B.rolling_stop_distance_m(3.0) == pytest.approx(2.8479, abs=1e-4)
    assert B.sliding_stop_distance_m(7.0) == pytest.approx(5 / 7 * 7.0 / B.ROLLING_DECAY_PER_S, rel=1e-12)


def test_roll_out_is_the_exponential_decay():
    """roll_out against an independent integration of dv/dt = −k·v."""
    from scipy.integrate import solve_ivp

    k = B.ROLLING_DECAY_PER_S
    d, t = B.roll_out(5.0, 100.0, 0.01)
    assert t == pytest.approx(math.log(500.0) / k, rel=1e-12)
    sol = solve_ivp(lambda _t, y: [y[1], -k * y[1]], (0.0, t), [0.0, 5.0], rtol=1e-11, atol=1e-12)
    assert d == pytest.approx(sol.y[0, -1], rel=1e-8)
    d_cap, t_cap = B.roll_out(5.0, 1.0, 0.01)
    assert t_cap == 1.0 and d_cap == pytest.approx(5.0 * (1 - math.exp(-k)) / k, rel=1e-12)
    assert B.roll_out(0.005, 10.0, 0.01) == (0.0, 0.0)


def test_ball_drag_is_the_joint_damping(world):
    m = world.model
    adr = int(m.joint("ball").dofadr[0])
    assert m.dof_damping[adr : adr + 3] == pytest.approx([B.LINEAR_DRAG_N_S_M] * 3, abs=0)
    assert m.dof_damping[adr + 3 : adr + 6] == pytest.approx([B.ANGULAR_DRAG_N_M_S] * 3, abs=0)
    assert B.drag_force(np.array([3.0, 4.0, 0.0])) == pytest.approx([-0.03, -0.04, 0.0])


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


def _substep_torques(world: KickWorld, monkeypatch) -> dict[float, np.ndarray]:
    """Record, after every mj_step the world takes, the servo torques MuJoCo applied in it: the
    clamped force where the actuator was clamped, else the implicit kv·(ctrl − qd_new)."""
    import k2p.motion.world.kick_world as kw

    record: dict[float, np.ndarray] = {}  # by the substep's start time: a step taken again replaces it
    step = kw.mujoco.mj_step
    act, jv = world._act, world._jv

    def recording(m, d, nstep=1):
        start = d.time
        step(m, d, nstep)
        lo, hi = m.actuator_forcerange[act, 0], m.actuator_forcerange[act, 1]
        force = d.actuator_force[act]
        clamped = (force <= lo) | (force >= hi)
        implicit = world.config.actuator_kv * (d.ctrl[act] - d.qvel[jv])
        record[start] = np.where(clamped, force, implicit)

    monkeypatch.setattr(kw.mujoco, "mj_step", recording)
    return record


@pytest.mark.parametrize("motion_name", ["bench", "default"])
def test_torque_cap_holds_in_every_substep(monkeypatch, motion_name):
    """The motor never exceeds 10 N·m, in any substep of any cycle, through a kick (the bench
    kick and k2p's default kick, both of which saturate a motor at times)."""
    from k2p.motion.bench import bench_motion
    from k2p.motion.formats import load_motion
    from k2p.motion.player import KeyframePlayer

    world = KickWorld(WorldConfig())
    motion = bench_motion(0) if motion_name == "bench" else load_motion(DEFAULT_KICK)
    obs = world.reset()
    record = _substep_torques(world, monkeypatch)
    player = KeyframePlayer(motion)
    player.reset(obs)
    for _ in range(130):  # through the swing of either kick
        obs = world.step(player.act(obs))
    tau = np.abs(np.array(list(record.values())))
    assert len(record) >= 130 * world.substeps
    assert (tau >= 10.0 - 1e-9).sum() > 5, "the kick never saturated a motor"
    assert tau.max() <= 10.0 + 1e-9, f"servo torque reached {tau.max():.4f} N·m"
    assert world.servo_torque_nm().max() <= 10.0 + 1e-9


def test_saturated_motor_pushes_with_exactly_the_cap():
    """From rest a 6 rad/s hip command needs far more than 10 N·m in the first substep: the
    motor pushes with ±10 N·m until the joint is at speed, then holds it there."""
    world = KickWorld(WorldConfig())
    obs = world.reset()
    j = world.joint_names.index("rlj3")
    cmd = _hold(world, obs)
    cmd[j] = 6.0
    world.step(cmd)  # in flight
    obs = world.step(_hold(world, world.observe()))
    assert world.servo_torque_nm()[j] == pytest.approx(10.0, abs=1e-12)
    assert obs.qd_rad_s[j] < 6.0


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
    with pytest.raises(ConfigError, match="valid: server, mujoco"):
        WorldConfig(ball_contact="ode")
    with pytest.raises(ConfigError, match="below 2 timesteps"):
        WorldConfig(robot_solref=(0.004, 1.0))  # 2 timesteps at 8 substeps: 0.005 s
    with pytest.raises(ConfigError, match="robot type"):
        WorldConfig(robot_type=7)


def test_cycle_torque_rule_moves_like_the_servers_one_step():
    """In free fall, the server's joint moves v × 20 ms in the first cycle a velocity reaches its
    motor (ODE reaches it within its one step). Under ``torque_cap_rule="cycle"`` the motor may
    spend the cycle's impulse (10 N·m × 20 ms) as early as it needs: the hip's first cycle moves
    within 10 % of 4 rad/s × 20 ms = 0.08 rad. Capped at 10 N·m in every substep it ramps and
    moves less (fidelity.md: 0.066 rad)."""
    from k2p.motion.fidelity.backend import MujocoSimulator

    command = np.array([0.0, 4.0, 4.0, 4.0])  # cycle 1 puts 4 rad/s in flight, cycle 2 moves
    step = {}
    for rule in ("cycle", "substep"):
        trace = MujocoSimulator(WorldConfig(torque_cap_rule=rule)).joint_trace("rlj3", command, in_air=True)
        step[rule] = np.diff(trace)
    assert step["cycle"][1] == pytest.approx(0.08, rel=0.1)
    assert step["cycle"][2] == pytest.approx(0.08, rel=0.02)
    assert step["substep"][1] < 0.9 * step["cycle"][1]


def test_cycle_torque_rule_keeps_each_cycles_impulse_under_the_cap(monkeypatch):
    """Under ``torque_cap_rule="cycle"`` no motor's impulse over a cycle exceeds 10 N·m × 20 ms
    (its torque may exceed 10 N·m within a substep), through the bench kick."""
    from k2p.motion.bench import bench_motion
    from k2p.motion.player import KeyframePlayer

    world = KickWorld(WorldConfig(torque_cap_rule="cycle"))
    obs = world.reset()
    record = _substep_torques(world, monkeypatch)
    player = KeyframePlayer(bench_motion(0))
    player.reset(obs)
    for _ in range(100):
        obs = world.step(player.act(obs))
    starts = np.array(sorted(record))
    tau = np.abs(np.array([record[t] for t in starts]))
    cycle = np.floor(starts / 0.02 + 1e-6).astype(int)
    impulse = np.array([tau[cycle == c].sum(axis=0) * world.model.opt.timestep for c in np.unique(cycle)])
    assert impulse.max() <= 10.0 * 0.02 * (1 + 1e-9)
    assert tau.max() > 10.0, "no motor used the early impulse"


def test_a_ball_offset_past_the_gap_starts_inside_the_foot_and_is_pushed_away():
    """The ball lies ball_gap_m (3 cm) ahead of the toe plus the offset: up to the gap it starts
    clear and stays at rest; 4 cm or more closer it starts inside the foot, which pushes it away
    while the robot only stands (why a ±6 cm evaluation misses those balls)."""
    from k2p.motion.simulator import trial_ball_offset
    from k2p.motion.world.ball_start import balls_inside_robot

    world = KickWorld(WorldConfig())
    for dx, inside in ((0.0, False), (-0.03, False), (-0.045, True), (-0.06, True)):
        world.reset(ball_offset_m=(dx, 0.0))
        start = world.data.qpos[world._bq].copy()
        assert (world.ball_inside_robot_m() > 0.0) is inside
        if inside:  # the overlap is of the order of the offset past the gap (ball radius 4.2 cm)
            assert 0.002 < world.ball_inside_robot_m() < -dx - 0.03 + 0.01
        for _ in range(25):
            world._advance(hold_velocity_rad_s(world.stand_pose_rad, world.data.qpos[world._jq]))
        moved_m = world.data.qpos[world._bq] - start
        assert (moved_m > 0.01) if inside else (abs(moved_m) < 1e-4)
    config = WorldConfig(ball_offset_range_m=0.06)
    inside = balls_inside_robot(config, 100, 0)
    xs = [trial_ball_offset(0, i, 0.06)[0] for i in range(100)]
    assert 5 < len(inside) < 30  # uniform in ±6 cm: about a sixth of the balls lie 4–6 cm closer
    assert all(xs[i] < -0.035 for i in inside)  # some closer ones lie beside the toe (their y offset)
    assert balls_inside_robot(WorldConfig(), 100, 0) == []  # ±2 cm: within the gap


def test_worlds_stepped_together_move_bit_for_bit_as_each_stepped_alone(monkeypatch):
    """``step_worlds`` takes the capped motor's substeps of many worlds together: each world's
    state, torques and percepts are those it gets stepped alone, through the bench kick shaken
    by noise, with both cap rules, a world on MuJoCo's servo among them (stepped on its own), and
    substeps retaken in some worlds but not in others."""
    import mujoco

    import k2p.motion.world.kick_world as kw
    from k2p.motion.bench import bench_motion
    from k2p.motion.player import KeyframePlayer

    configs = [WorldConfig(), WorldConfig(), WorldConfig(servo="mujoco"), WorldConfig()]
    configs += [WorldConfig(torque_cap_rule="cycle")] * 2

    def run(together: bool) -> tuple[list[bytes], list[int]]:
        worlds = [KickWorld(c) for c in configs]
        players = [KeyframePlayer(bench_motion(0)) for _ in worlds]
        obs = [w.reset(ball_offset_m=(0.01 * k, -0.01 * k)) for k, w in enumerate(worlds)]
        for p, o in zip(players, obs, strict=True):
            p.reset(o)
        steps: dict[int, int] = {}
        step = mujoco.mj_step

        def counting(m, d, nstep=1):
            steps[id(d)] = steps.get(id(d), 0) + 1
            step(m, d, nstep)

        monkeypatch.setattr(kw.mujoco, "mj_step", counting)
        rng = np.random.default_rng(3)
        trace, uneven = [], 0
        for _ in range(120):
            commands = [
                p.act(o).joint_velocity_rad_s + rng.normal(0.0, 3.0, 22) for p, o in zip(players, obs, strict=True)
            ]
            steps.clear()
            obs = (
                kw.step_worlds(worlds, commands)
                if together
                else [w.step(c) for w, c in zip(worlds, commands, strict=True)]
            )
            capped = [steps[id(w.data)] for w in worlds if w.config.servo != "mujoco"]
            uneven += len(set(capped)) > 1  # some worlds retook a substep, others did not
            for w, o in zip(worlds, obs, strict=True):
                trace.append(w.data.qpos.tobytes() + w.data.qvel.tobytes() + w.servo_torque_nm().tobytes())
                trace.append(o.q_rad.tobytes() + o.ball_pos_world.tobytes() + bytes([o.step]))
        monkeypatch.undo()
        return trace, uneven

    alone, _ = run(together=False)
    together, uneven = run(together=True)
    assert uneven > 10, "the test never had worlds retake their substeps apart"
    assert together == alone


def test_step_simulators_sends_to_every_split_simulator_before_it_reads_any():
    """``step_simulators`` over a mix: kick worlds together (each as stepped alone), simulators
    with ``send_step``/``receive_step`` (the league's server) all sent before any is read, the
    rest stepped; the observations come back in the worlds' order."""
    from k2p.motion.policy import Observation
    from k2p.motion.simulator import step_simulators

    log: list[str] = []

    class Split:
        def __init__(self, name: str) -> None:
            self.name, self.sent = name, None

        def send_step(self, action) -> None:
            log.append(f"send {self.name}")
            self.sent = action

        def receive_step(self) -> Observation:
            log.append(f"receive {self.name}")
            return self.sent

        def step(self, action):
            raise AssertionError("a split simulator is stepped in two halves")

    class Plain:
        def step(self, action):
            log.append("step plain")
            return action

    worlds = [KickWorld(WorldConfig()), Split("a"), Plain(), KickWorld(WorldConfig()), Split("b")]
    alone = [KickWorld(WorldConfig()), KickWorld(WorldConfig())]
    for w in (worlds[0], worlds[3], *alone):
        w.reset()
    hold = [_hold(w, w.observe()) for w in (worlds[0], worlds[3])]
    out = step_simulators(worlds, [hold[0], "A", "P", hold[1], "B"])
    assert log == ["send a", "send b", "receive a", "receive b", "step plain"]
    assert out[1:3] == ["A", "P"] and out[4] == "B"
    for ours, other, command in zip((out[0], out[3]), alone, hold, strict=True):
        assert ours.q_rad.tobytes() == other.step(command).q_rad.tobytes()
