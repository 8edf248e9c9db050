"""Interpolation: keyframes reached at their frame's end, shape preservation, speed limit, reports."""

from __future__ import annotations

import math

import numpy as np
import pytest

from k2p.motion.errors import ConfigError
from k2p.motion.interpolate import FrameTimes, interpolate, sample_times
from k2p.motion.joints import MAX_SPEED_RAD_S, joint_names, max_speed_rad_s
from k2p.motion.keyframe import Execution, Keyframe, KeyframeMotion
from k2p.motion.world.stand import standing_pose_rad

D = math.radians
J = joint_names(0)


def _motion(frames, execution=Execution.REACH, robot_type=0):
    return KeyframeMotion(tuple(frames), robot_type=robot_type, execution=execution)


SLOW = _motion(
    [
        Keyframe(0.4, {"rlj3": D(30), "llj2": D(10)}),
        Keyframe(0.3, {"rlj3": D(10)}),
        Keyframe(0.5, {"rlj3": D(40), "llj2": D(-5)}),
    ]
)


def test_sample_grid():
    np.testing.assert_allclose(sample_times(0.1, 0.02), [0, 0.02, 0.04, 0.06, 0.08, 0.1])
    assert sample_times(0.105, 0.02)[-1] == pytest.approx(0.12)  # first sample at or after the end


@pytest.mark.parametrize("method", ["linear", "pchip"])
def test_keyframes_are_reached_at_the_end_of_their_frame(method):
    start = np.zeros(len(J))
    traj = interpolate(SLOW, method=method, start_q_rad=start)
    ends = FrameTimes.of(SLOW).end_s
    table = SLOW.target_table_rad(start)
    np.testing.assert_allclose(traj.q_rad[0], start)
    for k, t_end in enumerate(ends):
        i = int(np.argmin(np.abs(traj.time_s - t_end)))
        assert traj.time_s[i] == pytest.approx(t_end)
        np.testing.assert_allclose(traj.q_rad[i], table[k], atol=1e-12)
    assert traj.unreached == ()
    assert traj.joint_names == J and traj.interpolation == method


def test_linear_is_linear_between_knots():
    traj = interpolate(SLOW, method="linear", start_q_rad=np.zeros(len(J)))
    j = J.index("rlj3")
    first = traj.time_s <= 0.4 + 1e-9
    np.testing.assert_allclose(traj.q_rad[first, j], D(30) * traj.time_s[first] / 0.4, atol=1e-12)


def test_pchip_preserves_shape():
    """Between two knots pchip stays within them (no overshoot), and it is smooth at the knots."""
    traj = interpolate(SLOW, method="pchip", start_q_rad=np.zeros(len(J)), dt_s=0.005)
    j = J.index("rlj3")
    knots_t = np.concatenate([[0.0], FrameTimes.of(SLOW).end_s])
    knots = [0.0, D(30), D(10), D(40)]
    for a, b, qa, qb in zip(knots_t[:-1], knots_t[1:], knots[:-1], knots[1:], strict=True):
        seg = traj.q_rad[(traj.time_s >= a - 1e-9) & (traj.time_s <= b + 1e-9), j]
        assert seg.min() >= min(qa, qb) - 1e-12 and seg.max() <= max(qa, qb) + 1e-12
        assert np.all(np.diff(seg) * np.sign(qb - qa) >= -1e-12)  # monotone on the segment
    # a local extremum knot has zero slope in pchip
    i = int(np.argmin(np.abs(traj.time_s - 0.4)))
    assert abs(traj.q_rad[i + 1, j] - traj.q_rad[i - 1, j]) / 0.01 < 0.05


@pytest.mark.parametrize("method", ["linear", "pchip", "executed"])
def test_speed_limit_and_unreached_report(method):
    fast = _motion([Keyframe(0.04, {"rlj4": D(-60)}), Keyframe(0.4, {"rlj4": D(-60)})])
    traj = interpolate(fast, method=method, start_q_rad=np.zeros(len(J)))
    speed = np.abs(np.diff(traj.q_rad, axis=0)) / np.diff(traj.time_s)[:, None]
    assert speed.max() <= MAX_SPEED_RAD_S + 1e-9
    assert speed.max() == pytest.approx(MAX_SPEED_RAD_S)
    assert len(traj.unreached) == 1 and traj.unreached[0].startswith("frame 0 rlj4")
    # 60 deg needs 0.171 s at the limit; by the end of the 40 ms frame ~14 deg are done
    short = float(traj.unreached[0].split(":")[1].split()[0])
    assert 40 < -short < 52


def test_type2_ankle_speeds():
    m = _motion([Keyframe(0.02, {"llj5": D(70), "llj6": D(-40)}), Keyframe(0.5, {})], robot_type=2)
    traj = interpolate(m, method="linear", start_q_rad=np.zeros(22))
    speed = np.abs(np.diff(traj.q_rad, axis=0)).max(axis=0) / 0.02
    names = joint_names(2)
    assert speed[names.index("llj5")] == pytest.approx(8.80667)
    assert speed[names.index("llj6")] == pytest.approx(3.47234)
    assert np.all(speed <= max_speed_rad_s(2) + 1e-9)


def test_targets_beyond_the_range_are_clamped_and_reported():
    m = _motion([Keyframe(0.6, {"llj3": D(130)})])
    traj = interpolate(m, method="linear", start_q_rad=np.zeros(len(J)))
    assert traj.q_rad[:, J.index("llj3")].max() == pytest.approx(D(100))
    assert any("beyond the joint range" in note for note in traj.unreached)


def test_executed_reach_arrives_one_cycle_after_the_frame():
    """FCP reach: the target is met at the frame's end plus the server's one-cycle lag."""
    traj = interpolate(SLOW, method="executed", start_q_rad=np.zeros(len(J)))
    j = J.index("rlj3")
    assert traj.interpolation == "executed:reach"
    for t_end, target in ((0.4, D(30)), (0.7, D(10)), (1.2, D(40))):
        i = int(np.argmin(np.abs(traj.time_s - (t_end + 0.02))))
        assert traj.q_rad[i, j] == pytest.approx(target, abs=1e-9)
    assert traj.unreached == ()


def test_executed_pcontrol_reports_what_the_p_controller_misses():
    m = _motion([Keyframe(0.1, {"rlj3": D(40)}), Keyframe(0.6, {"rlj3": D(40)})], Execution.PCONTROL)
    traj = interpolate(m, method="executed", start_q_rad=np.zeros(len(J)))
    # P = 0.15 rad/s per degree: ~17 % of the error per cycle, so 0.1 s leaves a large part
    assert traj.unreached and traj.unreached[0].startswith("frame 0 rlj3")
    assert traj.q_rad[-1, J.index("rlj3")] == pytest.approx(D(40), abs=D(2))
    np.testing.assert_allclose(traj.q_target_rad[5, J.index("rlj3")], D(40))


def test_executed_resamples_at_other_dt():
    a = interpolate(SLOW, method="executed", start_q_rad=np.zeros(len(J)))
    b = interpolate(SLOW, method="executed", start_q_rad=np.zeros(len(J)), dt_s=0.01)
    np.testing.assert_allclose(b.q_rad[::2], a.q_rad, atol=1e-12)


def test_default_start_is_the_stand_pose():
    traj = interpolate(SLOW, method="linear")
    np.testing.assert_allclose(traj.q_rad[0], standing_pose_rad(0))


def test_bad_options_name_the_choices():
    with pytest.raises(ConfigError, match="executed, pchip, linear"):
        interpolate(SLOW, method="cubic")
    with pytest.raises(ConfigError, match="dt"):
        interpolate(SLOW, dt_s=0.0)
    with pytest.raises(ConfigError, match="22 joints"):
        interpolate(SLOW, start_q_rad=np.zeros(3))


def test_sampled_keyframes_replay_the_trajectory():
    """One reach frame per sample: the player reproduces the samples, one cycle late (the lag)."""
    from k2p.motion.player import execute_kinematic
    from k2p.motion.sampled import keyframes_from_trajectory, lead_in_s

    traj = interpolate(SLOW, method="pchip")
    kf = keyframes_from_trajectory(traj)
    assert kf.execution is Execution.REACH and len(kf.frames) == len(traj.time_s) - 1
    run = execute_kinematic(kf, traj.q_rad[0], hold_s=0.02)
    np.testing.assert_allclose(run.q_rad[1:], traj.q_rad, atol=1e-12)
    # a lead-in from another start pose, at half the speed limit, in whole cycles
    start = traj.q_rad[0].copy()
    start[J.index("llj3")] += D(30)
    assert lead_in_s(start, traj.q_rad[0], 0) == pytest.approx(0.18)  # 30 deg / 3.07 rad/s = 0.17 s
    assert len(keyframes_from_trajectory(traj, start_q_rad=start).frames) == len(kf.frames) + 1
