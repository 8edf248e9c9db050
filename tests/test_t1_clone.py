"""Issue [I] item 5's first half: the T1 kick cloned (``k2p dataset --robot t1``, ``k2p clone
--robot t1``) kicks in k2p's T1 world like the keyframe kick (slow, ``-m rcssmj``)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.rcssmj, pytest.mark.slow]

KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_push_right.kf.toml"
K2P = [sys.executable, "-m", "k2p.cli"]


def _k2p(*args: str, cwd: Path) -> str:
    out = subprocess.run([*K2P, *args], cwd=cwd, capture_output=True, text=True, timeout=1200)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_t1_clone_kicks_like_the_keyframe_kick(tmp_path):
    _k2p("dataset", str(KICK), "-o", "t1.npz", "--robot", "t1", "--keyframes-out", "t1.kf.toml", cwd=tmp_path)
    figures = json.loads(
        _k2p("clone", "t1.npz", "-o", "t1.pt", "--robot", "t1", "--epochs", "6000", "--json", cwd=tmp_path)
    )
    assert figures["robot_type"] == "t1" and figures["architecture"].endswith("1-75-50-24")
    trials = ["--robot", "t1", "--trials", "6", "--workers", "2", "--json"]
    keyframes = json.loads(_k2p("eval", "t1.kf.toml", *trials, cwd=tmp_path))
    clone = json.loads(_k2p("eval", "t1.pt", *trials, cwd=tmp_path))
    assert keyframes["fall_rate"] == 0.0 and keyframes["distance_mean_m"] > 3.0
    assert clone["fall_rate"] == 0.0 and clone["accuracy"] == 1.0
    assert clone["distance_mean_m"] >= 0.8 * keyframes["distance_mean_m"]
