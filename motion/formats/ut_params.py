"""UT Austin Villa parameter files and ``$name`` substitution (keyframe-formats.md §1.2).

One ``key<TAB>value`` per line: the key is the text up to the first TAB, the value the rest of
the line, kept as a raw string. ``#`` lines, empty lines and ``/*`` ... ``*/`` blocks are
skipped; lines without a TAB are ignored (as UT's LoadParams does). Later files override.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from pathlib import Path

from ..errors import FormatError
from .common import decode_text

_PARAM = re.compile(r"\$([A-Za-z0-9_]+)")


def parse_params(text: str) -> dict[str, str]:
    values: dict[str, str] = {}
    in_block = False
    for line in text.splitlines():
        if in_block:
            in_block = line.rstrip("\r") != "*/"
            continue
        if line.startswith("/*"):
            in_block = True
            continue
        if not line or line.startswith("#") or "\t" not in line:
            continue
        key, value = line.split("\t", 1)
        values[key] = value.rstrip("\r")
    return values


def load_params(paths: Sequence[Path]) -> dict[str, str]:
    from . import read_bytes

    values: dict[str, str] = {}
    for path in paths:
        values.update(parse_params(decode_text(read_bytes(path), Path(path))))
    return values


def substitute(text: str, params: Mapping[str, str], path: Path, param_files: Sequence[Path]) -> str:
    """Replace each ``$name`` by its raw value string (one pass, like UT's preprocessing)."""

    def repl(m: re.Match) -> str:
        name = m.group(1)
        if name not in params:
            line = text.count("\n", 0, m.start()) + 1
            files = ", ".join(p.name for p in param_files) or "none given"
            raise FormatError(path, line, f"missing parameter {name} (parameter files: {files})",
                              "a value for it in a --params file")
        value = params[name]
        if "\n" in value:  # never from parse_params; keeps line numbers right
            value = value.replace("\n", " ")
        return value

    return _PARAM.sub(repl, text)
