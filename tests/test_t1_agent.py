"""Issue [I]: ``k2p agent`` against the real rcssservermj server (``-m rcssmj``; the extra .[rcssmj]).

The server runs headless and in sync mode (``--no-render --no-realtime``) on a loopback port of
3300-3399; the agent (a real TCP client) beams behind the ball, waits and kicks. A missing
``rcsssmj`` fails these tests (the import), in CI and elsewhere: they never skip.
"""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.rcssmj

KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_push_right.kf.toml"
PORT = 3340


def _server(tmp_path: Path, port: int) -> subprocess.Popen:
    import rcsssmj  # noqa: F401  (the extra is installed: fail here, never skip)

    args = ["--host", "127.0.0.1", "--aport", str(port), "--mport", str(port + 1), "--no-render", "--no-realtime"]
    proc = subprocess.Popen(
        [sys.executable, "-m", "rcsssmj", *args], cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
            return proc
        except OSError:
            time.sleep(0.2)
    proc.kill()
    raise AssertionError("rcssservermj did not open its agent port")


def _run_agent(tmp_path: Path, port: int) -> dict:
    server = _server(tmp_path, port)
    try:
        out = subprocess.run(
            [sys.executable, "-m", "k2p.cli", "agent", str(KICK), "--server", f"127.0.0.1:{port}", "--team", "k2p"]
            + ["--unum", "1", "--json"],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=180,
        )
    finally:
        server.send_signal(signal.SIGINT)
        try:
            server.wait(10)
        except subprocess.TimeoutExpired:
            server.kill()
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.fixture(scope="module")
def agent_run(tmp_path_factory):
    return _run_agent(tmp_path_factory.mktemp("rcssmj"), PORT)


def test_agent_plays_a_whole_kick_and_sees_the_ball(agent_run):
    """The protocol works end to end: the kick's cycles are sent and the ball is seen throughout."""
    assert agent_run["cycles"] >= 300
    assert agent_run["ball_sightings"] >= 100


def test_agent_kick_moves_the_ball_a_metre(agent_run):
    """The default kick retargeted to the T1, in the real server: the ball, as the agent's vision
    sees it, has moved at least 1 m."""
    assert agent_run["ball_moved_m"] >= 1.0
