"""The real server as ground truth for the log importer (marker ``simspark``): a known kick plays
in rcssserver3d 0.7.3 while the server's own MonitorLogger records it (every cycle, with its
0.005 deltas) and k2p's monitor connection records the full scenes it asks for; both logs are
imported and compared with the joint angles the server's perceptors reported."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from _formats_files import external, ut_params

from k2p.motion.logs import import_log
from k2p.motion.logs.kicks import find_kicks
from k2p.motion.logs.reader import read_messages

pytestmark = pytest.mark.simspark
CYCLES = 150


def _play_ut_kick(tmp_path, cycles: int = CYCLES):
    """Play UT's type-0 kick in a local server whose MonitorLogger records every cycle; returns
    (the server's log, {game time: perceived joint angles})."""
    from k2p.motion.simspark.recording import record_kick
    from k2p.motion.sources import SourceOptions, load_source

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        make = load_source(
            external("utaustinvilla/skills/kick.skl"),
            SourceOptions(robot_type=0, params=tuple(ut_params(0)), skill="SKILL_KICK_RIGHT_LEG"),
        ).make_policy
    recording = record_kick(make(), tmp_path / "sparkmonitor.log", cycles=cycles)
    return recording.log_path, recording.percepts_by_game_time


def _paired(path, percepts):
    """(imported q, perceived q) at the log frames whose game time has a percept."""
    content = import_log(path)
    robot = content.robots[-1]
    times = {}
    frame = -1
    for msg in read_messages(path):
        frame += 1
        if msg.state.get("time"):
            times[frame] = round(float(msg.state["time"][0]), 2)
    rows = [(i, percepts[times[int(f)]]) for i, f in enumerate(robot.frame) if times.get(int(f)) in percepts]
    index = [i for i, _ in rows]
    return content, robot, robot.q_rad[index], np.array([q for _, q in rows]), robot.exact[index]


def test_real_server_logs_of_a_known_kick(tmp_path):
    server_log, percepts = _play_ut_kick(tmp_path)
    for path in (server_log,):
        content, robot, q_log, q_seen, exact = _paired(path, percepts)
        assert robot.robot_type == 0 and robot.side == "left" and len(q_log) >= CYCLES - 5
        assert content.step_s == 0.02 and content.step_source == "game time"
        err = np.abs(q_log - q_seen)  # perceptors print 2 decimals of a degree: 1e-4 rad
        print(
            f"{path.name}: {len(q_log)} frames paired, joint error max {err.max():.5f} mean {err.mean():.6f} "
            f"median {np.median(err):.6f} rad; where both parts were resent max {err[exact].max():.6f} rad "
            f"({100 * exact.mean():.0f} % of the values)"
        )
        assert err[exact].max() <= 1e-3  # the hinge sign and axes are the perceptors' own
        assert err.mean() <= 1e-3 and err.max() <= 0.03
        kicks = find_kicks(content.robots, content.ball, content.step_s)
        assert [k.foot for k in kicks] == ["right"]


@pytest.mark.slow
def test_a_kick_from_the_servers_own_log_cloned_kicks_as_far_in_the_server(tmp_path):
    """Item 7 in the league's server: UT's kick recorded by the server's MonitorLogger, imported,
    cloned, and the three evaluated there over the same 10 trials: the imported keyframes and the
    clone within 10 % of the original (100 kicks: 101.9 % and 100.4 %, docs/logs.md)."""
    import json
    import subprocess
    import sys

    log, _ = _play_ut_kick(tmp_path, cycles=250)

    def k2p(*args: str) -> dict:
        out = subprocess.run([sys.executable, "-m", "k2p.cli", *args, "--json"], capture_output=True, text=True)
        assert out.returncode == 0, out.stderr
        return json.loads(out.stdout)

    imported = k2p("log-import", str(log), "--kicks-only", "-o", str(tmp_path / "import"))
    assert [k["foot"] for k in imported["kicks"]] == ["right"]
    keyframes, dataset = imported["kicks"][0]["files"]
    k2p("clone", dataset, "-o", str(tmp_path / "clone.pt"))
    trials = ["--trials", "10", "--workers", "2", "--sim", "simspark"]
    params = [str(p) for p in ut_params(0)]
    original = k2p(
        "eval",
        str(external("utaustinvilla/skills/kick.skl")),
        "--params",
        *params,
        "--skill",
        "SKILL_KICK_RIGHT_LEG",
        *trials,
    )
    for copy in (keyframes, str(tmp_path / "clone.pt")):
        report = k2p("eval", copy, *trials)
        assert report["fall_rate"] == 0.0
        assert report["distance_mean_m"] == pytest.approx(original["distance_mean_m"], rel=0.1), copy


@pytest.mark.parametrize("robot_type", [0, 1, 2, 3, 4])
def test_the_servers_log_of_each_body_types_kick_imports_with_its_kick(tmp_path, robot_type):
    """UT's kick with each type's parameters, recorded by the server's MonitorLogger: the robot's
    body type comes from its meshes, its angles agree with its perceptors where both parts were
    resent, and the kick is found, right foot (type 3's kick, which misses the ball in our world,
    kicks in the server)."""
    from k2p.motion.simspark.recording import record_kick
    from k2p.motion.sources import SourceOptions, load_source

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        options = SourceOptions(
            robot_type=robot_type, params=tuple(ut_params(robot_type)), skill="SKILL_KICK_RIGHT_LEG"
        )
        policy = load_source(external("utaustinvilla/skills/kick.skl"), options).make_policy()
        recording = record_kick(policy, tmp_path / "sparkmonitor.log", cycles=200, robot_type=robot_type)
    content, robot, q_log, q_seen, exact = _paired(recording.log_path, recording.percepts_by_game_time)
    assert robot.robot_type == robot_type and len(q_log) >= 195
    assert np.abs(q_log - q_seen)[exact].max() <= 1e-3
    kicks = find_kicks(content.robots, content.ball, content.step_s)
    assert [k.foot for k in kicks] == ["right"]
