"""Streaming reader of SimSpark monitor logs: one message per line, plain, gzip or bzip2.

`read_messages(path)` yields one `LogMessage` per non-empty line and holds only that line in
memory, whatever the log's length. It accepts what the server's MonitorLogger writes
(``sparkmonitor.log``), what RoboViz records (draw commands in front of a message as
``[b0, b1, ...]`` groups are skipped) and the same compressed with gzip or bzip2 (recognised by
their magic bytes, not by the name). Format: reference/simspark-logs.md §1-2.
"""

from __future__ import annotations

import bz2
import gzip
import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, cast

from ..errors import FormatError, ServerError
from ..simspark.wire import Sexp, parse_sexp

Expr = list  # a list of atoms (str) and lists

_DRAW_PREFIX = re.compile(r"^\s*(\[[-0-9,\s]*\]\s*)+")
EXPECTED = "a SimSpark monitor message: (game state)(RSG|RDS major minor)(scene nodes)"


@dataclass(frozen=True)
class LogMessage:
    """One message: its game-state predicates, the scene kind and the scene's node list.

    ``kind`` is ``"RSG"`` (full scene), ``"RDS"`` (changes since the last message) or ``None``
    (game state only, no active scene). ``state`` maps each predicate name to its arguments.
    """

    line: int
    state: dict[str, list[Any]]
    kind: str | None
    nodes: list[Expr]


def open_log(path: str | Path) -> IO[bytes]:
    """The log as a binary stream, decompressed if it starts with a gzip or bzip2 header."""
    path = Path(path)
    try:
        with open(path, "rb") as f:
            magic = f.read(3)
    except FileNotFoundError:
        raise FormatError(path, None, "no such file", "a SimSpark monitor log") from None
    except OSError as exc:
        raise FormatError(path, None, f"cannot read ({exc.strerror})", "a SimSpark monitor log") from None
    if magic[:2] == b"\x1f\x8b":
        return cast(IO[bytes], gzip.open(path, "rb"))  # a GzipFile is a binary file object
    if magic == b"BZh":
        return bz2.open(path, "rb")
    return open(path, "rb")


def read_messages(path: str | Path) -> Iterator[LogMessage]:
    """Every message of the log, in order; FormatError names the file and line of bad input."""
    for number, text in read_lines(path):
        yield parse_line(text, path, number)


def read_lines(path: str | Path) -> Iterator[tuple[int, str]]:
    """(line number, text) of every non-empty line, one at a time."""
    path = Path(path)
    with open_log(path) as stream:
        number = 0
        while True:
            try:
                raw = stream.readline()
            except (OSError, EOFError, ValueError) as exc:  # damaged compressed stream
                raise FormatError(path, number + 1, f"cannot decompress ({exc})", EXPECTED) from None
            if not raw:
                return
            number += 1
            text = raw.decode("ascii", errors="replace")
            if text.strip():
                yield number, text


def parse_line(text: str, path: str | Path = "<input>", line: int = 1) -> LogMessage:
    """One line of a log as a LogMessage (FormatError on anything else)."""
    if "\ufffd" in text:
        raise FormatError(path, line, "non-ASCII bytes", EXPECTED)
    text = _DRAW_PREFIX.sub("", text)
    try:
        # atoms outside lists are ignored, as RoboViz does
        exprs: list[Sexp] = [e for e in parse_sexp(text, "log line") if isinstance(e, list)]
    except ServerError as exc:
        problem = "a list is not closed (truncated line?)" if "unclosed" in str(exc) else "a ')' without its '('"
        raise FormatError(path, line, problem, EXPECTED) from None
    first = exprs[0] if exprs else None
    if first and (first[0] == "RSMP" or (isinstance(first[0], list) and first[0][:1] == ["RSMP"])):
        raise FormatError(path, line, "an RCSSServerMJ (RSMP) message, not SimSpark's RSG/RDS", EXPECTED)
    if not exprs or not all(isinstance(e, list) for e in exprs[0]):
        raise FormatError(path, line, "no game-state list at the start", EXPECTED)
    state = {str(p[0]): p[1:] for p in exprs[0] if isinstance(p, list) and p and isinstance(p[0], str)}
    if len(exprs) == 1:
        return LogMessage(line, state, None, [])
    head = exprs[1]
    if len(exprs) != 3 or not isinstance(head, list) or len(head) < 1 or head[0] not in ("RSG", "RDS"):
        raise FormatError(
            path,
            line,
            f"scene header {_short(head) if isinstance(head, list) else head!r} (with {len(exprs)} top-level lists)",
            EXPECTED,
        )
    if not isinstance(exprs[2], list):
        raise FormatError(path, line, f"scene {exprs[2]!r} is not a list of nodes", EXPECTED)
    return LogMessage(line, state, str(head[0]), cast(list[Expr], exprs[2]))  # the scene's node list


def _short(expr: Expr) -> str:
    atoms = [a for a in expr[:4] if isinstance(a, str)]
    return "(" + " ".join(atoms) + (" ...)" if len(expr) > len(atoms) else ")")
