"""The SimSpark client against the real server (``-m simspark``; .ci/run builds it with
../shared/simspark/build.sh). In CI a missing server fails these tests; elsewhere they skip.

What they hold: the local server starts on its own ports and always stops; sync mode (one
cycle per ``(syn)``); the perceptors (joint order and sign against the scene's body transforms);
the trainer's ball and robot placement; the standing start against the kick world's; a dying
server as a one-line error; and UT Austin Villa's kick distance as measured by hand."""

from __future__ import annotations

import math
import os
import signal

import numpy as np
import pytest

from k2p.motion.errors import ServerError
from k2p.motion.joints import CYCLE_S, JOINTS_22
from k2p.motion.simspark import AgentConnection, LocalServer, MonitorConnection, SimSparkWorld, find_server
from k2p.motion.world import KickWorld, WorldConfig

pytestmark = pytest.mark.simspark


@pytest.fixture(scope="module")
def install():
    try:
        return find_server()
    except ServerError as exc:
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI needs the server: {exc}")
        pytest.skip(str(exc))


@pytest.fixture(scope="module")
def server(install):
    with LocalServer(install) as s:
        yield s
