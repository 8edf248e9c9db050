"""k2p's own default kick, keyframes/k2p_kick_right.kf.toml (issue [K] item 6; docs/default_kick.md).

Fast: the file loads strictly (every target inside its joint range), every frame that is meant to
arrive can arrive at the speed limit, the kinematic execution ends in the standing pose, three
kicks of a ball on its spot or nearer go most of the documented distance without a fall, from the
file and replayed as 20 ms frames; the file is the whip design's start.
Slow: the 100-trial protocol (seed 0) in the calibrated kick world gives the documented figures.
SimSpark: ten protocol kicks in the real server give the documented figure's order.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from k2p.motion.evaluate import Protocol, evaluate, run_trial
from k2p.motion.formats import load_motion
from k2p.motion.joints import CYCLE_S, limits_rad, max_speed_rad_s
from k2p.motion.keyframe import Execution
from k2p.motion.player import KeyframePlayer, execute_kinematic, frame_cycles
from k2p.motion.sources import keyframe_source
from k2p.motion.world import KickWorld, WorldConfig
from k2p.motion.world.stand import standing_pose_rad

REPO = Path(__file__).resolve().parents[1]
KICK = REPO / "keyframes" / "k2p_kick_right.kf.toml"
ARRIVING_FRAMES = (0, -3, -2, -1)
"""The weight shift, the return of the kick leg, the weight back and the final hold must arrive;
the draw-back, the swing and the follow-through run the joints as fast as the servos allow."""

MUJOCO_100 = {"distance_mean_m": 4.59, "accuracy": 1.0, "fall_rate": 0.0}
"""docs/default_kick.md: ``k2p eval keyframes/k2p_kick_right.kf.toml`` (100 trials, seed 0)."""
SIMSPARK_100_DISTANCE_M = 4.99
"""docs/default_kick.md: ``k2p eval ... --sim simspark --workers 2`` (100 trials, seed 0)."""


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


def test_kick_frames_are_speed_feasible(kick):
    """Each arriving frame asks for no more than the speed limit on any joint:
    |target change| <= limit x (frame cycles - 1), the one cycle of actuation lag excluded."""
    table = kick.target_table_rad(standing_pose_rad(0))
    rows = np.vstack([standing_pose_rad(0), table])
    speed = max_speed_rad_s(0)
    n = len(kick.frames)
    for i in (k % n for k in ARRIVING_FRAMES):
        cycles = frame_cycles(kick.frames[i].duration_s, kick.execution)
        assert cycles >= 2
        needed = np.abs(rows[i + 1] - rows[i]) / ((cycles - 1) * CYCLE_S)
        assert np.all(needed <= speed + 1e-9), f"frame {i + 1} needs {needed.max():.2f} rad/s"


def test_kick_kinematic_execution_returns_to_stand(kick):
    traj = execute_kinematic(kick, standing_pose_rad(0), hold_s=0.2)
    assert np.max(np.abs(traj.q_rad[-1] - standing_pose_rad(0))) < math.radians(0.5)
    step = np.abs(np.diff(traj.q_rad, axis=0))
    assert np.all(step <= max_speed_rad_s(0) * CYCLE_S + 1e-9)
    # the swing is fast: the right hip pitch moves at >= half the speed limit for several cycles
    r3 = list(kick.joint_names).index("rlj3")
    assert np.sum(step[:, r3] > 0.5 * max_speed_rad_s(0)[r3] * CYCLE_S) >= 4


NEAR_OFFSETS_M = ((0.0, 0.0), (-0.01, 0.01), (0.005, -0.015))
"""Balls on the spot or nearer: the kick reaches them all (docs/default_kick.md: 1–2 cm further
away the swing grazes some, in both simulators)."""


def _kicks(source) -> list:
    world = KickWorld(WorldConfig())
    return [run_trial(world, KeyframePlayer(source), offset, Protocol()) for offset in NEAR_OFFSETS_M]


def test_kick_three_kicks_forward(kick):
    for r in _kicks(kick):
        assert r.counted and not r.fell
        assert r.distance_m > 0.8 * MUJOCO_100["distance_mean_m"]
        assert abs(r.lateral_m) < 0.1 * r.distance_m


def test_kick_survives_the_20ms_replay(kick):
    """Retargeting and cloning replay the kick as one ``reach`` frame per 20 ms sample of its
    kinematic execution; the design search scores that replay too, so it must still kick."""
    sys.path.insert(0, str(REPO / "scripts"))
    try:
        from design_default_kick import replayed
    finally:
        sys.path.pop(0)
    for r in _kicks(replayed(kick)):
        assert r.counted and not r.fell
        assert r.distance_m > 0.8 * MUJOCO_100["distance_mean_m"]


@pytest.mark.slow
def test_kick_meets_documented_figures(kick):
    report = evaluate(keyframe_source(kick), WorldConfig(), trials=100, seed=0, workers=2)
    assert report.distance_mean_m == pytest.approx(MUJOCO_100["distance_mean_m"], rel=0.03), report.summary_line()
    assert report.accuracy >= MUJOCO_100["accuracy"] - 0.02, report.summary_line()
    assert report.fall_rate <= MUJOCO_100["fall_rate"] + 0.02, report.summary_line()


def _ten_server_kicks(path: Path):
    """Ten protocol kicks (seed 0) of a kick file in the real server (the test asks for
    ``simspark_install``: a missing server fails in CI)."""
    from k2p.motion.simspark import SimSparkWorld

    kick = load_motion(path, strict=True)
    return evaluate(keyframe_source(kick), WorldConfig(), trials=10, seed=0, make_world=SimSparkWorld, workers=2)


@pytest.mark.simspark
def test_kick_in_the_server(simspark_install):
    """Ten protocol kicks (seed 0) in the real server: the distance of the documented 100-trial
    figure's order (within 25 %: ten kicks of a kick whose spread is ~20 %), no more than one miss
    or fall."""
    report = _ten_server_kicks(KICK)
    assert report.distance_mean_m == pytest.approx(SIMSPARK_100_DISTANCE_M, rel=0.25), report.summary_line()
    assert report.accuracy >= 0.9 and report.fall_rate <= 0.1, report.summary_line()


def test_the_kick_is_the_whip_designs_start(kick):
    """keyframes/k2p_kick_right.kf.toml is exactly what ``design_default_kick.py --design whip
    --generations 0`` builds: the design's start values (docs/default_kick.md says why)."""
    sys.path.insert(0, str(REPO / "scripts"))
    try:
        from design_default_kick import Space, build_kick
    finally:
        sys.path.pop(0)
    space = Space("whip")
    built = build_kick(dict(zip(space.names, space.start, strict=True)), "k2p_kick_right")
    assert len(kick.frames) == len(built.frames)
    for ours, theirs in zip(kick.frames, built.frames, strict=True):
        assert ours.duration_s == pytest.approx(theirs.duration_s, abs=1e-9)
        assert set(ours.targets_rad) == set(theirs.targets_rad)
        for joint, value in theirs.targets_rad.items():
            assert ours.targets_rad[joint] == pytest.approx(value, abs=1e-6)
