"""The evaluation protocol: determinism, worker independence, and the ``k2p eval --json`` keys."""

from __future__ import annotations

import json

import pytest
from _shared import EXTERNAL

from k2p.cli import main
from k2p.motion.bench import bench_motion, run_bench
from k2p.motion.episode import run_episode
from k2p.motion.evaluate import Protocol, evaluate, trial_ball_offset
from k2p.motion.player import KeyframePlayer
from k2p.motion.world import KickWorld, WorldConfig


def _make():
    return KeyframePlayer(bench_motion(0))


def test_evaluation_deterministic_and_worker_independent():
    a = evaluate(_make, WorldConfig(), trials=3, seed=5)
    b = evaluate(_make, WorldConfig(), trials=3, seed=5, workers=2)
    assert a == b
    c = evaluate(_make, WorldConfig(), trials=3, seed=6)
    assert [r.ball_offset_m for r in a.results] != [r.ball_offset_m for r in c.results]
    for r in a.results:
        assert abs(r.ball_offset_m[0]) <= 0.02 and abs(r.ball_offset_m[1]) <= 0.02


def test_trial_offsets_are_seeded():
    assert trial_ball_offset(1, 2, 0.02) == trial_ball_offset(1, 2, 0.02)
    assert trial_ball_offset(1, 2, 0.02) != trial_ball_offset(1, 3, 0.02)


def test_run_episode_fills_rollout(tmp_path):
    world = KickWorld(WorldConfig())
    rollout = run_episode(world, _make(), max_time_s=0.5, seed=1, source="bench")
    assert rollout.steps == 25
    assert rollout.qpos.shape == (25, world.model.nq)
    rollout.save(tmp_path / "r.npz")
    from k2p.motion.rollout import Rollout

    assert Rollout.load(tmp_path / "r.npz").steps == 25


def test_eval_json_keys(tmp_path, capsys):
    from k2p.motion.formats import save_motion

    path = tmp_path / "kick.kf.toml"
    save_motion(bench_motion(0), path)
    assert main(["eval", str(path), "--trials", "2", "--json", "--workers", "1"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in (
        "trials",
        "accuracy",
        "distance_mean_m",
        "distance_std_m",
        "distance_counted_mean_m",
        "lateral_mean_m",
        "lateral_abs_mean_m",
        "height_max_mean_m",
        "fall_rate",
        "seed",
    ):
        assert key in out
    assert out["trials"] == 2


def test_eval_missing_file_is_one_line_error(capsys):
    assert main(["eval", "/nonexistent/kick.kf.toml", "--trials", "1"]) == 2
    assert "no such file" in capsys.readouterr().err


def test_bench_figures():
    r = run_bench(seconds=0.2)
    assert r.world_cycles_per_s > 0 and r.bare_cycles_per_s > 0
    assert 0 < r.ratio < 1.5


@pytest.mark.slow
def test_full_100_trial_protocol_is_reproducible():
    a = evaluate(_make, WorldConfig(), trials=100, seed=0, workers=2)
    b = evaluate(_make, WorldConfig(), trials=100, seed=0, workers=1)
    assert a == b
    assert a.trials == 100


def test_ut_austin_villa_kick_end_to_end():
    """UT Austin Villa's own keyframe kick (right leg) kicks in our world: 5.8 ± 0.3 m over 100
    trials (docs/simulation.md); published SimSpark figure for a keyframe kick 6.27 ± 5.03 m."""
    import warnings

    from k2p.motion.sources import SourceOptions, load_source

    ut = EXTERNAL / "utaustinvilla"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        source = load_source(
            ut / "skills" / "kick.skl",
            SourceOptions(
                params=(ut / "paramfiles" / "defaultParams.txt", ut / "paramfiles" / "defaultParams_t0.txt"),
                skill="SKILL_KICK_RIGHT_LEG",
            ),
        )
        name, make, robot_type = source.name, source.make_policy, source.robot_type
    report = evaluate(make, WorldConfig(robot_type=robot_type), trials=2, seed=0, source=name)
    assert report.accuracy == 1.0 and report.fall_rate == 0.0, report.summary_line()
    assert 4.0 < report.distance_mean_m < 8.0, report.summary_line()
    # finishing the roll with the drag law gives the simulated rest point (measured: 2.6 mm)
    simulated = evaluate(
        make,
        WorldConfig(robot_type=robot_type),
        trials=2,
        seed=0,
        source=name,
        protocol=Protocol(extrapolate_roll=False),
    )
    for a, b in zip(report.results, simulated.results, strict=True):
        assert a.distance_m == pytest.approx(b.distance_m, abs=0.01)
        assert a.lateral_m == pytest.approx(b.lateral_m, abs=0.01)
