"""S-expressions of the SimSpark monitor protocol: one message (one log line) -> nested lists.

A message is a few top-level lists in a row, e.g. ``((time 0.2)) (RDS 0 1) ((nd) (nd (SLT ...)))``.
Atoms stay strings (numbers are converted by whoever knows what they mean); lists are Python
lists. Text outside any list is ignored, as RoboViz does, except that a stray ``)`` or an
unclosed ``(`` is an error: a truncated line must not pass for a shorter message.
"""

from __future__ import annotations

import re

Expr = list  # a list of str | Expr

_TOKEN = re.compile(r"[()]|[^\s()]+")


class SexpError(ValueError):
    """A malformed message; ``column`` is 1-based."""

    def __init__(self, column: int, message: str) -> None:
        self.column = column
        super().__init__(f"column {column}: {message}")


def parse_message(text: str) -> list[Expr]:
    """The top-level lists of one message; atoms outside lists are dropped."""
    top: list[Expr] = []
    stack: list[Expr] = []
    current: Expr | None = None
    for m in _TOKEN.finditer(text):
        tok = m.group()
        if tok == "(":
            new: Expr = []
            if current is None:
                top.append(new)
            else:
                current.append(new)
                stack.append(current)
            current = new
        elif tok == ")":
            if current is None:
                raise SexpError(m.start() + 1, "')' without a matching '('")
            current = stack.pop() if stack else None
        elif current is not None:
            current.append(tok)
    if current is not None:
        raise SexpError(len(text) + 1, f"{len(stack) + 1} list(s) not closed (truncated line?)")
    return top
