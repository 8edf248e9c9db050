"""Datasets: contents, FK features, the file round trip, atomic writes and the loader's checks."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from k2p.motion.dataset import (
    ARRAYS,
    Dataset,
    build_dataset,
    describe_dataset,
    file_sha256,
    load_dataset,
    save_dataset,
)
from k2p.motion.errors import ConfigError, FormatError
from k2p.motion.formats import save_motion
from k2p.motion.interpolate import interpolate
from k2p.motion.keyframe import Execution, Keyframe, KeyframeMotion
from k2p.motion.robot import body_positions_pin, com_pin, pinocchio_model

D = math.radians
MOTION = KeyframeMotion(
    (Keyframe(0.2, {"rlj3": D(30), "rlj4": D(-60), "rlj5": D(30)}), Keyframe(0.3, {"rlj3": D(50)})),
    robot_type=0,
    execution=Execution.REACH,
    name="test",
)


@pytest.fixture(scope="module")
def source_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("src") / "kick.kf.toml"
    save_motion(MOTION, path)
    return path


@pytest.fixture(scope="module")
def dataset(source_file) -> Dataset:
    return build_dataset(interpolate(MOTION, method="executed"), hold_s=0.1, source_path=source_file)


def test_contents(dataset, source_file):
    n = dataset.samples
    assert dataset.q_rad.shape == (n, 22) and dataset.lfoot_pos_torso_m.shape == (n, 3)
    assert dataset.source_sha256 == file_sha256(source_file)
    assert dataset.interpolation == "executed:reach" and dataset.robot_type == 0
    # the hold: 5 samples of 20 ms after the motion's last sample, flag 1 from that sample on
    end = int(np.argmax(dataset.end_flag))
    assert n - 1 - end == 5
    assert dataset.time_s[end] == pytest.approx(dataset.motion_duration_s)
    np.testing.assert_allclose(dataset.q_rad[end:], np.repeat(dataset.q_rad[end : end + 1], 6, axis=0))
    assert np.all(dataset.qd_rad_s[end:] == 0)
    assert dataset.phase[0] == 0 and np.all(dataset.phase[end:] == 1) and np.all(np.diff(dataset.phase) >= 0)
    # velocities: central differences of the angles inside the motion
    i = 4
    np.testing.assert_allclose(dataset.qd_rad_s[i], (dataset.q_rad[i + 1] - dataset.q_rad[i - 1]) / 0.04)


def test_fk_features_are_pinocchio_in_the_torso_frame(dataset):
    model = pinocchio_model(0)
    from k2p.motion.retarget import nao_adapter

    robot = nao_adapter(0)
    for i in (0, 10, dataset.samples - 1):
        q = robot.configuration(dataset.q_rad[i])  # torso at the origin
        np.testing.assert_allclose(dataset.com_pos_torso_m[i], com_pin(model, q), atol=1e-12)
        foot = body_positions_pin(model, q)["rfoot"]
        # the sole centre is 1 cm below the foot box centre, in the foot's own axes
        assert np.linalg.norm(dataset.rfoot_pos_torso_m[i] - foot) == pytest.approx(0.01, abs=1e-9)
    assert dataset.lfoot_pos_torso_m[0, 1] > 0 > dataset.rfoot_pos_torso_m[0, 1]
    # the right leg lifts: its sole rises towards the torso, the left one stays
    assert dataset.rfoot_pos_torso_m[:, 2].max() - dataset.rfoot_pos_torso_m[0, 2] > 0.03
    assert np.ptp(dataset.lfoot_pos_torso_m[:, 2]) < 1e-12


def test_round_trip(dataset, tmp_path):
    path = tmp_path / "d.npz"
    save_dataset(dataset, path)
    back = load_dataset(path, check_source=True)
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(back, name), getattr(dataset, name))
    assert back.joint_names == dataset.joint_names and back.source == dataset.source
    assert back.dt_s == dataset.dt_s and back.motion_duration_s == dataset.motion_duration_s
    assert describe_dataset(back)["hold_samples"] == 5
    assert list(tmp_path.iterdir()) == [path]  # no temporary files left


def test_schema_2_names_carry_units_and_schema_1_files_still_load(dataset, tmp_path):
    import hashlib

    path = tmp_path / "d2.npz"
    save_dataset(dataset, path)
    with np.load(path) as data:
        header = json.loads(str(data["header"]))
        assert header["schema_version"] == 2
        assert {"lfoot_pos_torso_m", "rfoot_pos_torso_m", "com_pos_torso_m"} <= set(data.files)
        assert not {"lfoot_pos", "rfoot_pos", "com_pos"} & set(data.files)
    # A schema-1 file as the schema-1 writer made it: the FK arrays without frame and unit in
    # their names, the arrays' sha256 over those names (computed here independently).
    old_names = {"lfoot_pos_torso_m": "lfoot_pos", "rfoot_pos_torso_m": "rfoot_pos", "com_pos_torso_m": "com_pos"}
    arrays = {old_names.get(n, n): np.asarray(getattr(dataset, n)) for n in ARRAYS}
    h = hashlib.sha256()
    for name, arr in arrays.items():
        arr = np.ascontiguousarray(arr, dtype="<f8")
        h.update(name.encode() + str(arr.shape).encode() + arr.tobytes())
    header.update(
        schema_version=1,
        arrays_sha256=h.hexdigest(),
        units={old_names.get(k, k): u for k, u in header["units"].items()},
    )
    old = tmp_path / "d1.npz"
    np.savez_compressed(old, header=np.array(json.dumps(header)), **arrays)
    back = load_dataset(old)
    for name in ARRAYS:
        np.testing.assert_array_equal(getattr(back, name), getattr(dataset, name))
    # The schema-1 hash still guards a schema-1 file; a schema-1 file with schema-2 names is refused.
    arrays["com_pos"] = arrays["com_pos"] + 1e-3
    np.savez_compressed(tmp_path / "edited.npz", header=np.array(json.dumps(header)), **arrays)
    with pytest.raises(FormatError, match="arrays_sha256"):
        load_dataset(tmp_path / "edited.npz")
    _rewrite(path, tmp_path / "mixed.npz", header={"schema_version": 1})
    with pytest.raises(FormatError, match=r"missing array\(s\) lfoot_pos, rfoot_pos, com_pos"):
        load_dataset(tmp_path / "mixed.npz")


def test_atomic_write_keeps_the_old_file(dataset, tmp_path, monkeypatch):
    path = tmp_path / "d.npz"
    save_dataset(dataset, path)
    before = path.read_bytes()

    def broken(*args, **kwargs):
        raise OSError("disk full")

    monkeypatch.setattr(np, "savez_compressed", broken)
    with pytest.raises(OSError):
        save_dataset(dataset, path)
    assert path.read_bytes() == before and list(tmp_path.iterdir()) == [path]


def _rewrite(src: Path, dst: Path, *, header=None, drop=None, replace=None):
    with np.load(src) as data:
        arrays = {k: data[k] for k in data.files}
    h = json.loads(str(arrays["header"]))
    if header:
        h.update(header)
    arrays["header"] = np.array(json.dumps(h))
    if drop:
        del arrays[drop]
    if replace:
        arrays.update(replace)
    np.savez(dst, **arrays)
    return dst


def test_loader_says_what_is_wrong(dataset, source_file, tmp_path):
    good = tmp_path / "good.npz"
    save_dataset(dataset, good)
    q = dataset.q_rad.copy()
    q[3, 2] += 0.1
    cases = {
        "kind": ({"header": {"kind": "rollout"}}, "kind 'dataset'"),
        "version": ({"header": {"schema_version": 99}}, "schema version 99; expected version 2 or 1"),
        "missing": ({"drop": "com_pos_torso_m"}, "missing array"),
        "shape": ({"replace": {"q_rad": dataset.q_rad[:, :20]}}, "q_rad has shape"),
        "joints": ({"header": {"joint_names": list(reversed(dataset.joint_names))}}, "joint order"),
        "hash": ({"replace": {"q_rad": q}}, "arrays_sha256"),
        "type": ({"header": {"robot_type": 7}}, "robot type 7"),
        "flag": ({"replace": {"end_flag": 1.0 - dataset.end_flag}}, "end_flag"),
    }
    for name, (change, message) in cases.items():
        bad = _rewrite(good, tmp_path / f"{name}.npz", **change)
        with pytest.raises(FormatError, match=message) as err:
            load_dataset(bad)
        assert str(bad) in str(err.value) and "\n" not in str(err.value)
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(FormatError, match="not a k2p dataset"):
        load_dataset(tmp_path / "junk.npz")
    with pytest.raises(FormatError, match="no such file"):
        load_dataset(tmp_path / "absent.npz")


def test_changed_source_is_caught_when_asked(tmp_path):
    src = tmp_path / "kick.kf.toml"
    save_motion(MOTION, src)
    ds = build_dataset(interpolate(MOTION, method="linear"), source_path=src)
    save_dataset(ds, tmp_path / "d.npz")
    src.write_text(src.read_text() + "\n# edited\n")
    load_dataset(tmp_path / "d.npz")  # provenance only, by default
    with pytest.raises(FormatError, match="changed since"):
        load_dataset(tmp_path / "d.npz", check_source=True)


def test_build_rejects_what_it_cannot_save():
    traj = interpolate(MOTION, method="linear")
    with pytest.raises(ConfigError, match="hold"):
        build_dataset(traj, hold_s=-1)
    from k2p.motion.trajectory import Trajectory

    uneven = Trajectory(
        time_s=np.array([0.0, 0.02, 0.05]), q_rad=traj.q_rad[:3], joint_names=traj.joint_names, robot_type=0
    )
    with pytest.raises(ConfigError, match="dt_s"):
        build_dataset(uneven)
