"""``--strict``: a target outside its joint range is a one-line error naming file, line and
joint in every command that reads keyframes; without it the target is clipped with a warning."""

from __future__ import annotations

import pytest

from k2p.cli import main

KICK = """format_version = 1
robot_type = 0
angle_unit = "deg"
execution = "reach"

[[frame]]
duration_s = 0.2
[frame.targets]
rlj3 = 30.0

[[frame]]
duration_s = 0.2
[frame.targets]
rlj4 = 10.0
"""


@pytest.fixture
def out_of_range(tmp_path):
    path = tmp_path / "bad.kf.toml"
    path.write_text(KICK)
    return path


@pytest.mark.parametrize(
    "argv",
    [
        ["info", "{f}", "--strict"],
        ["eval", "{f}", "--trials", "1", "--strict"],
        ["dataset", "{f}", "-o", "{d}", "--strict"],
    ],
)
def test_strict_is_a_one_line_error(argv, out_of_range, tmp_path, capsys):
    out = tmp_path / "d.npz"
    rc = main([a.format(f=out_of_range, d=out) for a in argv])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1
    assert "bad.kf.toml:14" in err and "rlj4" in err
    assert not out.exists()


def test_without_strict_it_clips_and_says_so(out_of_range, capsys):
    assert main(["info", str(out_of_range)]) == 0
    out = capsys.readouterr().out
    assert "line 14, joint rlj4, value_deg 10.0, clipped_to_deg 1.0" in out
    assert main(["eval", str(out_of_range), "--trials", "1"]) == 0
    err = capsys.readouterr().err
    assert "bad.kf.toml:14" in err and "rlj4" in err
