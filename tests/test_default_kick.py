"""k2p's own default kick, keyframes/k2p_kick_right.kf.toml (issue [A] item 6; docs/default_kick.md).

Fast: the file loads strictly (every target inside its joint range), every frame either can arrive
within the speed limit or is one of the two swing frames that run the kick leg at the limit, the
kinematic execution ends in the standing pose, and the protocol's first three kicks go as far as
they go today. Slow: the 100-trial protocol (seed 0) gives today's figures of docs/default_kick.md
(`k2p eval keyframes/k2p_kick_right.kf.toml --json`) to within a few per cent.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from k2p.motion.evaluate import evaluate
from k2p.motion.formats import load_motion
from k2p.motion.joints import CYCLE_S, limits_rad, max_speed_rad_s
from k2p.motion.keyframe import Execution
from k2p.motion.player import execute_kinematic, frame_cycles
from k2p.motion.sources import keyframe_source
from k2p.motion.world import WorldConfig
from k2p.motion.world.stand import standing_pose_rad

KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_right.kf.toml"
SWING_FRAMES = (2, 3)
"""The two parts of the swing ask for more than the speed limit: the servos run the kick leg at
the limit; every other frame (shift, draw-back, follow-through, return, weight back, hold) asks
for at most half of it."""


@pytest.fixture(scope="module")
def kick():
    return load_motion(KICK, strict=True)


def test_kick_file_loads_within_ranges(kick):
    assert kick.robot_type == 0
    assert kick.execution is Execution.REACH
    assert kick.name == "k2p_kick_right"
    lower, upper = limits_rad(0)
    table = kick.target_table_rad(standing_pose_rad(0))
    assert np.all(table >= lower - 1e-12) and np.all(table <= upper + 1e-12)
    # the kick ends where it started: the standing pose
    assert np.allclose(table[-1], standing_pose_rad(0), atol=1e-9)
    # it is a right-leg kick: the right hip pitch swings further forward than the left ever goes
    names = list(kick.joint_names)
    r3, l3 = names.index("rlj3"), names.index("llj3")
    assert table[:, r3].max() > table[:, l3].max() + math.radians(15)


def test_kick_frames_are_speed_feasible_or_at_the_limit(kick):
    """Every frame: |target change| / (limit x (cycles - 1)), the one cycle of actuation lag
    excluded, is at most 0.5 (measured: 0.44 at most) outside the swing; the swing frames need
    more than the limit (2.9 and 1.5 times) and the kinematic execution runs the fastest joint at
    the limit in every one of their cycles."""
    table = kick.target_table_rad(standing_pose_rad(0))
    rows = np.vstack([standing_pose_rad(0), table])
    speed = max_speed_rad_s(0)
    traj = execute_kinematic(kick, standing_pose_rad(0))
    step = np.abs(np.diff(traj.q_rad, axis=0)) / (speed * CYCLE_S)  # per cycle, fraction of the limit
    start = 0
    assert len(kick.frames) == 8
    for i, frame in enumerate(kick.frames):
        cycles = frame_cycles(frame.duration_s, kick.execution)
        needed = float((np.abs(rows[i + 1] - rows[i]) / (max(cycles - 1, 1) * CYCLE_S * speed)).max())
        if i in SWING_FRAMES:
            assert needed > 1.4, f"frame {i + 1} needs only {needed:.2f} of the limit"
            # the command of a cycle acts one cycle later: the frame's steps are shifted by one
            assert np.all(step[start + 1 : start + cycles + 1].max(axis=1) > 0.99), f"frame {i + 1} below the limit"
        else:
            assert needed <= 0.5, f"frame {i + 1} needs {needed:.2f} of the limit"
        start += cycles


def test_kick_kinematic_execution_returns_to_stand(kick):
    traj = execute_kinematic(kick, standing_pose_rad(0), hold_s=0.2)
    assert np.max(np.abs(traj.q_rad[-1] - standing_pose_rad(0))) < math.radians(0.01)  # measured: 0
    step = np.abs(np.diff(traj.q_rad, axis=0))
    assert np.all(step <= max_speed_rad_s(0) * CYCLE_S + 1e-9)
    # the swing really is fast: the right hip pitch moves at the speed limit for 5 cycles and at
    # >= 75 % of it for 8 (reach frames spread a frame's change evenly over its cycles)
    r3 = list(kick.joint_names).index("rlj3")
    limit = max_speed_rad_s(0)[r3] * CYCLE_S
    assert np.sum(step[:, r3] > 0.99 * limit) == 5
    assert np.sum(step[:, r3] > 0.75 * limit) == 8


def test_kick_three_trials_forward(kick):
    """The protocol's trials 0-2 (seed 0): 5.48, 4.58, 4.68 m; lateral +0.13, +0.18, -0.06 m."""
    report = evaluate(keyframe_source(kick), WorldConfig(), trials=3, seed=0)
    distances = [r.distance_m for r in report.results]
    laterals = [r.lateral_m for r in report.results]
    assert all(r.counted and not r.fell for r in report.results)
    np.testing.assert_allclose(distances, [5.48, 4.58, 4.68], atol=0.1)
    np.testing.assert_allclose(laterals, [0.13, 0.18, -0.06], atol=0.05)


@pytest.mark.slow
def test_kick_gives_the_documented_figures(kick):
    """docs/default_kick.md: 100 %, 4.78 ± 0.34 m, lateral +0.07 m (|0.09|), height 0.08 m, no
    falls (the issue's thresholds, 3 m / 90 % / 90 % upright, are far below)."""
    report = evaluate(keyframe_source(kick), WorldConfig(), trials=100, seed=0, workers=2)
    line = report.summary_line()
    assert report.accuracy == 1.0 and report.fall_rate == 0.0, line
    assert report.distance_mean_m == pytest.approx(4.78, abs=0.1), line
    assert report.distance_std_m == pytest.approx(0.34, abs=0.05), line
    assert report.lateral_mean_m == pytest.approx(0.07, abs=0.03), line
    assert report.lateral_abs_mean_m == pytest.approx(0.09, abs=0.03), line
    assert report.height_max_mean_m == pytest.approx(0.08, abs=0.02), line
