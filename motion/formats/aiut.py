"""AIUT3D motion-editor files (``.txt``, keyframe-formats.md §5): per line a time in ms and 24
raw angles (RoboNewbie order, then llj7 rlj7). The AIUT runtime turns each line into a UT state
(``settar`` of all joints, ``wait ms/1000``) run by UT's P-control: execution ``pcontrol``,
durations in whole cycles as UT waits. Toes are dropped on types other than 4."""

from __future__ import annotations

from pathlib import Path

from ..keyframe import Execution
from .aliases import AIUT_COLUMNS
from .columns import Layout, read_columns, sniff_rows
from .common import FormatSpec, ReadOptions

LAYOUT = Layout("aiut", AIUT_COLUMNS, 0.001, Execution.PCONTROL, ut_waits=True)


def read(data: bytes, path: Path, opts: ReadOptions):
    return read_columns(data, path, opts, LAYOUT)


def sniff(data: bytes) -> bool:
    return sniff_rows(data, 25) is not None


SPEC = FormatSpec("aiut", "AIUT3D motion editor (ms + 24 angles with toes)", (".txt",), read, sniff=sniff)
