"""Where the tests find other teams' files: ``shared/`` beside the checkout, or ``$K2P_SHARED``
(``k2p.motion.fidelity.kicks.shared_folder``). They are read there, never copied into the repo;
``conftest.py`` ends the run with one line when the folder is missing."""

from __future__ import annotations

from k2p.motion.fidelity.kicks import SHARED_ENV, shared_folder

SHARED = shared_folder()
EXTERNAL = SHARED / "external-keyframes"
EXTERNAL_LOGS = SHARED / "external-logs"
REFERENCE = SHARED / "reference"

__all__ = ["EXTERNAL", "EXTERNAL_LOGS", "REFERENCE", "SHARED", "SHARED_ENV"]
