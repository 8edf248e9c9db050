"""UT skill-language tokens: identifiers and arithmetic values, parsed by hand (never eval).

VALUE := expression of + - * / ( ), unary +/-, unsigned reals (``4-15`` = -11, ``--84.2`` =
84.2). Whitespace and ``#`` line comments are skipped anywhere, so ``EFF_RA3-87.5`` is the id
``EFF_RA3`` followed by the value -87.5 (skillparser.h).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from pathlib import Path

from ..errors import FormatError

_ID = re.compile(r"[A-Za-z0-9_]+")
_REAL = re.compile(r"(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
MAX_DEPTH = 64


class Scanner:
    """A cursor over skill text with line numbers."""

    def __init__(self, text: str, path: Path, substitutions: Sequence = ()) -> None:
        self.text = text
        self.path = path
        self.pos = 0
        self.substitutions = tuple(substitutions)
        """``ut_params.Substitution``s: spans of the text that came from parameter files."""

    def line(self, pos: int | None = None) -> int:
        return self.text.count("\n", 0, self.pos if pos is None else pos) + 1

    def error(self, message: str, expected: str | None = None, pos: int | None = None) -> FormatError:
        """An error at ``pos``; inside a substituted value it names the parameter, its file and
        line (where the fault is), and the skill line that uses it."""
        at = self.pos if pos is None else pos
        for sub in self.substitutions:
            if sub.start <= at < max(sub.end, sub.start + 1) and sub.param.line:
                return FormatError(
                    sub.param.path,
                    sub.param.line,
                    f"parameter {sub.name} = {sub.param.value.strip()[:40]!r}: {message} "
                    f"(used at {self.path}:{self.line(sub.start)})",
                    expected,
                )
        return FormatError(self.path, self.line(pos), message, expected)

    def skip(self) -> None:
        text, n = self.text, len(self.text)
        while self.pos < n:
            c = text[self.pos]
            if c.isspace():
                self.pos += 1
            elif c == "#":
                end = text.find("\n", self.pos)
                self.pos = n if end < 0 else end
            else:
                return

    def mark(self) -> int:
        """The position of the next token (after whitespace and comments)."""
        self.skip()
        return self.pos

    def at_end(self) -> bool:
        self.skip()
        return self.pos >= len(self.text)

    def ident(self, expected: str) -> str:
        self.skip()
        m = _ID.match(self.text, self.pos)
        if not m:
            raise self.error(f"found {self._here()}", expected)
        self.pos = m.end()
        return m.group(0)

    def _here(self) -> str:
        if self.pos >= len(self.text):
            return "the end of the file"
        return repr(self.text[self.pos : self.pos + 12].split("\n")[0])

    def value(self) -> float:
        start = self.pos
        v = self._expr(0)
        if not math.isfinite(v):
            raise self.error(f"value is {v!r}, not a finite number", "a finite value", pos=start)
        return v

    def _expr(self, depth: int) -> float:
        v = self._term(depth)
        while True:
            self.skip()
            c = self.text[self.pos : self.pos + 1]
            if c not in ("+", "-"):
                return v
            self.pos += 1
            w = self._term(depth)
            v = v + w if c == "+" else v - w

    def _term(self, depth: int) -> float:
        v = self._factor(depth)
        while True:
            self.skip()
            c = self.text[self.pos : self.pos + 1]
            if c not in ("*", "/"):
                return v
            op_pos = self.pos
            self.pos += 1
            w = self._factor(depth)
            if c == "*":
                v = v * w
            else:
                if w == 0:
                    raise self.error("division by zero", "a non-zero divisor", pos=op_pos)
                v = v / w

    def _factor(self, depth: int) -> float:
        if depth > MAX_DEPTH:
            raise self.error(f"expression nested more than {MAX_DEPTH} deep", "a simpler expression")
        self.skip()
        c = self.text[self.pos : self.pos + 1]
        if c in ("+", "-"):
            self.pos += 1
            v = self._factor(depth + 1)
            return -v if c == "-" else v
        if c == "(":
            self.pos += 1
            v = self._expr(depth + 1)
            self.skip()
            if self.text[self.pos : self.pos + 1] != ")":
                raise self.error(f"found {self._here()}", "')' closing the expression")
            self.pos += 1
            return v
        m = _REAL.match(self.text, self.pos)
        if not m:
            raise self.error(f"found {self._here()}", "a number or an expression")
        self.pos = m.end()
        try:
            return float(m.group(0))
        except OverflowError:  # pragma: no cover - float() gives inf, never raises
            return math.inf
