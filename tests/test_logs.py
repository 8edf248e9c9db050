"""SimSpark monitor logs: reader, scene, joint recovery, kicks, writer, the command (docs/logs.md)."""

from __future__ import annotations

import bz2
import dataclasses
import gzip
import json
import tracemalloc

import numpy as np
import pytest
from _logs_files import external_log, ut_kick_rollout

from k2p.cli import main
from k2p.motion import FormatError, K2PError
from k2p.motion.joints import joint_names
from k2p.motion.logs import ImportOptions, LogWriteConfig, import_log, write_log
from k2p.motion.logs.bodies import ss_part_order
from k2p.motion.logs.kicks import KickConfig, find_kicks
from k2p.motion.logs.reader import parse_line, read_messages
from k2p.motion.logs.recover import recover_frame
from k2p.motion.logs.writer import log_lines, part_transforms_ss, slt_text
from k2p.motion.robot import mujoco_qpos_address, standing_qpos


def _first_kick_row(rollout) -> int | None:
    """The first rollout row whose ball moves faster than ``KickConfig().min_speed_m_s`` (the
    kick's true cycle; None for a kick that never moves the ball that fast)."""
    rows = np.flatnonzero(np.linalg.norm(rollout.ball_vel_world, axis=1) > KickConfig().min_speed_m_s)
    return int(rows[0]) if len(rows) else None


# ---- S-expressions, lines, streams --------------------------------------------------------------


def test_line_nesting_and_errors():
    msg = parse_line("((time 0.2)) (RDS 0 1) ((nd)(nd (SLT 1 2)))")
    assert (msg.state, msg.kind, msg.nodes) == ({"time": ["0.2"]}, "RDS", [["nd"], ["nd", ["SLT", "1", "2"]]])
    with pytest.raises(FormatError, match=r"^x\.log:3: a list is not closed \(truncated line\?\); expected"):
        parse_line("((time 0.2)) (RDS 0 1) ((nd", "x.log", 3)
    with pytest.raises(FormatError, match="without its"):
        parse_line("((time 0.2)))", "x.log", 3)


def test_roboviz_draw_prefix_and_rsmp():
    msg = parse_line("[1, -2, 3][4]((time 1.5))(RDS 0 1)((nd))")
    assert msg.kind == "RDS" and msg.state["time"] == ["1.5"] and msg.nodes == [["nd"]]
    with pytest.raises(FormatError, match="RSMP"):
        parse_line("((RSMP 1 0)(gt 0 1))", "x.log", 7)


def test_slt_is_column_major():
    m = np.eye(4)
    m[:3, 3] = (1.5, -2.0, 0.25)
    text = slt_text(m)
    assert text == "(SLT 1 0 0 0 0 1 0 0 0 0 1 0 1.5 -2 0.25 1)"  # translation in m12 m13 m14


def test_gzip_and_bzip2_read_as_plain(tmp_path):
    plain = tmp_path / "a.log"
    write_log(ut_kick_rollout(0), plain, LogWriteConfig(step_s=0.1))
    data = plain.read_bytes()
    (tmp_path / "b.log.gz").write_bytes(gzip.compress(data))
    (tmp_path / "c").write_bytes(bz2.compress(data))  # recognised by its content, not its name
    ref = import_log(plain).robots[0].q_rad
    for name in ("b.log.gz", "c"):
        np.testing.assert_array_equal(import_log(tmp_path / name).robots[0].q_rad, ref)


def test_reader_memory_does_not_grow_with_the_log(tmp_path):
    rollout = ut_kick_rollout(0)
    line = next(iter(log_lines(rollout)))  # a full scene, the longest kind of line
    peaks = []
    for n in (50, 400):
        path = tmp_path / f"l{n}.log"
        path.write_text((line + "\n") * n)
        tracemalloc.start()
        count = sum(1 for _ in read_messages(path))
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
        assert count == n
    assert peaks[1] < 1.5 * peaks[0], f"peak memory {peaks} grows with the number of lines"


# ---- joint recovery -----------------------------------------------------------------------------


@pytest.mark.parametrize("robot_type", range(5))
def test_recovery_inverts_the_kinematics(robot_type):
    """Random joint angles -> MuJoCo body poses -> server part frames -> the same angles."""
    rng = np.random.default_rng(robot_type)
    from k2p.motion.joints import limits_rad

    lo, hi = limits_rad(robot_type)
    qpos = standing_qpos(robot_type)
    qpos[3:7] = [0.9, 0.1, -0.2, 0.3]
    qpos[3:7] /= np.linalg.norm(qpos[3:7])
    q = rng.uniform(lo, hi)
    address = mujoco_qpos_address(robot_type)
    qpos[[address[n] for n in joint_names(robot_type)]] = q
    parts = part_transforms_ss(robot_type, qpos[None])[0]
    rec = recover_frame(robot_type, parts)
    np.testing.assert_allclose(rec.q_rad, q, atol=1e-9)
    np.testing.assert_allclose(rec.root_pos_world, qpos[:3], atol=1e-12)
    assert min(np.abs(rec.root_quat_wxyz - qpos[3:7]).max(), np.abs(rec.root_quat_wxyz + qpos[3:7]).max()) < 1e-9
    assert rec.residual_rad.max() < 1e-7 and rec.anchor_gap_m.max() < 1e-9


# ---- ground truth: our rollouts written as the server logs them ------------------------------------


@pytest.mark.parametrize("robot_type", range(5))
def test_round_trip_per_type(robot_type, tmp_path):
    rollout = ut_kick_rollout(robot_type)
    exact_log, server_log = tmp_path / "exact.log", tmp_path / "server.log"
    write_log(rollout, exact_log, LogWriteConfig(threshold=0.0))
    write_log(rollout, server_log, LogWriteConfig())  # the server's 0.005 delta threshold
    exact = import_log(exact_log)
    (robot,) = exact.robots
    assert (robot.side, robot.unum, robot.team, robot.robot_type) == ("left", 9, "k2p", robot_type)
    assert exact.step_s == 0.02 and exact.step_source == "game time" and robot.frames == rollout.steps
    assert np.abs(robot.q_rad - rollout.q_rad).max() <= 1e-3  # 6 printed digits: about 1e-6 in fact
    assert np.abs(robot.root_pos_world - rollout.torso_pos_world).max() <= 1e-5
    (lagged,) = import_log(server_log).robots
    err = np.abs(lagged.q_rad - rollout.q_rad)
    assert err[lagged.exact].max() <= 1e-3  # where both parts of a joint were resent
    assert err.mean() <= 1e-3  # elsewhere a part lags by up to the threshold: bounded, rare
    assert err.max() <= 0.02
    if robot_type == 1:  # UT's type-1 kick falls in our world and nudges the ball at ~1 m/s: no clean kick
        return
    true_row = _first_kick_row(rollout)  # UT's type-3 kick misses the ball in our world (docs/fidelity.md)
    assert (true_row is None) == (robot_type == 3)
    for content in (exact, import_log(server_log)):
        kicks = find_kicks(content.robots, content.ball, content.step_s)
        assert len(kicks) == (true_row is not None)
        for kick in kicks:
            assert kick.foot == "right" and abs(kick.frame - true_row) <= 1


def test_the_threshold_hides_joint_changes_from_every_reader():
    """The floor of the format (docs/logs.md): in a frame where the head was not resent, the head
    pitch can differ by 2e-3 rad and the log stays the same, so no reader gets both within 1e-3."""
    rollout = ut_kick_rollout(0)
    head = ss_part_order(0).index("head")
    adr = mujoco_qpos_address(0)["hj2"]
    qpos = np.asarray(rollout.qpos)[:, : 7 + len(rollout.joint_names)]
    parts = part_transforms_ss(0, qpos)[:, head]
    sent, quiet = parts[0], []
    for k in range(1, len(parts)):  # the writer's rule: resent once an entry moved more than 0.005
        if np.abs(parts[k] - sent).max() > 0.005:
            sent = parts[k]
        else:
            quiet.append((np.abs(parts[k] - sent).max(), k))
    k = min(quiet)[1]  # the quietest frame of the head: the most room inside the threshold
    changed = np.array(rollout.qpos, copy=True)
    changed[k, adr] += 2e-3
    assert np.abs(part_transforms_ss(0, changed[k : k + 1, : qpos.shape[1]])[0, head] - parts[k]).max() < 0.005
    other = dataclasses.replace(rollout, qpos=changed)
    assert list(log_lines(other)) == list(log_lines(rollout))


def test_right_side_robot_and_coarse_step(tmp_path):
    rollout = ut_kick_rollout(0)
    path = tmp_path / "right.log"
    write_log(rollout, path, LogWriteConfig(side="right", unum=3, team="Opp", step_s=0.04, threshold=0.0))
    content = import_log(path, ImportOptions(side="right"))
    (robot,) = content.robots
    assert (robot.side, robot.unum, robot.team) == ("right", 3, "Opp")
    assert content.step_s == 0.04
    np.testing.assert_allclose(robot.q_rad, rollout.q_rad[::2], atol=1e-5)
    np.testing.assert_allclose(robot.root_pos_world[:, :2], -rollout.torso_pos_world[::2, :2], atol=1e-5)
    assert any("coarser than the 20 ms cycle" in w and "resampled to 50 Hz" in w for w in content.warnings)
    (kick,) = find_kicks(content.robots, content.ball, content.step_s)
    assert abs(kick.time_s - 0.02 * _first_kick_row(rollout)) <= 0.04 + 1e-9
    assert import_log(path, ImportOptions(side="left")).robots == ()


# ---- the shared real log ----------------------------------------------------------------------------


def test_the_shared_server_log():
    content = import_log(external_log())
    assert (content.lines, content.full_frames) == (326, 24)
    assert content.step_s == 0.2 and content.step_source == "full-scene period"  # game time stands at 0
    (robot,) = content.robots
    assert (robot.side, robot.team, robot.unum, robot.robot_type) == ("left", "DAInamite", 1, 0)
    assert robot.frames == 46 + 13 + 11 + 48  # lines 120-165, 231-243, 254-264, 271-318 (SOURCES.md)
    assert robot.residual_max_rad < 1e-3  # every relative rotation is one about the hinge axis
    moved = np.ptp(robot.q_rad, axis=0) > np.radians(5)
    assert {n for n, m in zip(robot.joint_names, moved, strict=True) if m} <= {
        "hj1",
        "hj2",
        "laj1",
        "laj2",
        "laj3",
        "laj4",
    }
    assert moved.any()
    warnings = " ".join(content.warnings)
    assert "first: line 2" in warnings and "SPL" in warnings and "resampled" in warnings
    assert find_kicks(content.robots, content.ball, content.step_s) == []


# ---- bad input --------------------------------------------------------------------------------------


def test_bad_lines_are_named(tmp_path):
    lines = list(log_lines(ut_kick_rollout(0), LogWriteConfig(step_s=0.1)))
    path = tmp_path / "bad.log"
    bad = (
        [lines[0].replace("(nd SMN (setVisible 1) (load StdCapsule", "(nd Foo (setVisible 1) (load StdCapsule")]
        + lines[1:3]
        + [lines[3][: len(lines[3]) // 2], "garbage here"]
        + lines[4:]
    )
    path.write_text("\n".join(bad) + "\n")
    content = import_log(path)
    text = "\n".join(content.warnings)
    assert "line 4: skipped: a list is not closed" in text
    assert "line 5: skipped" in text
    assert "line 1: unknown node kind 'Foo'" in text
    assert content.frames == len(bad) and content.robots[0].frames == len(bad) - 2
    (garbage := tmp_path / "g.log").write_text("hello world\n" + "\n".join(lines))
    with pytest.raises(FormatError, match=r"g\.log:1: .*expected a SimSpark monitor message"):
        import_log(garbage)


# ---- the command --------------------------------------------------------------------------------------


def test_command_list_json_and_files(tmp_path, capsys):
    log = tmp_path / "kick.log"
    write_log(ut_kick_rollout(0), log)
    assert main(["log-import", str(log), "--list"]) == 0
    out = capsys.readouterr().out
    assert out.split()[:4] == ["left", "k2p", "#9", "type"] and "150 frames" in out
    assert main(["log-import", str(log), "--list", "--json", "--team", "k2p", "--unum", "9"]) == 0
    (row,) = json.loads(capsys.readouterr().out)
    assert (row["side"], row["team"], row["unum"], row["robot_type"], row["frames"]) == ("left", "k2p", 9, 0, 150)
    assert main(["log-import", str(log), "--list", "--json", "--unum", "4"]) == 0
    assert json.loads(capsys.readouterr().out) == []
    out_dir = tmp_path / "out"
    assert main(["log-import", str(log), "--kicks-only", "-o", str(out_dir), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    (kick,) = summary["kicks"]
    assert sorted(p.name for p in out_dir.iterdir()) == ["left_9_kick0.kf.toml", "left_9_kick0.npz", "log.json"]
    from k2p.motion.dataset import load_dataset
    from k2p.motion.formats import load_motion

    ds = load_dataset(out_dir / "left_9_kick0.npz")
    motion = load_motion(out_dir / "left_9_kick0.kf.toml")
    assert ds.robot_type == 0 and ds.dt_s == 0.02 and motion.execution.value == "reach"
    assert abs(ds.motion_duration_s - kick["duration_s"]) < 1e-9


def test_command_errors_are_one_line(tmp_path, capsys):
    assert main(["log-import", str(tmp_path / "none.log"), "--list"]) == 2
    assert "no such file" in capsys.readouterr().err
    (tmp_path / "x.log").write_text("((time 0))(RSG 0 1)((nd TRF (SLT 1 2 3)))\n")
    assert main(["log-import", str(tmp_path / "x.log"), "--list"]) == 0  # a bad SLT: warned, no robots
    err = capsys.readouterr().err
    assert "line 1: SLT needs 16 numbers" in err
    assert main(["log-import", str(tmp_path / "x.log")]) == 2
    assert "-o DIR" in capsys.readouterr().err


def test_export_rollout_as_simspark_log(tmp_path, capsys):
    rollout = ut_kick_rollout(0)
    rollout.save(tmp_path / "r.npz")
    assert (
        main(
            [
                "export",
                str(tmp_path / "r.npz"),
                "--to",
                "simspark-log",
                "-o",
                str(tmp_path / "r.log.gz"),
                "--log-step",
                "0.04",
                "--json",
            ]
        )
        == 0
    )
    info = json.loads(capsys.readouterr().out)
    assert info["lines"] == 75 and info["full_messages"] == 1  # 2.96 s: no second full scene (after > 3 s)
    content = import_log(tmp_path / "r.log.gz")
    assert content.step_s == 0.04 and content.robots[0].frames == 75


def test_full_scenes_every_period_and_the_scene_shape_check(tmp_path):
    lines = list(log_lines(ut_kick_rollout(0), LogWriteConfig(step_s=0.04, full_every_s=1.0)))
    fulls = [i for i, line in enumerate(lines) if "(RSG 0 1)" in line]
    assert fulls == [0, 26, 52]  # 0 s, 1.04 s, 2.08 s: the first step more than 1 s after the last
    shorter = lines[5].replace("(nd(nd))", "", 1)  # a delta with one node fewer (a robot left, say)
    path = tmp_path / "shape.log"
    path.write_text("\n".join(lines[:5] + [shorter] + lines[6:]) + "\n")
    content = import_log(path)
    assert any("line 6: the delta does not fit the scene" in w for w in content.warnings)
    assert content.robots[0].frames == len(lines) - (26 - 5)  # lines 6-26 wait for the full scene on line 27


def test_two_robots_of_two_teams(tmp_path):
    ours, theirs = ut_kick_rollout(0), ut_kick_rollout(4)
    path = tmp_path / "two.log"
    write_log(
        ours, path, LogWriteConfig(team="Home"), others=[(theirs, LogWriteConfig(side="right", unum=3, team="Away"))]
    )
    content = import_log(path)
    assert content.teams == {"left": "Home", "right": "Away"}
    left, right = content.robots
    assert (left.side, left.unum, left.team, left.robot_type) == ("left", 9, "Home", 0)
    assert (right.side, right.unum, right.team, right.robot_type, len(right.joint_names)) == ("right", 3, "Away", 4, 24)
    assert np.abs(left.q_rad - ours.q_rad).mean() <= 1e-3 and np.abs(right.q_rad - theirs.q_rad).mean() <= 1e-3
    (kick,) = find_kicks(content.robots, content.ball, content.step_s)
    assert (kick.side, kick.unum, kick.foot) == ("left", 9, "right")
    assert [r.unum for r in import_log(path, ImportOptions(team="Away")).robots] == [3]


def test_viewer_replays_a_log(tmp_path):
    from k2p.motion.viewer.sources import log_sources

    path = tmp_path / "kick.log"
    write_log(ut_kick_rollout(0), path, LogWriteConfig(side="right"))
    (source,) = log_sources(path, team="right")
    r = source.rollout
    assert r.steps == ut_kick_rollout(0).steps and source.evaluate is None
    np.testing.assert_allclose(r.torso_pos_world[0, :2], 0.0, atol=1e-9)  # moved to the origin, facing +x
    np.testing.assert_allclose(r.q_rad, ut_kick_rollout(0).q_rad, atol=0.02)
    with pytest.raises(K2PError, match="no robot"):
        log_sources(path, team="left")


def test_a_list_where_a_number_belongs(tmp_path):
    """Found by the slow fuzz: ``(time (nd))`` is a warning, not a TypeError."""
    lines = list(log_lines(ut_kick_rollout(0), LogWriteConfig(step_s=0.5)))
    path = tmp_path / "t.log"
    path.write_text("\n".join([lines[0], lines[1].replace("((time 0.5))", "((time (nd))(team_left (x)))")]) + "\n")
    content = import_log(path)
    assert "line 2: game time (a list) is not a number" in content.warnings and content.teams == {"left": "k2p"}
