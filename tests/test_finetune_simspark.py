"""Fine-tuning in the league's server (``k2p finetune --sim simspark``, ``-m simspark``): each env
kicks in its own local rcssserver3d. In CI a missing server fails these tests; elsewhere they skip.

What they hold: a run's envs kick the server's ball (the hybrid start's training kicks go as far
as the clone does there), the run and its evaluation in the server agree while the actor is
still the clone, it resumes, and no server outlives the run."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.simspark, pytest.mark.slow]
KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_right.kf.toml"


def _k2p(*args: str, cwd: Path) -> dict:
    out = subprocess.run(
        [sys.executable, "-m", "k2p.cli", *args, "--json"], cwd=cwd, capture_output=True, text=True, timeout=900
    )
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def _servers() -> int:
    """Running rcssserver3d processes."""
    out = subprocess.run(["pgrep", "-x", "rcssserver3d"], capture_output=True, text=True).stdout
    return len(out.split())


def test_finetune_in_the_server_kicks_its_ball_resumes_and_leaves_no_server(simspark_install, tmp_path):
    _k2p("dataset", str(KICK), "-o", "kick.npz", cwd=tmp_path)
    _k2p("clone", "kick.npz", "-o", "clone.pt", "--epochs", "4000", cwd=tmp_path)
    before = _servers()
    run = ["finetune", "clone.pt", "-o", "run", "--sim", "simspark", "--workers", "1", "--envs-per-worker", "2"]
    # One update that trains the critic alone: the actor is still the clone.
    first = _k2p(*run, "--samples", "1", "--value-warmup", "2", cwd=tmp_path)
    assert first["updates"] == 1 and first["kick/fall_rate"] <= 0.5
    trials = ["--trials", "4", "--workers", "1", "--sim", "simspark"]
    clone = _k2p("eval", "clone.pt", *trials, cwd=tmp_path)
    hybrid = _k2p("eval", "run", *trials, cwd=tmp_path)
    assert clone["distance_mean_m"] > 2.0  # the clone kicks in the server
    assert hybrid["distance_mean_m"] == pytest.approx(clone["distance_mean_m"], rel=0.1)
    # The training kicks (episode noise of 0.01 rad, the env's predicted distance) kick the server's ball.
    assert first["kick/distance_m"] == pytest.approx(clone["distance_mean_m"], rel=0.35)
    resumed = _k2p(*run, "--samples", "1600", "--value-warmup", "2", "--resume", cwd=tmp_path)
    assert resumed["updates"] >= 2 and resumed["samples"] > first["samples"]
    config = json.loads((tmp_path / "run" / "config.json").read_text())
    assert config["sim"] == "simspark"
    assert _servers() == before


def test_the_clearance_readers_see_the_toe_gap_the_margin_is_set_by(simspark_install):
    """The ``clearance`` reward's sole readers in both simulators: on the field (to 2 mm) when standing, and at
    the bottom of the default kick's downswing ours 5–12 mm up (8 mm measured) and the server's
    within 3 mm of the ground (+1 mm): the gap ``CLEARANCE_M`` (10 mm) is chosen to cover."""
    from k2p.finetune.rewards import CLEARANCE_M
    from k2p.finetune.worlds import NAO, NAO_SIMSPARK
    from k2p.motion.evaluate import Protocol, run_trial
    from k2p.motion.formats import load_motion
    from k2p.motion.player import KeyframePlayer
    from k2p.motion.world import WorldConfig

    lowest = {}
    for name, row in (("here", NAO), ("server", NAO_SIMSPARK)):
        world = row.make(WorldConfig())
        try:
            sole = row.right_sole_z(world)
            world.reset()
            standing = sole()
            seen: dict[int, float] = {}

            def record(obs, _action, seen=seen, sole=sole) -> None:
                seen[obs.step] = sole()

            run_trial(world, KeyframePlayer(load_motion(KICK)), (0.0, 0.0), Protocol(), on_cycle=record)
        finally:
            world.close()
        assert abs(standing) < 0.002, name  # the server's standing box sinks 1.0 mm into its field
        lowest[name] = min(seen[k] for k in range(112, 117))
    assert 0.005 < lowest["here"] < 0.012 and abs(lowest["server"]) < 0.003
    assert lowest["here"] < CLEARANCE_M and lowest["server"] < lowest["here"] - 0.005
