"""One contract over every registered format and every shared file: it reads, converts to native
and back exactly, executes identically (kinematic player) after conversion, mirrors twice to
itself, and ``k2p info``/``k2p convert`` handle it."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from _formats_files import READABLE, external, load_kwargs, ut_params

from k2p.cli import main
from k2p.motion.formats import FORMATS, FormatWarning, load_motion, mirror_motion, save_motion
from k2p.motion.formats.registry import writable_formats
from k2p.motion.player import execute_kinematic
from k2p.motion.world.stand import standing_pose_rad


def _load(rel: str, kw: dict):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FormatWarning)
        return load_motion(external(rel), **load_kwargs(kw))


def test_every_format_has_a_shared_file_or_is_aiut():
    names = set()
    from k2p.motion.formats import detect_format

    for rel, _ in READABLE:
        p = external(rel)
        names.add(detect_format(p, p.read_bytes()).name)
    # AIUT's sample has no licence and is not shared; test_formats_team builds one from §5.
    assert names | {"k2p", "aiut"} == set(FORMATS)
    assert set(writable_formats()) == {"k2p", "ut", "fcp"}


@pytest.mark.parametrize("rel, kw", READABLE, ids=[r for r, _ in READABLE])
def test_native_conversion_is_exact_and_executes_identically(tmp_path, rel, kw):
    m = _load(rel, kw)
    out = tmp_path / "m.kf.toml"
    save_motion(m, out)
    native = load_motion(out)
    assert native == m
    start = standing_pose_rad(m.robot_type)
    a = execute_kinematic(m, start, hold_s=0.1)
    b = execute_kinematic(native, start, hold_s=0.1)
    assert a.q_rad.shape == b.q_rad.shape
    assert np.max(np.abs(a.q_rad - b.q_rad)) <= 1e-6
    assert mirror_motion(mirror_motion(m)) == m


@pytest.mark.parametrize(
    "rel, kw, fmt",
    [(r, k, "ut") for r, k in READABLE if r.endswith(".skl")]
    + [(r, k, "fcp") for r, k in READABLE if r.endswith((".xml", ".mfb")) or "dreamwing" in r],
    ids=lambda x: x if isinstance(x, str) else "",
)
def test_writable_formats_round_trip_through_native(tmp_path, rel, kw, fmt):
    m = _load(rel, kw)
    save_motion(m, tmp_path / "m.kf.toml")
    native = load_motion(tmp_path / "m.kf.toml")
    out = tmp_path / f"r{m.robot_type}" / f"{external(rel).name.split('.')[0]}.{'skl' if fmt == 'ut' else 'xml'}"
    save_motion(native, out, fmt=fmt)
    back = load_motion(out, robot_type=m.robot_type)
    assert back == m
    start = standing_pose_rad(m.robot_type)
    assert np.max(np.abs(execute_kinematic(back, start).q_rad - execute_kinematic(m, start).q_rad)) <= 1e-6


def test_kinematic_execution_differs_when_a_target_changes(tmp_path):
    # the trajectory comparison above can fail: one target changed by 1e-3 rad shows up
    from k2p.motion import Keyframe, KeyframeMotion

    m = _load("fcportugal/slot/r0/Kick_Motion.xml", {})
    f0 = m.frames[0]
    changed = KeyframeMotion(
        (Keyframe(f0.duration_s, {**f0.targets_rad, "llj3": f0.targets_rad["llj3"] + 1e-3}), *m.frames[1:]),
        m.robot_type,
        m.execution,
        m.name,
    )
    start = standing_pose_rad(0)
    diff = np.max(np.abs(execute_kinematic(m, start).q_rad - execute_kinematic(changed, start).q_rad))
    assert diff > 1e-4


def test_cli_info_json_on_every_shared_file(capsys):
    for rel, kw in READABLE:
        argv = ["info", str(external(rel)), "--json"]
        if kw.get("params"):
            argv += ["--params", *map(str, ut_params(0))]
        assert main(argv) == 0, rel
        info = json.loads(capsys.readouterr().out)
        m = _load(rel, kw)
        assert info["frames"] == len(m.frames) and info["robot_type"] == m.robot_type
        assert info["duration_s"] == pytest.approx(m.duration_s)
        assert info["joints"] == list(m.joints_used)


def test_cli_info_reports_speed_and_range_violations(capsys):
    argv = ["info", str(external("utaustinvilla/skills/kick.skl")), "--json", "--params", *map(str, ut_params(0))]
    assert main(argv) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["skills"] == ["SKILL_KICK_LEFT_LEG", "SKILL_KICK_RIGHT_LEG"]
    # state 16: llj3 100 -> 30 deg in 0.1 s = 12.2 rad/s > 6.1395 rad/s
    fast = {(v["frame"], v["joint"]) for v in info["beyond_speed_limit"]}
    assert (16, "llj3") in fast
    v = next(v for v in info["beyond_speed_limit"] if (v["frame"], v["joint"]) == (16, "llj3"))
    assert v["needed_rad_s"] == pytest.approx(np.radians(70.0) / 0.1, rel=1e-4)
    clipped = {(c["line"], c["joint"]) for c in info["beyond_joint_range"]}
    assert (89, "llj4") in clipped and (96, "llj3") in clipped
    assert info["joint_range_used_deg"]["llj3"][1] == 100.0
    assert main(["info", str(external("utaustinvilla/skills/kick.skl"))]) == 2  # missing params: one line
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "kick.skl:64: missing parameter kick_p13" in err


def test_cli_convert_mirror_and_formats(tmp_path, capsys):
    right = external("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Right.txt")
    out = tmp_path / "left.kf.toml"
    assert main(["convert", str(right), "-o", str(out), "--mirror"]) == 0
    left = _load("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Left.txt", {})
    assert load_motion(out).frames == left.frames
    skl = tmp_path / "kick_r.skl"
    argv = [
        "convert",
        str(external("utaustinvilla/skills/kick.skl")),
        "-o",
        str(skl),
        "--skill",
        "KICK_RIGHT_LEG",
        "--robot-type",
        "4",
        "--params",
        *map(str, ut_params(4)),
    ]
    assert main(argv) == 0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FormatWarning)
        assert load_motion(skl, robot_type=4) == load_motion(
            external("utaustinvilla/skills/kick.skl"), params=ut_params(4), skill="KICK_RIGHT_LEG", robot_type=4
        )
    xml = tmp_path / "r0" / "Kick_Motion.xml"
    assert main(["convert", str(external("fcportugal/slot/r0/Kick_Motion.xml")), "-o", str(xml)]) == 0
    assert load_motion(xml) == _load("fcportugal/slot/r0/Kick_Motion.xml", {})
    capsys.readouterr()


def test_cli_convert_bad_input_leaves_no_output(tmp_path, capsys):
    bad = tmp_path / "bad.skl"
    bad.write_text("STARTSKILL X\nSTARTSTATE\nsettar EFF_LL1 ( 1 end\nENDSTATE\nENDSKILL\n")
    out = tmp_path / "out.kf.toml"
    assert main(["convert", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "bad.skl:3:" in err and err.count("\n") == 1
    assert not out.exists() and list(tmp_path.iterdir()) == [bad]
    assert main(["convert", str(bad), "-o", str(tmp_path / "x.npz")]) == 2  # unknown output format
    assert "use --to" in capsys.readouterr().err


def test_cli_convert_strict(tmp_path, capsys):
    out = tmp_path / "o.kf.toml"
    argv = ["convert", str(external("fcportugal/slot/r0/Get_Up_Front.xml")), "-o", str(out), "--strict"]
    assert main(argv) == 2
    assert "Get_Up_Front.xml:25: joint laj4" in capsys.readouterr().err and not out.exists()
    assert main(argv[:-1]) == 0
    assert "warning" in capsys.readouterr().err and out.exists()
