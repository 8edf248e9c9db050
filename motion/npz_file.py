"""k2p's ``.npz`` files (datasets, rollouts): named arrays plus ``header``, a JSON string whose
``kind`` and ``schema_version`` say what the file is. One writer and one reader for all kinds."""

from __future__ import annotations

import json
import zipfile
import zlib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .errors import FormatError
from .fileio import write_with


def write_npz(path: str | Path, header: dict, arrays: Mapping[str, np.ndarray]) -> None:
    """Write ``arrays`` and the JSON ``header`` to ``path`` atomically (compressed)."""
    named: dict[str, Any] = {"header": np.array(json.dumps(header)), **arrays}  # Any: savez has a bool keyword
    write_with(path, lambda f: np.savez_compressed(f, **named))


def read_header(path: str | Path) -> dict:
    """The JSON header of a k2p ``.npz``, without reading its arrays."""
    header, _ = _read(Path(path), "a k2p .npz", "a rollout or dataset written by k2p")
    return header


def read_npz(
    path: str | Path,
    *,
    kind: str,
    schema_version: int,
    arrays: tuple[str, ...],
    older: Mapping[int, tuple[str, ...]] | None = None,
) -> tuple[dict, dict[str, np.ndarray]]:
    """(header, arrays) of a k2p ``.npz`` of ``kind``; FormatError names the file and what is
    wrong: not an .npz, no header, another kind or schema version, an array missing.

    ``older`` maps the older schema versions still read to their array names; the caller reads
    ``header["schema_version"]`` to tell which it got."""
    versions = {schema_version: arrays, **(older or {})}
    return _read(Path(path), f"a k2p {kind}", f"a {kind} .npz written by k2p", (kind, versions))


def _read(
    path: Path, what: str, expected: str, check: tuple[str, Mapping[int, tuple[str, ...]]] | None = None
) -> tuple[dict, dict[str, np.ndarray]]:
    try:
        with np.load(path, allow_pickle=False) as data:
            if "header" not in data.files:
                raise FormatError(path, None, "no header array", expected)
            header = json.loads(str(data["header"]))
            if not isinstance(header, dict):
                raise FormatError(path, None, "the header is not a JSON object", expected)
            if check is None:
                return header, {}
            kind, versions = check
            if header.get("kind") != kind:
                raise FormatError(path, None, f"kind is {header.get('kind')!r}", f"kind {kind!r}")
            version = header.get("schema_version")
            if type(version) is not int or version not in versions:
                raise FormatError(
                    path,
                    None,
                    f"schema version {version!r}",
                    "version " + " or ".join(str(v) for v in sorted(versions, reverse=True)),
                )
            names = versions[version]
            missing = [n for n in names if n not in data.files]
            if missing:
                raise FormatError(path, None, f"missing array(s) {', '.join(missing)}", f"arrays {', '.join(names)}")
            return header, {n: np.array(data[n]) for n in names}
    except FileNotFoundError:
        raise FormatError(path, None, "no such file") from None
    except IsADirectoryError:
        raise FormatError(path, None, "is a folder", expected) from None
    except json.JSONDecodeError as exc:
        raise FormatError(path, None, f"the header is not JSON ({exc.msg})", expected) from None
    except (ValueError, OSError, EOFError, zipfile.BadZipFile, zlib.error, KeyError) as exc:
        raise FormatError(path, None, f"not {what}: {_npz_failure(exc)}", expected) from None


def _npz_failure(exc: Exception) -> str:
    """What is wrong, in our words (numpy's messages give advice about allow_pickle)."""
    text = str(exc)
    if "allow_pickle" in text or "Object arrays" in text:
        return "it holds Python objects (pickled arrays), which k2p does not load"
    if isinstance(exc, (zipfile.BadZipFile, EOFError, zlib.error)) or "zip" in text.lower():
        return "not a complete .npz archive (truncated or corrupt)"
    if isinstance(exc, PermissionError):
        return "cannot read it (permission denied)"
    return f"unreadable ({type(exc).__name__})"
