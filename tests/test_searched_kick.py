"""keyframes/k2p_kick_right_searched.kf.toml: our default kick searched in the league's server
(docs/finetune.md, "From a searched keyframe"; docs/search.md).

Fast: it is the default kick with only the fold, the wait and the swing (frames 4-6) changed, each
target within the search's ±10° and each duration within its 0.5-1.5x; it loads strictly.
Slow: the 100-trial protocol (seed 0) in the kick world gives the documented figures, further than
the default kick's. SimSpark: ten kicks in the real server go further than the default kick's ten.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from test_default_kick import KICK as DEFAULT
from test_default_kick import MUJOCO_100 as DEFAULT_MUJOCO_100
from test_default_kick import _ten_server_kicks

from k2p.motion.evaluate import evaluate
from k2p.motion.formats import load_motion
from k2p.motion.joints import limits_rad
from k2p.motion.sources import keyframe_source
from k2p.motion.world import WorldConfig
from k2p.motion.world.stand import standing_pose_rad

SEARCHED = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_right_searched.kf.toml"
SEARCHED_FRAMES = (3, 4, 5)
"""0-based: frames 4 (the fold), 5 (the wait) and 6 (the swing) of the file."""
SEARCH_RANGE_RAD = math.radians(10.0)

MUJOCO_100_DISTANCE_M = 5.60
"""docs/finetune.md: ``k2p eval keyframes/k2p_kick_right_searched.kf.toml`` (100 trials, seed 0)."""


@pytest.fixture(scope="module")
def kicks():
    return load_motion(DEFAULT, strict=True), load_motion(SEARCHED, strict=True)


def test_searched_kick_changes_only_the_searched_frames_within_the_searched_ranges(kicks):
    default, searched = kicks
    assert searched.name == "k2p_kick_right_searched"
    assert len(searched.frames) == len(default.frames)
    lower, upper = limits_rad(0)
    stand = standing_pose_rad(0)
    table_default = default.target_table_rad(stand)
    table_searched = searched.target_table_rad(stand)
    assert np.all(table_searched >= lower - 1e-12) and np.all(table_searched <= upper + 1e-12)
    changed = set()
    for i, (ours, base) in enumerate(zip(searched.frames, default.frames, strict=True)):
        if i in SEARCHED_FRAMES:
            assert 0.5 * base.duration_s - 1e-9 <= ours.duration_s <= 1.5 * base.duration_s + 1e-9
            step = np.abs(table_searched[i] - table_default[i])
            assert np.all(step <= SEARCH_RANGE_RAD + 1e-9), f"frame {i + 1}: {np.degrees(step.max()):.2f} deg"
            if np.any(step > 1e-6) or ours.duration_s != pytest.approx(base.duration_s):
                changed.add(i)
        else:
            assert ours.duration_s == pytest.approx(base.duration_s, abs=1e-12)
            assert ours.targets_rad.keys() == base.targets_rad.keys()
            for joint, value in base.targets_rad.items():
                assert ours.targets_rad[joint] == pytest.approx(value, abs=1e-9)
    assert changed == set(SEARCHED_FRAMES)
    # the kick still ends in the standing pose
    assert np.allclose(table_searched[-1], stand, atol=1e-9)


@pytest.mark.slow
def test_searched_kick_meets_its_documented_figures_and_beats_the_default(kicks):
    default, searched = kicks
    report = evaluate(keyframe_source(searched), WorldConfig(), trials=100, seed=0, workers=2)
    assert report.distance_mean_m == pytest.approx(MUJOCO_100_DISTANCE_M, rel=0.03), report.summary_line()
    assert report.accuracy == 1.0 and report.fall_rate == 0.0, report.summary_line()
    assert report.distance_mean_m > 1.15 * DEFAULT_MUJOCO_100["distance_mean_m"], report.summary_line()


@pytest.mark.simspark
def test_searched_kick_goes_further_in_the_server(simspark_install):
    """Ten protocol kicks (seed 0) of each file in the real server: the searched kick goes at
    least 1.05x as far as the default (100 kicks: 5.86 against 4.99 m, 1.17x), without a miss
    or a fall."""
    base, ours = _ten_server_kicks(DEFAULT), _ten_server_kicks(SEARCHED)
    assert ours.accuracy == 1.0 and ours.fall_rate == 0.0, ours.summary_line()
    assert ours.distance_mean_m >= 1.05 * base.distance_mean_m, (base.summary_line(), ours.summary_line())
