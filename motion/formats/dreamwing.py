"""DreamWing3D / Apollo3D motions (``.txt``, keyframe-formats.md §6): per line a duration in
seconds and 22 angles for FCP ids 2..23 (legs, arms, toes; no head) in FCP's sign convention.
Execution ``reach`` (DreamWing runs them through FCP's slot engine). Toe columns are zero for
types other than 4 and are dropped there (a warning if one is not zero); the robot type comes
from ``_tN`` in the file name, else 0."""

from __future__ import annotations

from pathlib import Path

from ..keyframe import Execution
from .aliases import DREAMWING_COLUMNS
from .columns import Layout, read_columns, sniff_rows
from .common import FormatSpec, ReadOptions

LAYOUT = Layout("dreamwing", DREAMWING_COLUMNS, 1.0, Execution.REACH, fcp_signs=True)


def read(data: bytes, path: Path, opts: ReadOptions):
    return read_columns(data, path, opts, LAYOUT)


def sniff(data: bytes) -> bool:
    times = sniff_rows(data, 23)
    return times is not None and all(0 < float(t) <= 60 for t in times) and any("." in t for t in times)


SPEC = FormatSpec(
    "dreamwing", "DreamWing3D/Apollo3D motion (s + 22 angles, FCP order and signs)", (".txt",), read, sniff=sniff
)
