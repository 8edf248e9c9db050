"""UT Austin Villa .skl: parameters, expressions, macros, REFLECTSKILL, durations, writer."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import pytest
from _formats_files import external, ut_params

from k2p.motion import FormatError
from k2p.motion.formats import ClipWarning, FormatWarning, load_motion, mirror_motion, save_motion
from k2p.motion.formats.ut_params import parse_params
from k2p.motion.world.stand import standing_pose_rad

R = math.radians


def _skill(tmp_path: Path, body: str, params: str | None = None, **kw):
    path = tmp_path / "s.skl"
    path.write_text(f"STARTSKILL SKILL_T\n{body}\nENDSKILL\n", encoding="utf-8")
    files = []
    if params is not None:
        p = tmp_path / "p.txt"
        p.write_text(params, encoding="utf-8")
        files = [p]
    return load_motion(path, params=files, **kw)


def _kick(robot_type=0, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ClipWarning)
        return load_motion(external("utaustinvilla/skills/kick.skl"), params=ut_params(robot_type), **kw)


def test_param_files_follow_ut_loadparams():
    text = "# comment\na\t1\nspace separated 2\n/*\nb\t3\n*/\nc\t-4.5\t\nd\t( 1 + 2 )\n// x\t7\n"
    # '// x<TAB>7' has a tab, so UT keeps it as key '// x' (only tab-less lines are ignored)
    assert parse_params(text) == {"a": "1", "c": "-4.5\t", "d": "( 1 + 2 )", "// x": "7"}


def test_kick_values_hand_computed_from_default_params():
    m = _kick(0)
    assert m.name == "SKILL_KICK_LEFT_LEG" and m.execution.value == "pcontrol" and len(m.frames) == 17
    # state 14 (frame 13): settar LL3 (50 + kick_p1), LL4 (-95 + kick_p2) clipped, LL5 clipped
    f = m.frames[13]
    assert f.targets_rad == {"llj3": R(50 + -19.557993714343954), "llj4": R(-130.0), "llj5": R(-45.0)}
    # state 15 (frame 14): setscale 3 + kick_scale*, targets 90 + kick_p4 (clipped), 0 + kick_p5 (clipped)
    assert m.frames[14].scales == {
        "llj3": 3 + 5.295086273579072,
        "llj4": 3 + 1.9096575829831766,
        "llj5": 3 + 0.7896144070184505,
    }
    assert m.frames[14].targets_rad == {"llj3": R(100.0), "llj4": R(1.0), "llj5": R(-15 + 76.4847755838874)}
    # inctar chain: state 3 RL3 18+10, RL4 -30-10; state 4 RL4 -40+10, RL5 18-10, settar RL1 -5
    assert m.frames[3].targets_rad == {"rlj3": R(28.0), "rlj4": R(-40.0)}
    assert m.frames[4].targets_rad == {"rlj4": R(-30.0), "rlj5": R(8.0), "rlj1": R(-5.0)}
    # reset LEG_LEFT LEG_RIGHT (no toes on type 0)
    assert m.frames[16].targets_rad == {
        "llj1": 0.0,
        "llj2": R(6.0),
        "llj3": R(18.0),
        "llj4": R(-30.0),
        "llj5": R(18.0),
        "llj6": R(-6.0),
        "rlj1": 0.0,
        "rlj2": R(-6.0),
        "rlj3": R(18.0),
        "rlj4": R(-30.0),
        "rlj5": R(18.0),
        "rlj6": R(6.0),
    }
    # waits 0.3 0.1 0.1 0.1 0.1 0.06 0.06 0.06 0.06 0.4 0.2 0.2 0.2 0.5 0.5 0.1 0.8
    waits = [0.3, 0.1, 0.1, 0.1, 0.1, 0.06, 0.06, 0.06, 0.06, 0.4, 0.2, 0.2, 0.2, 0.5, 0.5, 0.1, 0.8]
    assert [round(f.duration_s * 50) for f in m.frames] == [round(w * 50) for w in waits]
    assert [f.source_line for f in m.frames][:3] == [7, 14, 20]


def test_type_file_overrides_default_params():
    assert _kick(4).frames[13].targets_rad["llj3"] == R(50 + -32.094281611172875)


def test_reflectskill_is_the_mirror_with_the_head_kept():
    for robot_type in (0, 4):
        left, right = _kick(robot_type), _kick(robot_type, skill="KICK_RIGHT_LEG")
        assert right.name == "SKILL_KICK_RIGHT_LEG"
        assert right.frames == mirror_motion(left, keep_head=True).frames
        assert mirror_motion(mirror_motion(right)) == right


def test_clipping_is_reported_with_line_and_strict_fails():
    with pytest.warns(ClipWarning) as record:
        load_motion(external("utaustinvilla/skills/kick.skl"), params=ut_params(0))
    assert {(w.message.line, w.message.joint) for w in record if isinstance(w.message, ClipWarning)} >= {
        (89, "llj4"),
        (96, "llj3"),
    }
    with pytest.raises(FormatError, match=r"kick\.skl:89: joint llj4: target -211.33"):
        load_motion(external("utaustinvilla/skills/kick.skl"), params=ut_params(0), strict=True)


def test_missing_parameter_names_line():
    with pytest.raises(FormatError) as info:
        load_motion(external("utaustinvilla/skills/kick.skl"))
    assert info.value.line == 64 and "kick_p13" in str(info.value)


def test_ik_skill_is_refused_naming_the_line():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ClipWarning)
        with pytest.raises(FormatError, match="IK macro setfoot") as info:
            load_motion(external("utaustinvilla/skills/kick_ik_0.skl"), params=ut_params(0))
    assert info.value.line == 36


def test_expressions_tokens_and_params(tmp_path):
    body = """STARTSTATE
settar EFF_RA3-87.5 EFF_RL6 4-15 EFF_LL3 --$p EFF_LL4 ( -95 + $q ) EFF_LL5 2*(3+4)/7
  EFF_LL1 -1
end   # a settar over two lines
wait $w end
ENDSTATE"""
    m = _skill(tmp_path, body, "p\t-8.5\nq\t-4.25\nw\t0.001 \n")
    assert m.frames[0].targets_rad == {
        "raj3": R(-87.5),
        "rlj6": R(-11.0),
        "llj3": R(-8.5),
        "llj4": R(-99.25),
        "llj5": R(2.0),
        "llj1": R(-1.0),
    }
    assert m.frames[0].duration_s == 0.02  # wait 0.001 lasts one cycle


def test_durations_follow_ut_state_timing(tmp_path):
    body = "\n".join(
        f"STARTSTATE\nsettar EFF_LL1 0 end\n{w}\nENDSTATE"
        for w in ("wait 0.05 end", "wait 0.04 end", "wait -1 end", "", "wait 0.0201 end", "wait 1.0 end")
    )
    m = _skill(tmp_path, body)
    assert [round(f.duration_s * 50) for f in m.frames] == [3, 2, 1, 1, 1, 50]


def test_inctar_on_unset_joint_starts_from_the_world_stand(tmp_path):
    m = _skill(tmp_path, "STARTSTATE\ninctar EFF_LL3 5 EFF_LA1 -10 end\nwait 0.1 end\nENDSTATE")
    stand = dict(zip(m.joint_names, standing_pose_rad(0), strict=True))
    assert m.frames[0].targets_rad["llj3"] == pytest.approx(stand["llj3"] + R(5), abs=1e-12)
    assert m.frames[0].targets_rad["laj1"] == pytest.approx(stand["laj1"] - R(10), abs=1e-12)


def test_toes_dropped_on_type_0_kept_on_type_4():
    path = external("miracle3d/skills/dajiao_master.skl")
    with pytest.warns(FormatWarning, match="dropped EFF_LL7"):
        m0 = load_motion(path)
    assert "llj7" not in m0.joints_used
    m4 = load_motion(path, robot_type=4)
    assert m4.frames[0].targets_rad["llj7"] == R(25.0) and m4.frames[0].targets_rad["rlj7"] == R(45.0)
    # AIUT sample's first line == dajiao state 0 (SOURCES.md): laj1 -84, laj3 -67, laj4 -52, llj3 12 ...
    assert m4.frames[0].targets_rad["laj3"] == R(-67.0) and m4.frames[0].targets_rad["raj4"] == R(52.0)


@pytest.mark.parametrize(
    "body, line, needle",
    [
        ("STARTSTATE\nsettar EFF_XX1 3 end\nENDSTATE", 3, "EFF_XX1"),
        ("STARTSTATE\nsettar EFF_LL1 ( 3 end\nENDSTATE", 3, "')'"),
        ("STARTSTATE\nsettar EFF_LL1 3 / 0 end\nENDSTATE", 3, "division by zero"),
        ("STARTSTATE\nsettar EFF_LL1 1e999 end\nENDSTATE", 3, "finite"),
        ("STARTSTATE\nfly EFF_LL1 3 end\nENDSTATE", 3, "unknown macro"),
        ("STARTSTATE\nwait 0.1 end\n", 5, "ENDSTATE"),
        ("STARTSTATE\nreset ARM_MIDDLE end\nENDSTATE", 3, "ARM_MIDDLE"),
    ],
)
def test_errors_name_the_line(tmp_path, body, line, needle):
    with pytest.raises(FormatError) as info:
        _skill(tmp_path, body)
    assert info.value.line == line and needle in str(info.value) and "\n" not in str(info.value)


def test_unknown_joint_lists_the_valid_ids(tmp_path):
    with pytest.raises(FormatError, match="EFF_H1 EFF_H2 EFF_LA1"):
        _skill(tmp_path, "STARTSTATE\nsettar EFF_XX1 3 end\nENDSTATE")


def test_skill_choice(tmp_path):
    with pytest.raises(FormatError, match="SKILL_KICK_LEFT_LEG, SKILL_KICK_RIGHT_LEG"):
        _kick(0, skill="NOPE")


@pytest.mark.parametrize("robot_type", [0, 4])
def test_ut_native_ut_round_trip_exact(tmp_path, robot_type):
    for skill in ("SKILL_KICK_LEFT_LEG", "SKILL_KICK_RIGHT_LEG"):
        m = _kick(robot_type, skill=skill)
        save_motion(m, tmp_path / "k.kf.toml")
        native = load_motion(tmp_path / "k.kf.toml")
        assert native == m
        save_motion(native, tmp_path / "k.skl")
        assert load_motion(tmp_path / "k.skl", robot_type=robot_type) == m
        # with a parameter file: every value becomes $name, and reading both gives the motion back
        files = save_motion(native, tmp_path / "kp.skl", params_path=tmp_path / "kp_params.txt")
        assert len(files) == 2 and "$" in (tmp_path / "kp.skl").read_text()
        back = load_motion(tmp_path / "kp.skl", params=[tmp_path / "kp_params.txt"], robot_type=robot_type)
        assert back == m
