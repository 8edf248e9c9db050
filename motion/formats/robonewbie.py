"""RoboNewbie keyframes (``.txt``, keyframe-formats.md §4): per line a transition time in ms
and 22 absolute angles in degrees, raw SimSpark signs, RobotConsts order (``aliases.ROBONEWBIE_COLUMNS``);
``//`` lines are comments. Execution ``linear``: a linear move from the current pose over the
frame's ms (RoboNewbie's ms/20 − 1 cycles is the player's business)."""

from __future__ import annotations

from pathlib import Path

from ..keyframe import Execution
from .aliases import ROBONEWBIE_COLUMNS
from .columns import Layout, read_columns, sniff_rows
from .common import FormatSpec, ReadOptions

LAYOUT = Layout("robonewbie", ROBONEWBIE_COLUMNS, 0.001, Execution.LINEAR, comment_prefix="//")


def read(data: bytes, path: Path, opts: ReadOptions):
    return read_columns(data, path, opts, LAYOUT)


def sniff(data: bytes) -> bool:
    times = sniff_rows(data, 23, "//")
    return times is not None and all(t.isdigit() and int(t) >= 10 for t in times)


SPEC = FormatSpec("robonewbie", "RoboNewbie keyframes (ms + 22 angles)", (".txt",), read, sniff=sniff)
