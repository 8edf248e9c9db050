"""FCP, RoboNewbie, DreamWing, AIUT, magma, B-Human .mof and rUNSWift .pos readers on the
shared files, with values checked by hand against the files and the sign tables."""

from __future__ import annotations

import math
import warnings

import pytest
from _formats_files import external

from k2p.motion import FormatError
from k2p.motion.formats import ClipWarning, FormatWarning, detect_format, load_motion, mirror_motion, save_motion

R = math.radians


def _quiet(path, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FormatWarning)
        return load_motion(path, **kw)


# --- FC Portugal -------------------------------------------------------------------------


def test_fcp_kick_values_signs_and_type_from_folder():
    m = load_motion(external("fcportugal/slot/r0/Kick_Motion.xml"))
    assert (m.name, m.robot_type, m.execution.value) == ("Kick_Motion", 0, "reach")
    assert [f.duration_s for f in m.frames] == [0.22, 0.12]
    # id 5 = rlj2 is sign-flipped in FCP: angle -10 is raw +10
    assert m.frames[0].targets_rad == {
        "rlj2": R(10),
        "llj3": R(40),
        "rlj3": R(65),
        "llj4": R(-60),
        "rlj4": R(-115),
        "llj5": R(60),
        "rlj5": R(10),
    }
    assert m.frames[1].targets_rad == {
        "rlj1": R(-45),
        "llj3": R(-25),
        "rlj3": R(80),
        "llj4": R(0),
        "rlj4": R(0),
        "llj5": R(30),
    }
    assert [f.source_line for f in m.frames] == [4, 13]
    assert load_motion(external("fcportugal/slot/r4/Kick_Motion.xml")).robot_type == 4


def test_fcp_get_up_clips_flipped_joint_with_its_line():
    with pytest.warns(ClipWarning) as record:
        load_motion(external("fcportugal/slot/r0/Get_Up_Front.xml"))
    first = {(w.message.line, w.message.joint): w.message for w in record}
    # line 25: id 20 (laj4, flipped) angle -16.700315 -> raw +16.7 > 1 -> clipped to 1
    assert first[(25, "laj4")].value_deg == pytest.approx(16.700315)
    assert first[(25, "laj4")].limit_deg == pytest.approx(1.0)
    assert (35, "llj3") in first and (36, "rlj3") in first  # 265.17767 hip pitch, clipped to 100


def test_fcp_native_fcp_round_trip_exact(tmp_path):
    for rel in (
        "fcportugal/slot/r0/Kick_Motion.xml",
        "fcportugal/slot/r4/Kick_Motion.xml",
        "fcportugal/slot/r0/Get_Up_Front.xml",
        "fcportugal/slot/common/Squat.xml",
    ):
        m = _quiet(external(rel))
        save_motion(m, tmp_path / "m.kf.toml")
        native = load_motion(tmp_path / "m.kf.toml")
        out = tmp_path / f"r{m.robot_type}" / external(rel).name
        save_motion(native, out)
        assert load_motion(out) == m, rel
    text = (tmp_path / "r0" / "Kick_Motion.xml").read_text()
    assert '<move id="5" angle="-10.0"/>' in text


@pytest.mark.parametrize(
    "xml, line, needle",
    [
        ('<behavior>\n<slot delta="0">\n</slot></behavior>', 2, "not positive"),
        ('<behavior>\n<slot delta="0.1">\n<move id="24" angle="3"/></slot></behavior>', 3, "id 0..23"),
        ('<behavior>\n<slot delta="0.1">\n<move id="2" angle="x"/></slot></behavior>', 3, "not a number"),
        ('<behavior>\n<slot delta="0.1">\n<move id="14" angle="3">\n</slot></behavior>', 4, "bad XML"),
        ("<behaviour>\n</behaviour>", 1, "<behavior>"),
    ],
)
def test_fcp_errors_name_the_line(tmp_path, xml, line, needle):
    path = tmp_path / "b.xml"
    path.write_text(xml)
    with pytest.raises(FormatError) as info:
        load_motion(path)
    assert info.value.line == line and needle in str(info.value)


def test_fcp_refuses_entity_expansion(tmp_path):
    bomb = (
        '<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;">]>'
        '<behavior><slot delta="0.1"><move id="2" angle="&lol2;"/></slot></behavior>'
    )
    path = tmp_path / "bomb.xml"
    path.write_text(bomb)
    with pytest.raises(FormatError, match="refused XML|bad XML"):
        load_motion(path)


# --- column formats ----------------------------------------------------------------------


def test_robonewbie_kick_values():
    m = load_motion(external("robonewbie/kick_Rijeka2013.txt"))
    assert (m.execution.value, len(m.frames), m.duration_s) == ("linear", 8, 4.5)
    f = m.frames[4]  # "500 0.0 0.0 -90.0 60.0 0.0 0.0 0.0 15.0 70.0 -40.0 -45.0 -15.0 0.0 10.0 ..."
    assert f.duration_s == 0.5
    assert (
        f.targets_rad["laj1"],
        f.targets_rad["laj2"],
        f.targets_rad["llj2"],
        f.targets_rad["llj3"],
        f.targets_rad["llj4"],
        f.targets_rad["llj5"],
        f.targets_rad["raj1"],
    ) == (R(-90), R(60), R(15), R(70), R(-40), R(-45), R(-90))


def test_robonewbie_min_max_columns_are_the_joint_limits():
    # 'min max.txt' (a '//' comment line, a space in the name) lists every joint's limits in
    # RoboNewbie column order: row 1 = lower limits, row 2 = upper limits.
    from k2p.motion.joints import limits_rad

    m = load_motion(external("robonewbie/min max.txt"))
    lower, upper = limits_rad(0)
    for row, limit in zip(m.frames, (lower, upper), strict=False):
        assert [row.targets_rad[j] for j in m.joint_names] == pytest.approx(list(limit), abs=1e-12)


def test_dreamwing_values_fcp_signs_and_type_from_name():
    m = _quiet(external("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Right.txt"))
    assert (m.robot_type, m.execution.value, len(m.frames)) == (0, "reach", 46)
    assert [f.duration_s for f in m.frames[:3]] == [0.2, 0.3, 0.02]
    f = m.frames[0]  # 0.2 -0.0 -0.0 5.99 6.0 37.0 37.0 -70.02 -70.01 38.01 38.01 -5.99 -6.0 -50.02 ...
    assert (f.targets_rad["llj2"], f.targets_rad["rlj2"], f.targets_rad["llj6"], f.targets_rad["rlj6"]) == (
        R(5.99),
        R(-6.0),
        R(-5.99),
        R(6.0),
    )
    assert (
        f.targets_rad["laj2"],
        f.targets_rad["raj2"],
        f.targets_rad["laj3"],
        f.targets_rad["raj3"],
        f.targets_rad["laj4"],
        f.targets_rad["raj4"],
    ) == (R(29.99), R(-29.99), R(-0.08), R(0.08), R(-49.97), R(49.97))
    assert "llj7" not in m.joints_used and "hj1" not in m.joints_used


def test_dreamwing_right_mirrored_is_left_and_mirror_twice_is_identity():
    right = _quiet(external("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Right.txt"))
    left = _quiet(external("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Left.txt"))
    assert mirror_motion(right).frames == left.frames
    assert mirror_motion(left).frames == right.frames
    assert mirror_motion(mirror_motion(right)) == right
    assert right.frames != left.frames


def test_aiut_line_equals_dajiao_state_0(tmp_path):
    # keyframe-formats.md §5: the AIUT sample's first line equals Miracle3D dajiao_master state 0
    path = tmp_path / "type0-sample-kick.txt"
    path.write_text(
        "500 0 0 -84 0 -67 -52 0 0 12 -26 20 0 0 0 12 -26 20 0 -84 0 67 52 25 45\n"
        "200 0 0 -84 0 -67 -52 0 10 12 -130 47 -10 0 10 12 -26 23 -10 -84 0 67 52 52 52\n"
    )
    aiut = load_motion(path, robot_type=4)
    dajiao = load_motion(external("miracle3d/skills/dajiao_master.skl"), robot_type=4)
    assert aiut.execution.value == "pcontrol" and detect_format(path, path.read_bytes()).name == "aiut"
    head = {"hj1": 0.0, "hj2": 0.0}
    assert aiut.frames[0].targets_rad == {**head, **dajiao.frames[0].targets_rad}
    assert aiut.frames[0].duration_s == 0.5 and aiut.frames[1].duration_s == 0.2
    with pytest.warns(FormatWarning, match="dropped llj7"):
        assert "llj7" not in load_motion(path).joints_used


def test_txt_detection_and_ambiguity(tmp_path):
    assert (
        detect_format(
            external("robonewbie/kick_Rijeka2013.txt"), external("robonewbie/kick_Rijeka2013.txt").read_bytes()
        ).name
        == "robonewbie"
    )
    p = external("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Left.txt")
    assert detect_format(p, p.read_bytes()).name == "dreamwing"
    odd = tmp_path / "odd.txt"
    odd.write_text("1 " + " ".join(["0"] * 22) + "\n")
    with pytest.raises(FormatError, match="ambiguous .could be: robonewbie, dreamwing, aiut"):
        load_motion(odd)
    assert load_motion(odd, fmt="dreamwing").frames[0].duration_s == 1.0


def test_column_errors_name_the_line(tmp_path):
    path = tmp_path / "x.txt"
    path.write_text("500 " + " ".join(["0"] * 22) + "\n\n250 " + " ".join(["0"] * 21) + "\n")
    with pytest.raises(FormatError) as info:
        load_motion(path, fmt="robonewbie")
    assert info.value.line == 3 and "22 numbers" in str(info.value) and "23" in str(info.value)
    path.write_text("0 " + " ".join(["0"] * 22) + "\n")
    with pytest.raises(FormatError, match=":1: time 0 is not positive"):
        load_motion(path, fmt="robonewbie")


# --- magma ---------------------------------------------------------------------------------


def test_magma_linear_and_sine_sampled_at_50_hz():
    head = _quiet(external("magma/TurnHead.mfb"))
    assert (len(head.frames), head.execution.value, head.frames[0].duration_s) == (128, "reach", 0.02)
    # NeckYaw (16 0) -> (32 90): step 24 is 45 deg; NeckPitch (0 0) -> (8 -50): step 4 is -25 deg
    assert head.frames[24].targets_rad["hj1"] == pytest.approx(R(45.0), abs=1e-12)
    assert head.frames[4].targets_rad["hj2"] == pytest.approx(R(-25.0), abs=1e-12)
    assert head.frames[8].targets_rad["hj2"] == pytest.approx(R(-45.0))  # -50 clipped to -45
    cel = _quiet(external("magma/Celebrate.mfb"))
    assert len(cel.frames) == 75
    # LFootPitch sine (10.43 34.2),(29.2 40.2),(47.96 34.2): y = 6 sin(2π(t - 10.43)/75.06) + 34.2
    for step in (0, 10, 29, 60):
        expected = 6.0 * math.sin(2 * math.pi * (step - 10.43) / (2 * (47.96 - 10.43))) + 34.2
        assert cel.frames[step].targets_rad["llj5"] == pytest.approx(R(expected), abs=1e-12)


def test_magma_unsupported_function_names_the_line(tmp_path):
    path = tmp_path / "b.mfb"
    path.write_text("10.0,false,Nao\nNeckYaw,linear,1.0,(0 0),(5 10)\nNeckPitch,bezier,1.0,(0 0 1 1 2 2)\n")
    with pytest.raises(FormatError, match=r"b\.mfb:3: function 'bezier' is not supported"):
        load_motion(path)


# --- SPL ---------------------------------------------------------------------------------


def test_bhuman_mof_signs_keep_and_dropped_joints():
    with pytest.warns(FormatWarning, match="dropped LWY .line 8,10.*no wrists or hands"):
        m = load_motion(external("spl-bhuman/Config/mof/sitDown.mof"))
    assert (m.name, m.execution.value, [f.duration_s for f in m.frames]) == ("sitDown", "linear", [2.0, 0.5, 0.5, 0.1])
    f = m.frames[0]  # 0.0 -0.7 40.8 9.4 4.6 -2.6 -90.0 0.0 40.8 -9.4 -4.6 2.6 90.0 0.0 0.0 0.0 -50.0 124.0 -67.8 0.0
    assert (
        f.targets_rad["hj2"],
        f.targets_rad["laj1"],
        f.targets_rad["laj2"],
        f.targets_rad["laj3"],
        f.targets_rad["laj4"],
        f.targets_rad["llj3"],
        f.targets_rad["llj4"],
        f.targets_rad["llj5"],
    ) == (R(0.7), R(-40.8), R(9.4), R(4.6), R(-2.6), R(50.0), R(-124.0), R(67.8))
    assert set(m.frames[1].targets_rad) == {
        "laj1",
        "laj2",
        "laj3",
        "laj4",
        "raj1",
        "raj2",
        "raj3",
        "raj4",
        "llj3",
        "rlj3",
    }  # '-' keeps
    assert m.frames[3].targets_rad == {}


def test_runswift_pos_rows_and_shared_hip_yaw_pitch():
    m = _quiet(external("spl-runswift/pos/getupFront.pos"))
    assert (len(m.frames), m.frames[0].duration_s, m.frames[0].source_line) == (23, 0.6, 5)
    f = m.frames[0]  # ! 0 29 90 10 0 0 0 0 0 0 0 30 0 0 0 0 30 0 90 -10 0 0 0 0 0 600
    assert (
        f.targets_rad["hj2"],
        f.targets_rad["laj1"],
        f.targets_rad["laj2"],
        f.targets_rad["llj5"],
        f.targets_rad["raj1"],
        f.targets_rad["raj2"],
    ) == (R(-29), R(-90), R(10), R(-30), R(-90), R(-10))
    g = m.frames[1]  # LHYP -70 drives both sim hips
    assert g.targets_rad["llj1"] == g.targets_rad["rlj1"] == R(-70)


def test_kmc_is_refused_with_the_reason():
    with pytest.raises(FormatError, match="Cartesian"):
        load_motion(external("spl-bhuman/Config/KickEngine/kickForward.kmc"))
