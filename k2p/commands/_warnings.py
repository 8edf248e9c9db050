"""Collecting the warnings a reader or writer raises, to print them once, briefly."""

from __future__ import annotations

import sys
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TypeVar

T = TypeVar("T")


@contextmanager
def collected() -> Iterator[list[warnings.WarningMessage]]:
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        yield record


def call_collecting(fn: Callable[[], T]) -> tuple[T, list[warnings.WarningMessage]]:
    with collected() as record:
        value = fn()
    return value, list(record)


def print_warnings(command: str, record: list[warnings.WarningMessage], limit: int = 8) -> None:
    """Each distinct warning once (``ChoiceNote``s, which say what was picked, as notes)."""
    from k2p.motion.formats import ChoiceNote

    notes = dict.fromkeys(str(w.message) for w in record if isinstance(w.message, ChoiceNote))
    for text in notes:
        print(f"k2p {command}: note: {text}", file=sys.stderr)
    seen: list[str] = []
    for w in record:
        text = str(w.message)
        if text not in seen and not isinstance(w.message, ChoiceNote):
            seen.append(text)
    for text in seen[:limit]:
        print(f"k2p {command}: warning: {text}", file=sys.stderr)
    if len(seen) > limit:
        print(f"k2p {command}: warning: ... and {len(seen) - limit} more", file=sys.stderr)
