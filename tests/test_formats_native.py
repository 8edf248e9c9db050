"""Native .kf.toml: exact round trip, stable rewrite, one-line errors with the right line."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from k2p.motion import FormatError, Keyframe, KeyframeMotion
from k2p.motion.formats import ClipWarning, load_motion, save_motion
from k2p.motion.formats.native import to_text
from k2p.motion.joints import joint_info, joint_names

GOOD = """\
# a hand-written kick; comments are fine anywhere
format_version = 1
robot_type = 0
angle_unit = "deg"   # degrees for humans
execution = "pcontrol"
name = "test kick"

[[frame]]
duration_s = 0.3
[frame.targets]
rlj3 = 18.0   # hip pitch
rlj4 = -30
[frame.scales]
rlj3 = 3.0

[[frame]]
duration_s = 0.5
targets = { llj2 = -5.5, llj6 = 5.5 }
"""


def _write(tmp_path: Path, text: str, name: str = "m.kf.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_reads_hand_written_file_with_comments_and_inline_tables(tmp_path):
    m = load_motion(_write(tmp_path, GOOD))
    assert m.name == "test kick" and m.robot_type == 0 and m.execution.value == "pcontrol"
    assert [f.duration_s for f in m.frames] == [0.3, 0.5]
    assert m.frames[0].targets_rad == {"rlj3": math.radians(18.0), "rlj4": math.radians(-30.0)}
    assert m.frames[0].scales == {"rlj3": 3.0}
    assert m.frames[1].targets_rad == {"llj2": math.radians(-5.5), "llj6": math.radians(5.5)}
    assert m.frames[1].source_line == 16


def test_round_trip_is_exact_and_rewrite_is_stable(tmp_path):
    m = load_motion(_write(tmp_path, GOOD))
    out = tmp_path / "out.kf.toml"
    save_motion(m, out)
    m2 = load_motion(out)
    assert m2 == m
    text = out.read_text()
    save_motion(m2, out)
    assert out.read_text() == text
    assert 'angle_unit = "deg"' in text and "rlj3 = 18.0" in text


def _motions(robot_type: int):
    names = joint_names(robot_type)

    def in_range(name):
        info = joint_info(robot_type, name)
        return st.floats(info.min_rad, info.max_rad, allow_nan=False)

    targets = st.dictionaries(st.sampled_from(names), st.just(0.0)).flatmap(
        lambda d: st.fixed_dictionaries({n: in_range(n) for n in d})
    )
    scales = st.dictionaries(st.sampled_from(names), st.floats(-1e6, 1e6, allow_nan=False), max_size=3)
    frame = st.builds(Keyframe, st.floats(1e-6, 1e4, allow_nan=False), targets, scales)
    return st.builds(
        KeyframeMotion,
        st.lists(frame, min_size=1, max_size=5).map(tuple),
        st.just(robot_type),
        st.sampled_from(["pcontrol", "reach", "linear"]),
        st.text(max_size=20),
    )


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from([0, 4]).flatmap(_motions))
def test_any_motion_round_trips_exactly(tmp_path, motion):
    path = tmp_path / "r.kf.toml"
    save_motion(motion, path)
    first = path.read_text()
    assert first == to_text(motion)
    back = load_motion(path)
    assert back == motion
    save_motion(back, path)
    assert path.read_text() == first


def test_radians_fallback_when_degrees_cannot_be_exact(tmp_path):
    # Some doubles are no math.radians(d) of any double d; search one and check the writer
    # switches to radians to stay exact.
    x = 0.1
    from k2p.motion.formats.common import exact_degrees

    while exact_degrees(x) is not None:
        x = math.nextafter(x, 1.0)
    m = KeyframeMotion((Keyframe(0.02, {"rlj3": x}),))
    path = tmp_path / "rad.kf.toml"
    save_motion(m, path)
    assert 'angle_unit = "rad"' in path.read_text()
    assert load_motion(path) == m


def _error(tmp_path, text, **kw) -> FormatError:
    path = _write(tmp_path, text)
    with pytest.raises(FormatError) as info:
        load_motion(path, **kw)
    err = info.value
    assert str(err).startswith(f"{path}:") and "\n" not in str(err)
    return err


def test_unknown_joint_names_line_and_valid_joints(tmp_path):
    err = _error(tmp_path, GOOD.replace("rlj4 = -30", "rlj9 = -30"))
    assert err.line == 12 and "rlj9" in str(err) and "hj1 hj2 laj1" in str(err)


def test_toe_joint_on_type_0_is_unknown(tmp_path):
    err = _error(tmp_path, GOOD.replace("llj2 = -5.5", "llj7 = 5"))
    assert err.line == 18 and "llj7" in str(err)


def test_non_finite_number(tmp_path):
    err = _error(tmp_path, GOOD.replace("rlj3 = 18.0", "rlj3 = nan"))
    assert err.line == 11 and "finite" in str(err)
    err = _error(tmp_path, GOOD.replace("rlj3 = 3.0", "rlj3 = inf"))
    assert err.line == 14 and "finite" in str(err)


def test_non_positive_duration(tmp_path):
    err = _error(tmp_path, GOOD.replace("duration_s = 0.5", "duration_s = 0"))
    assert err.line == 17 and "not positive" in str(err)
    err = _error(tmp_path, GOOD.replace("duration_s = 0.3", "duration_s = -0.1"))
    assert err.line == 9


def test_target_outside_range_clips_with_warning_or_fails_when_strict(tmp_path):
    text = GOOD.replace("rlj3 = 18.0", "rlj3 = 150")
    with pytest.warns(ClipWarning, match="rlj3") as record:
        m = load_motion(_write(tmp_path, text))
    assert record[0].message.line == 11
    assert m.frames[0].targets_rad["rlj3"] == math.radians(100.0)
    err = _error(tmp_path, text, strict=True)
    assert err.line == 11 and "rlj3" in str(err) and "[-25, 100]" in str(err)


def test_bad_syntax_names_line(tmp_path):
    err = _error(tmp_path, GOOD.replace("rlj4 = -30", "rlj4 = = -30"))
    assert err.line == 12 and "TOML" in str(err)


def test_missing_fields(tmp_path):
    err = _error(tmp_path, GOOD.replace('execution = "pcontrol"\n', ""))
    assert "execution" in str(err)
    err = _error(tmp_path, GOOD.replace("duration_s = 0.5\n", ""))
    assert err.line == 16 and "duration_s" in str(err)


def test_wrong_version_and_unknown_keys(tmp_path):
    err = _error(tmp_path, GOOD.replace("format_version = 1", "format_version = 2"))
    assert err.line == 2 and "format_version" in str(err)
    err = _error(tmp_path, GOOD.replace("robot_type = 0", "robot_type = 0\nrobot-type = 1"))
    assert err.line == 4 and "robot-type" in str(err)
    err = _error(tmp_path, GOOD.replace('execution = "pcontrol"', 'execution = "magic"'))
    assert err.line == 5 and "pcontrol" in str(err)


def test_hand_edit_keeps_comments(tmp_path):
    # Comments written by hand stay where they are when the user edits values by hand, and
    # the file still reads: the format has no generated parts a human must keep in sync.
    path = _write(tmp_path, GOOD)
    edited = GOOD.replace("rlj3 = 18.0   # hip pitch", "rlj3 = 20.0   # hip pitch, more")
    path.write_text(edited)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m = load_motion(path)
    assert m.frames[0].targets_rad["rlj3"] == math.radians(20.0)
    assert "# hip pitch, more" in path.read_text()


def test_radian_files_read_bit_for_bit_and_clip(tmp_path):
    text = (
        GOOD.replace('angle_unit = "deg"', 'angle_unit = "rad"')
        .replace("rlj4 = -30", "rlj4 = -0.3")
        .replace("5.5", "0.05")
    )
    m = load_motion(_write(tmp_path, text.replace("rlj3 = 18.0", "rlj3 = 0.1234567890123")))
    assert m.frames[0].targets_rad == {"rlj3": 0.1234567890123, "rlj4": -0.3}
    with pytest.warns(ClipWarning, match="rlj3"):
        m = load_motion(_write(tmp_path, text))  # 18 rad is far beyond 100 deg
    assert m.frames[0].targets_rad["rlj3"] == math.radians(100.0)
