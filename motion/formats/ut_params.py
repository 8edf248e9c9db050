"""UT Austin Villa parameter files and ``$name`` substitution (keyframe-formats.md §1.2).

One ``key<TAB>value`` per line: the key is the text up to the first TAB, the value the rest of
the line, kept as a raw string. ``#`` lines, empty lines and ``/*`` ... ``*/`` blocks are
skipped; lines without a TAB are ignored (as UT's LoadParams does), but a file with content and
no parameter line at all (binary, obfuscated, another kind of file) is an error. Later files
override. A value that is not a valid skill-language value is reported at its parameter file's
line (``substitute_tracked`` remembers where every value went).
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import FormatError
from .common import FormatWarning, decode_text

_PARAM = re.compile(r"\$([A-Za-z0-9_]+)")


@dataclass(frozen=True)
class ParamValue:
    """A parameter's raw value string and where it was defined."""

    value: str
    path: Path
    line: int


def parse_params(text: str) -> dict[str, str]:
    return {k: v.value for k, v in _parse(text, Path("<params>")).items()}


def _parse(text: str, path: Path) -> dict[str, ParamValue]:
    values: dict[str, ParamValue] = {}
    in_block = False
    content = None
    for n, line in enumerate(text.splitlines(), 1):
        if in_block:
            in_block = line.rstrip("\r") != "*/"
            continue
        if line.startswith("/*"):
            in_block = True
            continue
        if not line.strip() or line.startswith("#"):
            continue
        content = content or n
        if "\t" not in line:
            continue
        key, value = line.split("\t", 1)
        values[key] = ParamValue(value.rstrip("\r"), path, n)
    if content is not None and not values:
        raise FormatError(
            path,
            content,
            "no parameter line in the file (it is not a UT parameter file, or not plain text)",
            "lines of name<TAB>value",
        )
    return values


def load_param_values(paths: Sequence[Path]) -> dict[str, ParamValue]:
    """Every parameter of the files, later files overriding, with where it was defined."""
    from . import read_bytes

    values: dict[str, ParamValue] = {}
    for path in paths:
        values.update(_parse(decode_text(read_bytes(path), Path(path)), Path(path)))
    return values


@dataclass(frozen=True)
class Substitution:
    """Where a ``$name`` was replaced: the span of its value in the substituted text."""

    start: int
    end: int
    name: str
    param: ParamValue


def substitute_tracked(
    text: str, params: Mapping[str, ParamValue], path: Path, param_files: Sequence[Path]
) -> tuple[str, list[Substitution]]:
    """Replace each ``$name`` by its raw value string (one pass, like UT's preprocessing), and
    say where each value went (so an error in a value can name its parameter
    file and line). ``-$name`` of a negative value is UT's ``--value`` = +value: a warning says so."""
    out: list[str] = []
    spans: list[Substitution] = []
    pos = length = 0
    for m in _PARAM.finditer(text):
        name = m.group(1)
        line = text.count("\n", 0, m.start()) + 1
        if name not in params:
            files = ", ".join(p.name for p in param_files) or "none given"
            raise FormatError(
                path, line, f"missing parameter {name} (parameter files: {files})", "a value for it in a --params file"
            )
        param = params[name]
        value = param.value.replace("\n", " ")  # never from the files; keeps line numbers right
        before = text[pos : m.start()]
        if text[: m.start()].rstrip().endswith("-") and value.lstrip().startswith("-"):
            where = f" ({param.path}:{param.line})" if param.line else ""
            warnings.warn(
                FormatWarning(
                    path,
                    line,
                    f"-${name} with {name} = {value.strip()}{where} reads as "
                    f"--{value.strip().lstrip('-')} = +{value.strip().lstrip('-')}, as UT's "
                    "parser reads it",
                ),
                stacklevel=3,
            )
        out.append(before)
        length += len(before)
        spans.append(Substitution(length, length + len(value), name, param))
        out.append(value)
        length += len(value)
        pos = m.end()
    out.append(text[pos:])
    return "".join(out), spans


def used_params(text: str) -> list[str]:
    """The ``$name`` parameters a skill file uses, sorted (``k2p tune`` searches them)."""
    return sorted(set(_PARAM.findall(text)))
