"""SIGTERM stops a command as Ctrl-C does: its clean-up runs (worker processes, servers), it says
so in one line and exits with 128 + 15."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def test_sigterm_ends_a_command_with_one_line_and_exit_143():
    proc = subprocess.Popen(
        [sys.executable, "-m", "k2p.cli", "eval", str(REPO / "keyframes/k2p_kick_right.kf.toml"), "--trials", "5000"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO,
    )
    first = proc.stderr.readline()  # the command's first word: it runs, its handler is set
    assert "ball in front of the right foot" in first, first
    proc.terminate()
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert err.strip().splitlines()[-1] == "k2p eval: terminated"
    assert "Traceback" not in err
