"""Shared types: validation, immutability, target carry-over, rollout round trip."""

from __future__ import annotations

import math

import numpy as np
import pytest

from k2p.motion import ConfigError, FormatError, Keyframe, KeyframeMotion, KickReport, Rollout, Trajectory, TrialResult
from k2p.motion.joints import joint_names, limits_rad, max_speed_rad_s, mirror_name


def test_joint_tables():
    assert len(joint_names(0)) == 22 and len(joint_names(4)) == 24
    lo, hi = limits_rad(0)
    i = joint_names(0).index("raj2")
    assert math.degrees(lo[i]) == pytest.approx(-95) and math.degrees(hi[i]) == pytest.approx(1)
    s2 = dict(zip(joint_names(2), max_speed_rad_s(2), strict=True))
    assert s2["llj5"] == pytest.approx(8.80667) and s2["rlj6"] == pytest.approx(3.47234)
    assert s2["llj3"] == pytest.approx(6.1395, abs=1e-4)
    assert all(mirror_name(mirror_name(n)) == n for n in joint_names(4))
    with pytest.raises(ConfigError, match="valid: 0, 1, 2, 3, 4"):
        joint_names(5)


def test_keyframe_validation():
    with pytest.raises(ConfigError, match="positive"):
        Keyframe(0.0, {"rlj3": 0.1})
    with pytest.raises(ConfigError, match="finite"):
        Keyframe(0.1, {"rlj3": float("nan")})
    with pytest.raises(ConfigError, match="rlj7"):
        KeyframeMotion((Keyframe(0.1, {"rlj7": 0.1}),), robot_type=0)
    KeyframeMotion((Keyframe(0.1, {"rlj7": 0.1}),), robot_type=4)


def test_keyframe_is_immutable_and_compares_by_value():
    targets = {"rlj3": 0.5}
    f = Keyframe(0.2, targets, source_line=3)
    targets["rlj3"] = 9.0
    assert f.targets_rad["rlj3"] == 0.5
    with pytest.raises(TypeError):
        f.targets_rad["rlj3"] = 1.0  # type: ignore[index]
    assert f == Keyframe(0.2, {"rlj3": 0.5}, source_line=7)


def test_target_table_carries_unset_joints():
    m = KeyframeMotion((Keyframe(0.1, {"rlj3": 0.5}), Keyframe(0.2, {"rlj4": -0.3})))
    start = np.full(22, 0.1)
    table = m.target_table_rad(start)
    i3, i4 = m.joint_names.index("rlj3"), m.joint_names.index("rlj4")
    assert table[0, i3] == 0.5 and table[0, i4] == 0.1
    assert table[1, i3] == 0.5 and table[1, i4] == -0.3
    assert m.duration_s == pytest.approx(0.3)
    assert m.joints_used == ("rlj3", "rlj4")


def test_trajectory_checks_shapes():
    with pytest.raises(ConfigError, match="expected"):
        Trajectory(np.arange(3) * 0.02, np.zeros((3, 21)), joint_names(0), 0)
    with pytest.raises(ConfigError, match="increasing"):
        Trajectory(np.zeros(3), np.zeros((3, 22)), joint_names(0), 0)
    t = Trajectory(np.arange(5) * 0.02, np.outer(np.arange(5), np.ones(22)), joint_names(0), 0)
    assert np.allclose(t.qd_rad_s(), 50.0)
    assert not t.q_rad.flags.writeable


def _rollout(n=4):
    j = 22
    return Rollout(
        time_s=np.arange(n) * 0.02,
        qpos=np.zeros((n, 36)),
        q_rad=np.zeros((n, j)),
        q_target_rad=np.ones((n, j)),
        joint_velocity_cmd_rad_s=np.zeros((n, j)),
        torso_pos_world=np.zeros((n, 3)),
        torso_quat_wxyz=np.tile([1, 0, 0, 0], (n, 1)),
        ball_pos_world=np.zeros((n, 3)),
        ball_vel_world=np.zeros((n, 3)),
        foot_contacts=np.zeros((n, 2), bool),
        robot_type=0,
        joint_names=joint_names(0),
        dt_s=0.02,
        source="test",
        seed=3,
        extra={"trial": 1},
    )


def test_rollout_round_trip(tmp_path):
    r = _rollout()
    r.save(tmp_path / "r.npz")
    back = Rollout.load(tmp_path / "r.npz")
    assert back.seed == 3 and back.extra == {"trial": 1} and back.joint_names == r.joint_names
    assert np.array_equal(back.q_target_rad, r.q_target_rad)
    assert [p.name for p in tmp_path.iterdir()] == ["r.npz"]


def test_rollout_load_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    with pytest.raises(FormatError, match="bad.npz"):
        Rollout.load(bad)


def test_report_statistics():
    res = [TrialResult(d, lat, 0.1, 3.0, d > 1, False) for d, lat in [(4.0, 0.5), (2.0, -0.5), (0.0, 0.0)]]
    rep = KickReport.from_results("x", 0, 1, res)
    assert rep.accuracy == pytest.approx(2 / 3)
    assert rep.distance_mean_m == pytest.approx(2.0)
    assert rep.distance_std_m == pytest.approx(np.std([4, 2, 0]))
    assert rep.distance_counted_mean_m == pytest.approx(3.0)
    assert rep.lateral_mean_m == pytest.approx(0.0) and rep.lateral_abs_mean_m == pytest.approx(1 / 3)
    assert set(["trials", "accuracy", "distance_mean_m", "fall_rate", "seed"]) <= set(rep.to_dict())


def test_motion_pickles_for_process_pools():
    import pickle

    m = KeyframeMotion((Keyframe(0.1, {"rlj3": 0.5}, {"rlj3": 2.0}, source_line=4),), robot_type=4, name="k")
    back = pickle.loads(pickle.dumps(m))
    assert back == m and back.frames[0].source_line == 4 and back.frames[0].scales["rlj3"] == 2.0


def test_atomic_write_gives_ordinary_permissions(tmp_path):
    from k2p.motion.fileio import write_atomic

    write_atomic(tmp_path / "a.txt", "x")
    (tmp_path / "b.txt").write_text("y")  # what open() gives under the present umask
    assert (tmp_path / "a.txt").stat().st_mode & 0o777 == (tmp_path / "b.txt").stat().st_mode & 0o777
    assert (tmp_path / "a.txt").read_text() == "x"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.txt"]  # no temporary left


def test_atomic_write_leaves_the_umask_alone(tmp_path):
    import subprocess
    import sys

    # In a child with umask 027 where os.umask may not be called at all (a library must not flip
    # process-wide state, even briefly: another thread would create files under umask 0).
    code = (
        "import os; os.umask(0o027)\n"
        "def refuse(mask): raise AssertionError('os.umask called')\n"
        "os.umask = refuse\n"
        "from k2p.motion.fileio import write_atomic\n"
        f"write_atomic({str(tmp_path / 'c.txt')!r}, 'z')\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
    assert (tmp_path / "c.txt").stat().st_mode & 0o777 == 0o640


def test_npz_reader_checks_kind_version_and_arrays(tmp_path):
    from k2p.motion.npz_file import read_header, read_npz, write_npz

    path = tmp_path / "x.npz"
    write_npz(path, {"kind": "dataset", "schema_version": 1}, {"a": np.arange(3)})
    assert read_header(path)["kind"] == "dataset"
    header, arrays = read_npz(path, kind="dataset", schema_version=1, arrays=("a",))
    assert np.array_equal(arrays["a"], np.arange(3))
    with pytest.raises(FormatError, match="x.npz: kind is 'dataset'; expected kind 'rollout'"):
        Rollout.load(path)
    with pytest.raises(FormatError, match="schema version 1; expected version 2"):
        read_npz(path, kind="dataset", schema_version=2, arrays=("a",))
    with pytest.raises(FormatError, match=r"missing array\(s\) b"):
        read_npz(path, kind="dataset", schema_version=1, arrays=("a", "b"))
    np.savez(tmp_path / "plain.npz", a=np.arange(2))
    with pytest.raises(FormatError, match="plain.npz: no header array"):
        read_header(tmp_path / "plain.npz")


def test_exception_reason_keeps_the_text_on_one_short_line():
    from k2p.motion.errors import exception_reason

    assert exception_reason(ValueError("bad\n  magic   number")) == "ValueError: bad magic number"
    assert exception_reason(EOFError()) == "EOFError"
    long = exception_reason(RuntimeError("x" * 500))
    assert len(long) == len("RuntimeError: ") + 160 and long.endswith("...")
