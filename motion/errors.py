"""The one root exception of k2p and its input-file error."""

from __future__ import annotations

from pathlib import Path


class K2PError(Exception):
    """Root of every error k2p raises on purpose; the command line prints it as one line."""


class FormatError(K2PError):
    """A bad input file: names the file, the line (when known) and what was expected.

    str(error) is ``"<file>:<line>: <what is wrong>; expected <expected>"``, one line, so the
    command line can print it as it is.
    """

    def __init__(
        self,
        path: str | Path | None,
        line: int | None,
        message: str,
        expected: str | None = None,
    ) -> None:
        self.path = str(path) if path is not None else "<input>"
        self.line = line
        self.message = message
        self.expected = expected
        where = self.path if line is None else f"{self.path}:{line}"
        text = f"{where}: {message}"
        if expected:
            text += f"; expected {expected}"
        super().__init__(" ".join(text.split()))


class ConfigError(K2PError, ValueError):
    """A bad configuration value; the message names the valid choices."""


class ServerError(K2PError):
    """The league's server is missing, died, timed out or sent a message k2p cannot read; the
    message says what to do."""
