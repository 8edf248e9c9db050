"""Issue [C] item 3: the default kick retargeted from type 0 to types 1-4 (slow).

100 trials per type in the kick world (the evaluation protocol, seed 0): on types 1 and 2 the
retargeted kick goes at least 75 % as far as the original on type 0 (measured 79 % and 89 %), with
accuracy >= 90 % and falls <= 10 %. On types 3 and 4 it does not (docs/retarget.md: type 3 falls
after the swing, type 4 reaches 52 %): those two are strict expected failures, so the day
they kick the test says so.
"""

from __future__ import annotations

from pathlib import Path

import pytest

KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_right.kf.toml"
TRIALS = 100

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def baseline():
    from k2p.motion.evaluate import evaluate
    from k2p.motion.formats import load_motion
    from k2p.motion.sources import keyframe_source
    from k2p.motion.world import WorldConfig

    motion = load_motion(KICK)
    assert motion.robot_type == 0
    report = evaluate(keyframe_source(motion), WorldConfig(robot_type=0), trials=TRIALS, seed=0)
    return motion, report


KNOWN_SHORT = pytest.mark.xfail(
    strict=True, reason="docs/retarget.md: the whip's momentum tips type 3 after the swing; type 4 reaches 52 %"
)


@pytest.mark.parametrize("target_type", [1, 2, pytest.param(3, marks=KNOWN_SHORT), pytest.param(4, marks=KNOWN_SHORT)])
def test_retargeted_default_kick_kicks(baseline, target_type):
    from k2p.motion.evaluate import evaluate
    from k2p.motion.interpolate import default_start_pose, interpolate
    from k2p.motion.retarget import nao_adapter, retarget
    from k2p.motion.sampled import keyframes_from_trajectory
    from k2p.motion.sources import keyframe_source
    from k2p.motion.world import WorldConfig

    motion, base = baseline
    result = retarget(interpolate(motion), nao_adapter(0), nao_adapter(target_type))
    assert result.report.meets_goals
    kf = keyframes_from_trajectory(result.trajectory, start_q_rad=default_start_pose(target_type))
    report = evaluate(keyframe_source(kf), WorldConfig(robot_type=target_type), trials=TRIALS, seed=0)
    assert report.distance_mean_m >= 0.75 * base.distance_mean_m
    assert report.accuracy >= 0.9
    assert report.fall_rate <= 0.1
