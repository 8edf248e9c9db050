"""The kicking foot found from the motion, and the protocol's foot/start/after options: a left
kick is judged against a ball in front of the left foot, and evaluates as well as its mirror."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from _formats_files import external, ut_params

from k2p.motion.errors import ConfigError
from k2p.motion.evaluate import Protocol, evaluate, prepare, run_trial, trial_ball_offset
from k2p.motion.formats import load_motion, mirror_motion
from k2p.motion.joints import limits_rad
from k2p.motion.kick_foot import kicking_foot
from k2p.motion.player import execute_kinematic
from k2p.motion.report import KickReport, TrialResult
from k2p.motion.sources import keyframe_source
from k2p.motion.world import KickWorld, WorldConfig
from k2p.motion.world.stand import standing_pose_rad

OUR_KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_right.kf.toml"

# Every shared team kick, with the foot that kicks (from the file or skill name, or, for the
# RoboNewbie kick, from its columns: the left leg swings).
KICKS = [
    ("utaustinvilla/skills/kick.skl", {"params": 0}, "left"),
    ("utaustinvilla/skills/kick.skl", {"params": 0, "skill": "SKILL_KICK_RIGHT_LEG"}, "right"),
    *[("utaustinvilla/skills/kick.skl", {"params": t}, "left") for t in (1, 2, 3, 4)],
    ("miracle3d/skills/dajiao_master.skl", {}, "left"),
    ("miracle3d/skills/dajiao_master.skl", {"skill": "SKILL_DAJIAO_RIGHT_LEG"}, "right"),
    ("miracle3d/skills/slowpass.skl", {}, "left"),
    ("fcportugal/slot/r0/Kick_Motion.xml", {}, "right"),
    ("fcportugal/slot/r4/Kick_Motion.xml", {}, "right"),
    ("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Right.txt", {}, "right"),
    ("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Left.txt", {}, "left"),
    ("robonewbie/kick_Rijeka2013.txt", {}, "left"),
]


def _load(rel: str, kw: dict):
    kw = dict(kw)
    if "params" in kw:
        kw["params"] = ut_params(kw["params"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_motion(OUR_KICK if rel == "ours" else external(rel), **kw)


@pytest.mark.parametrize(
    "rel, kw, foot", KICKS + [("ours", {}, "right")], ids=lambda x: x if isinstance(x, str) else ""
)
def test_kicking_foot_of_every_team_kick_and_of_its_mirror(rel, kw, foot):
    motion = _load(rel, kw)
    for m, expected in ((motion, foot), (mirror_motion(motion), "left" if foot == "right" else "right")):
        q = execute_kinematic(m, standing_pose_rad(m.robot_type), hold_s=0.2).q_rad
        estimate = kicking_foot(m.robot_type, q)
        assert estimate.foot == expected
        assert estimate.margin_m > 0.10 and estimate.clear, estimate  # a clear decision, not a coin toss
    # the mirror's evidence is the original's, sides swapped
    mirrored = kicking_foot(
        motion.robot_type,
        execute_kinematic(mirror_motion(motion), standing_pose_rad(motion.robot_type), hold_s=0.2).q_rad,
    )
    original = kicking_foot(
        motion.robot_type, execute_kinematic(motion, standing_pose_rad(motion.robot_type), hold_s=0.2).q_rad
    )
    assert mirrored.lift_m["left"] == pytest.approx(original.lift_m["right"], abs=1e-9)
    assert mirrored.reach_m["right"] == pytest.approx(original.reach_m["left"], abs=1e-9)


def test_a_standing_motion_has_no_clear_foot():
    stand = _load("utaustinvilla/skills/stand.skl", {})
    estimate = kicking_foot(0, execute_kinematic(stand, standing_pose_rad(0), hold_s=0.2).q_rad)
    assert estimate.margin_m < 0.01 and not estimate.clear


def test_left_kick_evaluates_as_well_as_its_mirror():
    # our right kick and its mirror image, the same trials: the mirror meets the mirrored ball
    motion = _load("ours", {})
    right = evaluate(keyframe_source(motion), WorldConfig(), trials=4, seed=0, workers=2)
    left = evaluate(keyframe_source(mirror_motion(motion)), WorldConfig(), trials=4, seed=0, workers=2)
    assert (right.foot, left.foot) == ("right", "left")
    assert right.accuracy == left.accuracy == 1.0
    assert left.distance_mean_m == pytest.approx(right.distance_mean_m, rel=0.02), (left, right)
    assert left.lateral_mean_m == pytest.approx(-right.lateral_mean_m, abs=0.05)


def test_ut_left_skill_is_judged_in_front_of_the_left_foot():
    left = _load("utaustinvilla/skills/kick.skl", {"params": 0})
    right = _load("utaustinvilla/skills/kick.skl", {"params": 0, "skill": "SKILL_KICK_RIGHT_LEG"})
    a = evaluate(keyframe_source(left), WorldConfig(), trials=3, seed=0, workers=2)
    b = evaluate(keyframe_source(right), WorldConfig(), trials=3, seed=0, workers=2)
    assert a.foot == "left" and b.foot == "right"
    assert a.accuracy == b.accuracy == 1.0
    assert a.distance_mean_m == pytest.approx(b.distance_mean_m, rel=0.05)
    assert a.distance_mean_m > 3.0  # 3.56 m here over 20 trials (docs/simulation.md), the server 4.21 m


def test_forced_foot_places_the_ball_in_front_of_it():
    world = KickWorld(WorldConfig())
    world.reset(ball_offset_m=(0.0, 0.01), foot="right")
    right = world.ball_start_world.copy()
    world.reset(ball_offset_m=(0.0, 0.01), foot="left")
    left = world.ball_start_world.copy()
    # the settled stand is symmetric: the left ball is the right one mirrored in y
    assert left[0] == pytest.approx(right[0], abs=1e-4)
    assert left[1] == pytest.approx(-right[1], abs=1e-3)
    assert right[1] < 0 < left[1]
    report = evaluate(
        keyframe_source(_load("ours", {})), WorldConfig(), trials=2, seed=0, protocol=Protocol(foot="left")
    )
    assert report.foot == "left"
    assert report.distance_mean_m < 0.5  # the right foot swings past a ball on the left (brushing it at most)


def test_start_first_frame_settles_in_the_kicks_first_pose():
    motion = _load("fcportugal/slot/r0/Kick_Motion.xml", {})
    setup = prepare(keyframe_source(motion), Protocol(start="first-frame"))
    first = motion.target_table_rad(standing_pose_rad(0))[0]
    np.testing.assert_allclose(setup.start_pose_rad, np.clip(first, *limits_rad(0)))
    world = KickWorld(WorldConfig())
    obs = world.reset(start_pose_rad=setup.start_pose_rad)
    assert np.max(np.abs(obs.q_rad - setup.start_pose_rad)) < np.radians(3)
    assert np.max(np.abs(obs.q_rad - standing_pose_rad(0))) > np.radians(5)  # not the stand


def test_after_stand_returns_to_the_standing_pose():
    motion = _load("utaustinvilla/skills/kick.skl", {"params": 0, "skill": "SKILL_KICK_RIGHT_LEG"})
    world = KickWorld(WorldConfig())
    offset = trial_ball_offset(0, 0, 0.02)
    run_trial(world, keyframe_source(motion)(), offset, Protocol(after="hold"))
    held = world.observe().q_rad
    run_trial(world, keyframe_source(motion)(), offset, Protocol(after="stand"))
    stood = world.observe().q_rad
    stand = standing_pose_rad(0)
    assert np.max(np.abs(stood - stand)) < np.radians(2)
    assert np.max(np.abs(held - stand)) > np.radians(10)  # the kick's last pose is not the stand


def test_protocol_options_are_validated_and_the_report_keeps_its_old_form():
    for bad in ({"foot": "middle"}, {"start": "sit"}, {"after": "dance"}):
        with pytest.raises(ConfigError, match="valid"):
            Protocol(**bad)
    trial = TrialResult(1.0, 0.0, 0.0, 2.0, True, False)
    report = KickReport.from_results("x", 0, 0, [trial])  # without a foot: the right one, as before
    assert report.foot == "right" and report.to_dict()["foot"] == "right"
    assert "right foot" in report.summary_line()
