"""The keyframe player's controller maths (hand-computed), and kinematic vs physical execution."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from k2p.motion.joints import CYCLE_S, MAX_SPEED_RAD_S, joint_names
from k2p.motion.keyframe import Execution, Keyframe, KeyframeMotion
from k2p.motion.player import KeyframePlayer, execute_kinematic, frame_cycles
from k2p.motion.policy import Observation, Policy
from k2p.motion.world import KickWorld, WorldConfig

NAMES = joint_names(0)
J = NAMES.index("rlj3")


def _obs(q: np.ndarray, step: int = 0) -> Observation:
    z = np.zeros(3)
    return Observation(step * CYCLE_S, step, q, np.zeros_like(q), z, np.array([1.0, 0, 0, 0]), z, z, z)


def _motion(execution: str, frames) -> KeyframeMotion:
    return KeyframeMotion(frames=tuple(frames), execution=execution)


def test_frame_cycles():
    assert frame_cycles(0.06, Execution.PCONTROL) == 3
    assert frame_cycles(0.0603, Execution.PCONTROL) == 4
    assert frame_cycles(0.001, Execution.PCONTROL) == 1
    assert frame_cycles(0.0201, Execution.PCONTROL) == 1  # UT's 1e-4 tolerance
    assert frame_cycles(0.5, Execution.LINEAR) == 25
    assert frame_cycles(0.03, Execution.LINEAR) == 1


def test_player_is_a_policy():
    player = KeyframePlayer(_motion("pcontrol", [Keyframe(0.1, {"rlj3": 0.1})]))
    assert isinstance(player, Policy)


def test_pcontrol_hand_computed():
    m = _motion(
        "pcontrol",
        [Keyframe(0.04, {"rlj3": math.radians(10)}, scales={"rlj3": 2.0}), Keyframe(0.02, {"rlj3": math.radians(4)})],
    )
    p = KeyframePlayer(m)
    q = np.zeros(len(NAMES))
    p.reset(_obs(q))
    a = p.act(_obs(q, 0))  # e = 10 deg, no previous error
    assert a.joint_velocity_rad_s[J] == pytest.approx(2.0 * 0.15 * 10)  # 3.0 rad/s
    q2 = q.copy()
    q2[J] = math.radians(4)
    a = p.act(_obs(q2, 1))  # e = 6, de = -4, scale 2
    assert a.joint_velocity_rad_s[J] == pytest.approx(2.0 * (0.15 * 6 + 0.01 * -4))
    a = p.act(_obs(q2, 2))  # frame 2: target 4 deg, e = 0, de = -6, scale still 2
    assert a.joint_velocity_rad_s[J] == pytest.approx(2.0 * 0.01 * -6)
    assert not a.done
    q3 = q2.copy()
    q3[J] = math.radians(3)
    a = p.act(_obs(q3, 3))  # ended: hold, scale back to 1; e = 1, de = 1
    assert a.done
    assert a.joint_velocity_rad_s[J] == pytest.approx(0.15 * 1 + 0.01 * 1)


def test_pcontrol_saturates_at_speed_limit():
    m = _motion("pcontrol", [Keyframe(0.1, {"rlj3": math.radians(60)}, scales={"rlj3": 8.3})])
    p = KeyframePlayer(m)
    q = np.zeros(len(NAMES))
    p.reset(_obs(q))
    assert p.act(_obs(q)).joint_velocity_rad_s[J] == pytest.approx(MAX_SPEED_RAD_S)


def test_reach_hand_computed():
    m = _motion("reach", [Keyframe(0.08, {"rlj3": 0.4})])  # 4 cycles
    p = KeyframePlayer(m)
    q = np.zeros(len(NAMES))
    p.reset(_obs(q))
    v0 = p.act(_obs(q, 0)).joint_velocity_rad_s[J]
    assert v0 == pytest.approx(0.4 / (4 * CYCLE_S))  # 5 rad/s
    # next cycle: the joint has not moved yet (lag); predicted q = 0 + 5*0.02 = 0.1
    v1 = p.act(_obs(q, 1)).joint_velocity_rad_s[J]
    assert v1 == pytest.approx((0.4 - 0.1) / (3 * CYCLE_S))
    q2 = q.copy()
    q2[J] = 0.1
    v2 = p.act(_obs(q2, 2)).joint_velocity_rad_s[J]
    assert v2 == pytest.approx((0.4 - (0.1 + v1 * CYCLE_S)) / (2 * CYCLE_S))


def test_linear_hand_computed():
    m = _motion("linear", [Keyframe(0.08, {"rlj3": 0.3})])  # 4 cycles: 3 moving, last 0
    p = KeyframePlayer(m)
    q = np.zeros(len(NAMES))
    p.reset(_obs(q))
    v = [p.act(_obs(q, k)).joint_velocity_rad_s[J] for k in range(4)]
    assert v[0] == pytest.approx(0.3 / (3 * CYCLE_S))
    assert v[1] == pytest.approx((0.3 - v[0] * CYCLE_S) / (2 * CYCLE_S))
    assert v[3] == 0.0


@pytest.mark.parametrize("execution", ["reach", "linear"])
def test_kinematic_execution_reaches_targets(execution):
    m = _motion(execution, [Keyframe(0.2, {"rlj3": 0.5, "rlj4": -0.8}), Keyframe(0.3, {"rlj3": 0.1})])
    traj = execute_kinematic(m, np.zeros(len(NAMES)), hold_s=0.2)
    i = traj.q_rad.shape[0] - 1
    # after the motion the P-controller holds: close to, not exactly on, the last targets
    assert traj.q_rad[i, J] == pytest.approx(0.1, abs=2e-3)
    assert traj.q_rad[i, NAMES.index("rlj4")] == pytest.approx(-0.8, abs=2e-3)
    assert np.all(np.abs(np.diff(traj.q_rad, axis=0)) <= MAX_SPEED_RAD_S * CYCLE_S + 1e-12)
    k = frame_cycles(0.2, Execution(execution)) + 1  # one cycle of lag
    assert traj.q_rad[k, NAMES.index("rlj4")] == pytest.approx(-0.8, abs=0.02)


def test_kinematic_matches_physics_in_the_air():
    """The robot hung in the air (torso welded): physics follows the kinematic execution."""
    m = _motion(
        "pcontrol",
        [Keyframe(0.3, {"rlj3": 0.6, "rlj4": -1.0, "laj1": -1.2}), Keyframe(0.3, {"rlj3": -0.2, "rlj4": -0.3})],
    )
    world = KickWorld(WorldConfig(settle_s=0.0))
    world.reset()
    d, mdl = world.data, world.model
    start = world.stand_pose_rad
    d.qpos[world._jq] = start
    d.qpos[0:3] = [0.0, 0.0, 1.5]
    d.qvel[:] = 0.0
    mujoco.mj_forward(mdl, d)
    traj = execute_kinematic(m, start, hold_s=0.2)
    player = KeyframePlayer(m)
    obs = world.observe()
    player.reset(obs)
    world.actuation.reset()
    q_phys = [obs.q_rad]
    for _ in range(len(traj.time_s) - 1):
        d.qpos[0:7] = [0.0, 0.0, 1.5, 1.0, 0.0, 0.0, 0.0]  # hold the torso in place
        d.qvel[0:6] = 0.0
        obs = world.step(player.act(obs))
        q_phys.append(obs.q_rad)
    err = np.abs(np.array(q_phys) - traj.q_rad).max()
    # measured 2.2 deg: the servo needs a few substeps to reach a new speed and sags under gravity
    assert err < math.radians(3), f"physics left the kinematic execution by {math.degrees(err):.2f} deg"
