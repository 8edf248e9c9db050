"""Test tiers and the CI rule: under ``CI=true`` every collected test runs; a skip fails.

Tiers (markers registered in pyproject, ``--strict-markers``): ``slow`` (run by ``.ci/run`` after
the fast suite), ``browser`` (needs headless Chromium: skipped on a machine without it, a
failure in CI), ``simspark`` (needs the real server), ``rcssmj`` (needs the extra ``.[rcssmj]``: the
T1 tests import ``rcsssmj`` and fail without it, in CI and elsewhere; ``.ci/run`` installs it).
"""

from __future__ import annotations

import os

import pytest


def in_ci() -> bool:
    return os.environ.get("CI", "").lower() in ("1", "true", "yes")


def pytest_configure(config: pytest.Config) -> None:
    """The tests read other teams' files where they lie (never copied into the repo): without that
    folder the run ends here, in one line, instead of failing a hundred tests with "no such file"."""
    from k2p.motion.fidelity.kicks import SHARED_ENV, shared_folder

    shared = shared_folder()  # what tests/_shared.py reads
    if not (shared / "external-keyframes").is_dir():
        raise pytest.UsageError(
            f"no {shared / 'external-keyframes'}: the tests read other teams' files from the shared/ folder; "
            f"clone k2p beside it or set {SHARED_ENV}=/path/to/shared (now {shared})"
        )


def pytest_runtest_setup(item: pytest.Item) -> None:
    if item.get_closest_marker("browser") is not None:
        from k2p.motion.viewer.browser import find_chromium

        if find_chromium() is None:
            message = "needs headless Chromium (apt-get install chromium, or K2P_CHROMIUM=/path/to/chrome)"
            if in_ci():
                pytest.fail(f"CI=true: {message}", pytrace=False)
            pytest.skip(message)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo):
    outcome = yield
    report = outcome.get_result()
    if in_ci() and report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        reason = reason.removeprefix("Skipped: ")
        report.outcome = "failed"
        report.longrepr = f"CI=true: a test may not skip in CI ({reason})"


@pytest.fixture(scope="session")
def simspark_install():
    """The installed league server (``find_server``): in CI a missing one fails the test, elsewhere
    it skips."""
    from k2p.motion.errors import ServerError
    from k2p.motion.simspark import find_server

    try:
        return find_server()
    except ServerError as exc:
        if in_ci():
            pytest.fail(f"CI needs the server: {exc}")
        pytest.skip(str(exc))
