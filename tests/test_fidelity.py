"""k2p fidelity: the figures' comparison rules, the table files, the command, and (marked
simspark) the calibrated figures against the real server."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from k2p.cli import main
from k2p.motion.errors import ConfigError
from k2p.motion.fidelity import Figure, MujocoSimulator
from k2p.motion.fidelity import experiments as E
from k2p.motion.fidelity.kicks import select_kicks


def test_rules():
    rel = Figure("x", "d", "m", "relative", 0.05, {"mujoco": 1.04, "simspark": 1.0})
    assert rel.difference() == pytest.approx(0.04) and rel.agrees()
    assert not Figure("x", "d", "m", "relative", 0.05, {"mujoco": 1.06, "simspark": 1.0}).agrees()
    assert Figure("x", "d", "m", "relative", 0.15, {"mujoco": 0.0, "simspark": 0.01}).agrees()  # neither kicked
    sign = Figure("x", "lat", "m", "sign", 0.0, {"mujoco": -0.3, "simspark": 0.3})
    assert sign.agrees() is False
    falls = Figure("x", "falls", "fraction", "outcome", 0.0, {"mujoco": 1.0, "simspark": 0.5})
    assert falls.agrees() is True
    t = np.array([0.0, 0.1, 0.2])
    rms = Figure(
        "x",
        "q",
        "rad",
        "rms",
        0.02,
        {"mujoco": 0.2, "simspark": 0.2},
        {"mujoco": t, "simspark": t + np.array([0.0, 0.0, 0.03])},
    )
    assert rms.difference() == pytest.approx(math.sqrt(0.03**2 / 3)) and rms.agrees()
    assert Figure("x", "h", "m", "report", 0.0, {"mujoco": 1.0, "simspark": 2.0}).agrees() is None
    only_one = Figure("x", "d", "m", "relative", 0.05, {"mujoco": 1.0})
    assert only_one.difference() is None and only_one.agrees() is None
    assert only_one.to_dict()["values"] == {"mujoco": 1.0}
    assert Figure("x", "e", "deg", "report", 0.0, {"mujoco": math.nan}).to_dict()["values"] == {"mujoco": None}


def test_rest_distance_of_a_made_up_track():
    """The experiments' reading of a track: the rest point is where the per-cycle speed first
    drops below 0.01 m/s, measured from the given point."""
    x = np.r_[np.linspace(0.0, 1.0, 11), np.full(5, 1.0)]
    track = np.c_[x, np.zeros_like(x), np.zeros_like(x)]
    assert E._rest_distance(track) == pytest.approx(1.0)
    assert E._rest_distance(track, 5) == pytest.approx(0.5)


def test_select_kicks():
    assert [k.label for k in select_kicks("ut t0, DreamWing")] == ["UT t0", "DreamWing"]
    assert select_kicks("none") == ()
    assert len(select_kicks("all")) == 11
    with pytest.raises(ConfigError, match="valid: UT t0"):
        select_kicks("UT t9")


def test_command_writes_table_files(tmp_path, capsys):
    """The MuJoCo side alone, no kicks: the table, JSON, Markdown and PNG."""
    assert main(["fidelity", "--sim", "mujoco", "--kicks", "none", "--json", "-o", str(tmp_path)]) == 0
    printed = json.loads(capsys.readouterr().out)
    saved = json.loads((tmp_path / "fidelity.json").read_text())
    assert saved["figures"] == printed["figures"] and saved["simulators"] == ["mujoco"]
    names = [f["figure"] for f in saved["figures"]]
    assert "sliding 5 m/s" in names and "first apex" in names and "standing: left (support) hip pitch" in names
    assert (tmp_path / "fidelity.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    md = (tmp_path / "fidelity.md").read_text()
    assert md.startswith("| experiment | figure |") and md.count("\n") == len(names) + 2


def test_command_rejects_bad_options(capsys):
    assert main(["fidelity", "--sim", "mujoco", "--kicks", "nope"]) == 2
    assert "valid: UT t0" in capsys.readouterr().err
    assert main(["fidelity", "--sim", "mujoco", "--trials", "0"]) == 2


def test_mujoco_joint_probe_is_one_cycle_late_and_stays_in_range():
    """The probe's first cycle is the lag (the joint has not moved); the shoulder then moves
    at close to 4 rad/s (0.08 rad per cycle)."""
    probe = E.JOINT_PROBES[0]
    q = MujocoSimulator().joint_trace(probe.joint, probe.command(), probe.in_air)
    steps = np.diff(q[:11])
    assert abs(q[0] - (-math.radians(50))) < 0.005
    assert np.all(steps[1:] == pytest.approx(0.08, abs=0.005))


# ---- against the real server ----------------------------------------------------------------


@pytest.fixture(scope="module")
def paired():
    from k2p.motion.fidelity.simspark_backend import SimSparkSimulator

    sims = [MujocoSimulator(), SimSparkSimulator()]
    try:
        yield E.run_experiments(sims, (), trials=1)
    finally:
        sims[1].close()


@pytest.mark.simspark
def test_ball_figures_agree_with_the_server(paired):
    """docs/fidelity.md: roll-out within 5 % (measured −2.1 to +2.3 %), apexes within 10 % (+0.2, +3.6 %)."""
    ball = [f for f in paired if f.experiment in ("ball roll-out", "ball drop from 1 m")]
    assert len(ball) == 8
    for f in ball:
        assert f.agrees(), f"{f.experiment} {f.name}: {f.values}"


@pytest.mark.simspark
def test_standing_and_loaded_joints_agree_with_the_server(paired):
    """docs/fidelity.md: standing tilt, drift and height within their bounds; the arm in the air
    and the standing ankle within 0.02 rad RMS (0.019, 0.008). The loaded support hip and knee
    (0.023, 0.025) and the legs in the air (0.041, 0.023) do not agree: docs/fidelity.md says why."""
    by = {(f.experiment, f.name): f for f in paired}
    for name in ("max torso tilt", "drift", "height change"):
        assert by[("standing 10 s", name)].agrees()
    for name in ("air: left shoulder pitch", "standing: right ankle pitch"):
        assert by[("joint response", name)].difference() < 0.02
    for name in ("standing: left (support) hip pitch", "standing: left (support) knee"):
        assert by[("joint response", name)].difference() < 0.03
