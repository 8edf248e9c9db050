"""k2p kick-table: grid specs, the strength scaling, interpolation and inversion on a synthetic
table (exact on a linear field), the lob choice, failed cells, the file, CLI errors, and a small
real table."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from _cli_errors import cli_error
from _formats_files import external, ut_params

from k2p.finetune.search.query import TableQuery
from k2p.finetune.search.table import GridSpec, KickTable
from k2p.finetune.search.variants import kick_frame, parse_frames, scaled_kick, turned
from k2p.motion.errors import ConfigError
from k2p.motion.keyframe import Execution, Keyframe, KeyframeMotion

REPO = Path(__file__).resolve().parents[1]
NATIVE = REPO / "keyframes" / "k2p_kick_right.kf.toml"


def test_grid_spec():
    g = GridSpec.parse("strength=0.5:1.0:3, offset=-0.02:0.02:5,angle=-30:45")
    assert g.strength == (0.5, 0.75, 1.0)
    assert g.offset_m == pytest.approx((-0.02, -0.01, 0.0, 0.01, 0.02))
    assert g.angle_rad == pytest.approx((math.radians(-30), math.radians(45)))


@pytest.mark.parametrize(
    "spec, message",
    [
        ("strength=0.5:1:3,offset=-0.02:0.02:3", "missing axis angle"),
        ("strength=1:0.5:3,offset=-0.02:0.02:3,angle=0:0", "LO < HI"),
        ("strength=0.5:1:1,offset=-0.02:0.02:3,angle=0:0", "integer N >= 2"),
        ("strength=0.5:1:3,offset=-0.02:0.02:3,angle=10:0", "angle"),
        ("power=0.5:1:3", "unknown axis 'power'"),
        ("strength=a:b:c", "numbers"),
    ],
)
def test_grid_spec_errors(spec, message):
    with pytest.raises(ConfigError, match=message):
        GridSpec.parse(spec)


def _motion() -> KeyframeMotion:
    deg = math.radians
    return KeyframeMotion(
        (
            Keyframe(0.2, {"rlj3": deg(10.0), "rlj4": deg(-60.0)}),
            Keyframe(0.1, {"rlj3": deg(60.0), "rlj4": deg(-10.0), "llj2": deg(5.0)}),  # the swing: 100 deg of right leg
            Keyframe(0.3, {"rlj3": deg(20.0), "rlj4": deg(-40.0)}),  # back: 70 deg
        ),
        robot_type=0,
        execution=Execution.REACH,
    )


def test_kick_frame_and_strength_scaling():
    motion = _motion()
    assert kick_frame(motion) == 1
    assert scaled_kick(motion, 1.0, 1) == motion
    half = scaled_kick(motion, 0.5, 1).frames[1].targets_rad
    assert half["rlj3"] == pytest.approx(math.radians(35.0)) and half["rlj4"] == pytest.approx(math.radians(-35.0))
    none = scaled_kick(motion, 0.0, 1).frames[1].targets_rad
    assert none["rlj3"] == pytest.approx(math.radians(10.0))
    assert none["llj2"] == pytest.approx(0.0)  # the standing start's hip roll
    big = scaled_kick(motion, 3.0, 1).frames[1].targets_rad
    assert big["rlj3"] == pytest.approx(math.radians(100.0))  # 10 + 3*50 clamped to the hip's 100 deg
    with pytest.raises(ConfigError):
        scaled_kick(motion, -1.0, 1)
    # a two-frame phase: both frames move towards the pose carried into the phase (10, -60)
    both = scaled_kick(motion, 0.5, 1, 2).frames
    assert both[2].targets_rad["rlj3"] == pytest.approx(math.radians(15.0))
    assert both[2].targets_rad["rlj4"] == pytest.approx(math.radians(-50.0))
    assert parse_frames("2-3", 3) == (1, 2) and parse_frames("1", 3) == (0, 0)
    with pytest.raises(ConfigError, match="1..3"):
        parse_frames("2-4", 3)


def test_turned():
    p = turned(np.array([[2.0, 0.0], [0.0, 1.0]]), math.pi / 2)
    assert p == pytest.approx(np.array([[0.0, 2.0], [-1.0, 0.0]]))


def _linear_table(success=None) -> KickTable:
    s = np.array([0.5, 1.0, 1.5])
    o = np.array([-0.02, 0.0, 0.02])
    s_grid, o_grid = np.meshgrid(s, o, indexing="ij")
    rest = np.stack([4.0 * s_grid + 10.0 * o_grid, 5.0 * o_grid + 0.1], axis=-1)  # linear in each axis
    rest = np.stack([rest, rest * 0.9])
    height = np.stack([np.full(s_grid.shape, 0.05), np.full(s_grid.shape, 0.5)])
    ok = np.ones((2, 3, 3)) if success is None else success
    return KickTable(
        ("low", "lob"),
        s,
        o,
        (math.radians(-40), math.radians(40)),
        rest,
        np.zeros((2, 3, 3)),
        height,
        ok,
        {"kick_frames": [[2, 2], [2, 2]]},
    )


def _analytic(source: int, s: float, o: float, a: float) -> np.ndarray:
    p = np.array([4.0 * s + 10.0 * o, 5.0 * o + 0.1]) * (0.9 if source else 1.0)
    return turned(p, a)


@pytest.mark.parametrize("lob", [False, True])
def test_query_hits_targets_exactly_on_a_linear_field(lob):
    query = TableQuery(_linear_table())
    rng = np.random.default_rng(5)
    for _ in range(20):
        s, o, a = rng.uniform(0.6, 1.3), rng.uniform(-0.015, 0.015), rng.uniform(-0.5, 0.5)
        target = _analytic(0, s, o, a)
        c = query.query(tuple(target), lob=lob)
        assert c.source == ("lob" if lob else "low")
        assert c.predicted_miss_m < 1e-5
        assert _analytic(c.source_index, c.strength, c.offset_m, c.angle_rad) == pytest.approx(target, abs=1e-5)
        assert c.height_m == pytest.approx(0.5 if lob else 0.05)


def test_query_outside_the_angle_range_says_how_far():
    query = TableQuery(_linear_table())
    c = query.query((0.0, -4.0))  # 90 deg to the right; the table turns 40 deg at most
    assert c.angle_rad == pytest.approx(math.radians(-40))
    assert c.predicted_miss_m > 1.0


def test_failed_cells_are_never_chosen():
    ok = np.ones((2, 3, 3))
    ok[:, 0, 0] = 2 / 3  # one kick in three failed at (0.5, -0.02): the cell (0.5..1, -0.02..0) is out
    query = TableQuery(_linear_table(ok))
    for o in (-0.015, -0.005):
        c = query.query(tuple(_analytic(0, 0.6, o, 0.1)))  # its exact solution lies in that cell
        assert not (c.strength < 1.0 - 1e-9 and c.offset_m < -1e-9)
    ok[:, 1, 1] = 0.0  # the centre touches every cell
    with pytest.raises(ConfigError, match="no grid cell"):
        TableQuery(_linear_table(ok))


def test_table_file_round_trip(tmp_path):
    table = _linear_table()
    table.save(tmp_path / "t.npz")
    again = KickTable.load(tmp_path / "t.npz")
    assert again.sources == table.sources and again.angle_rad == pytest.approx(table.angle_rad)
    assert np.array_equal(again.rest_xy_m, table.rest_xy_m) and again.header["kick_frames"] == [[2, 2], [2, 2]]


def test_cli_errors_are_one_line(tmp_path, capsys):
    _linear_table().save(tmp_path / "t.npz")
    assert "LO < HI" in cli_error(
        [
            "kick-table",
            str(NATIVE),
            "--grid",
            "strength=1:0:3,offset=0:0.01:2,angle=0:0",
            "-o",
            str(tmp_path / "x.npz"),
        ],
        capsys,
    )
    assert "needs --grid" in cli_error(["kick-table", str(NATIVE)], capsys)
    assert "no such file" in cli_error(
        ["kick-table", "query", str(tmp_path / "none.npz"), "--target", "1", "1"], capsys
    )
    assert "needs --target" in cli_error(["kick-table", "query", str(tmp_path / "t.npz")], capsys)
    (tmp_path / "bad.npz").write_text("not a table")
    assert "bad.npz" in cli_error(["kick-table", "query", str(tmp_path / "bad.npz"), "--target", "1", "1"], capsys)
    skl, params = str(external("utaustinvilla/skills/kick.skl")), [str(p) for p in ut_params(0)]
    grid = ["--grid", "strength=0.5:1:2,offset=0:0.01:2,angle=0:0", "-o", str(tmp_path / "x.npz")]
    assert "outside its range" in cli_error(["kick-table", skl, "--params", *params, "--strict", *grid], capsys)
    assert "bad XML" in cli_error(["kick-table", str(NATIVE), "--from", "fcp", *grid], capsys)


def test_small_real_table(tmp_path, capsys):
    """A 2 x 2 grid of the default kick, one kick per point, queried and kicked at 3 targets."""
    from k2p.cli import main

    out = tmp_path / "t.npz"
    assert (
        main(
            [
                "kick-table",
                str(NATIVE),
                "--grid",
                "strength=0.6:1.0:2,offset=-0.01:0.01:2,angle=-20:20",
                "--trials",
                "1",
                "--workers",
                "1",
                "--robot-type",
                "0",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    table = KickTable.load(out)
    assert table.header["source_files"][0]["robot_type"] == 0  # misses reads the source the same way
    assert table.rest_xy_m.shape == (1, 2, 2, 2)
    assert table.rest_xy_m[0, 1, :, 0].mean() > table.rest_xy_m[0, 0, :, 0].mean()  # stronger goes further
    capsys.readouterr()
    x = float(table.rest_xy_m[0, :, :, 0].mean())
    assert main(["kick-table", "query", str(out), "--target", str(x), "0.3", "--json"]) == 0
    choice = json.loads(capsys.readouterr().out)
    assert choice["predicted_miss_m"] < 0.05 and -20 <= choice["angle_deg"] <= 20
    assert main(["kick-table", "misses", str(out), "--targets", "3", "--workers", "1", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["targets"] == 3 and len(report["rows"]) == 3
    assert report["median_m"] < 2.0
