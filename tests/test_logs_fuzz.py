"""Fuzzing the log importer like the format readers (test_formats_fuzz.py): random bytes and
mutated real logs give a K2PError or a LogContent (warnings allowed), never another exception
or a hang. Fast: 100 + 100 cases; slow: 10k + 10k."""

from __future__ import annotations

import gzip
import time
from pathlib import Path

import pytest
from _logs_files import external_log, ut_kick_rollout
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_formats_fuzz import MAX_CASE_S, mutated

from k2p.motion import K2PError
from k2p.motion.logs import LogContent, LogWriteConfig, import_log
from k2p.motion.logs.writer import log_lines


def _seeds() -> list[bytes]:
    ours = "\n".join(log_lines(ut_kick_rollout(0), LogWriteConfig(step_s=0.5))) + "\n"
    real = external_log().read_bytes().split(b"\n")
    return [ours.encode(), b"\n".join(real[117:124]) + b"\n", b"\n".join(real[:3]) + b"\n"]


def _check(data: bytes, path: Path) -> None:
    path.write_bytes(data)
    start = time.process_time()
    try:
        content = import_log(path)
    except K2PError as exc:
        text = str(exc)
        assert "\n" not in text and len(text) < 2000
    else:
        assert isinstance(content, LogContent)
        assert all("\n" not in w for w in content.warnings)
    assert time.process_time() - start < MAX_CASE_S, "import used too much CPU time (a hang?)"


def _fuzz(n: int, tmp: Path) -> None:
    seeds = _seeds()
    cfg = settings(
        max_examples=n, deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck)
    )

    @cfg
    @given(st.binary(max_size=2000) | st.binary(max_size=500).map(lambda b: gzip.compress(b)[: len(b) // 2 + 12]))
    def random_bytes(data):
        _check(data, tmp / "fuzz.log")

    @cfg
    @given(mutated(seeds))
    def mutations(data):
        _check(data, tmp / "fuzz.log")

    random_bytes()
    mutations()


def test_log_fuzz_fast(tmp_path):
    _fuzz(100, tmp_path)


@pytest.mark.slow
def test_log_fuzz_10k(tmp_path):
    _fuzz(10_000, tmp_path)
