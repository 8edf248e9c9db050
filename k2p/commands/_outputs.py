"""The checks every output path gets before any work starts: not a folder, the extension of
the kind of file the command writes, and writable."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from k2p.motion.errors import K2PError


def check_output(path: Path, suffixes: tuple[str, ...], what: str, hint: str = "") -> None:
    """Refuse, before any work, an output that is a folder, has the wrong extension or cannot be
    written (``K2PError`` naming the path and what is expected)."""
    if path.is_dir():
        example = f" (e.g. {path / ('out' + suffixes[0])})" if suffixes else ""
        raise K2PError(f"{path}: is a folder; expected a file name for the {what}{example}")
    if suffixes and not path.name.lower().endswith(suffixes):
        raise K2PError(
            f"{path}: {what} is written as {' or '.join(suffixes)}, not {_suffix(path) or 'no extension'}"
            + (f"; {hint}" if hint else "")
        )
    parent = path.parent if str(path.parent) else Path(".")
    existing = parent
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise K2PError(f"{path}: {existing} is a file, not a folder; expected a writable path for the {what}")
    try:  # the one sure test (as root, os.access says yes to read-only mounts)
        with tempfile.TemporaryFile(dir=existing):
            pass
    except OSError as exc:
        raise K2PError(
            f"{path}: cannot be written ({exc.strerror or type(exc).__name__} in {existing}); "
            f"expected a writable path for the {what}"
        ) from None
    if path.exists() and not os.access(path, os.W_OK):
        raise K2PError(f"{path}: cannot be written (the file is read-only); expected a writable path for the {what}")


def _suffix(path: Path) -> str:
    return "".join(path.suffixes[-2:]) if path.name.lower().endswith(".kf.toml") else path.suffix
