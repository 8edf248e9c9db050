"""``k2p dataset`` and ``k2p info`` on a dataset, end to end on real team files."""

from __future__ import annotations

import json

import numpy as np
from _shared import EXTERNAL

from k2p.cli import main
from k2p.motion.dataset import file_sha256, load_dataset
from k2p.motion.formats import load_motion

FCP_KICK = EXTERNAL / "fcportugal" / "slot" / "r0" / "Kick_Motion.xml"
UT = EXTERNAL / "utaustinvilla"


def test_dataset_from_an_fcp_kick_retargeted_to_type_4(tmp_path, capsys):
    out, kf = tmp_path / "kick4.npz", tmp_path / "kick4.kf.toml"
    code = main(["dataset", str(FCP_KICK), "-o", str(out), "--retarget-to", "4", "--keyframes-out", str(kf), "--json"])
    assert code == 0
    printed = json.loads(capsys.readouterr().out)
    ds = load_dataset(out, check_source=True)
    assert ds.robot_type == 4 and ds.q_rad.shape[1] == 24
    assert ds.source_sha256 == file_sha256(FCP_KICK)
    assert ds.interpolation == "executed:reach+retarget"
    report = ds.extra["retarget"]
    assert report["source"] == "nao0" and report["target"] == "nao4"
    assert report["limit_violations"] == 0 and report["speed_violations"] == 0
    assert printed["samples"] == ds.samples
    # the keyframe file replays the retargeted samples: one reach frame per 20 ms sample
    motion = load_motion(kf)
    assert motion.robot_type == 4 and motion.execution.value == "reach"
    n_motion = int(round(ds.motion_duration_s / 0.02))
    assert len(motion.frames) in (n_motion, n_motion + 1)  # + an optional lead-in from the stand pose
    last = np.array([motion.frames[-1].targets_rad[n] for n in motion.joint_names])
    end = int(np.argmax(ds.end_flag))
    np.testing.assert_allclose(last, ds.q_rad[end], atol=1e-9)

    assert main(["info", str(out), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["kind"] == "dataset" and info["robot_type"] == 4 and info["fk_frame"] == "torso"


def test_dataset_from_a_ut_skill_with_parameters(tmp_path, capsys):
    out = tmp_path / "ut.npz"
    code = main(
        [
            "dataset",
            str(UT / "skills" / "kick.skl"),
            "-o",
            str(out),
            "--interp",
            "pchip",
            "--dt",
            "0.04",
            "--params",
            str(UT / "paramfiles" / "defaultParams.txt"),
            str(UT / "paramfiles" / "defaultParams_t0.txt"),
        ]
    )
    assert code == 0
    text = capsys.readouterr().out
    assert "interpolation: pchip" in text and "every 40 ms" in text
    ds = load_dataset(out)
    assert ds.dt_s == 0.04 and np.allclose(np.diff(ds.time_s), 0.04)
    assert ds.extra["format_warnings"]  # the kick's out-of-range targets were clipped and said so


def test_bad_input_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.kf.toml"
    bad.write_text("format_version = 1\nrobot_type = 9\n")
    assert main(["dataset", str(bad), "-o", str(tmp_path / "x.npz")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("k2p dataset: error:") and str(bad) in err and "\n" not in err
    assert not (tmp_path / "x.npz").exists()
    (tmp_path / "junk.npz").write_bytes(b"PK-not-really")
    assert main(["info", str(tmp_path / "junk.npz")]) == 2
