"""Keyframe file formats: one module per format behind one registry (``registry.FORMATS``).

``load_motion`` reads any registered format into a ``KeyframeMotion`` (radians, raw SimSpark
signs, canonical joint ids); ``save_motion`` writes native ``.kf.toml``, UT ``.skl`` or FC
Portugal ``.xml``. See docs/formats.md for every format's conventions and assumptions.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import FormatError
from ..fileio import write_atomic
from ..keyframe import KeyframeMotion
from .common import MAX_FILE_BYTES, ChoiceNote, ClipWarning, FormatSpec, FormatWarning, ReadOptions, WriteOptions
from .mirror import mirror_motion
from .registry import FORMATS, detect_format, format_for_output, get_format, resolve_format

__all__ = [
    "FORMATS",
    "ChoiceNote",
    "ClipWarning",
    "FormatSpec",
    "FormatWarning",
    "ReadOptions",
    "WriteOptions",
    "detect_format",
    "format_for_output",
    "format_of",
    "get_format",
    "load_motion",
    "mirror_motion",
    "read_bytes",
    "save_motion",
]


def read_bytes(path: str | Path) -> bytes:
    """A file's bytes, or a FormatError naming it (missing, a folder, too large)."""
    path = Path(path)
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise FormatError(path, None, "the file is larger than 16 MiB", "a keyframe file")
        return path.read_bytes()
    except FileNotFoundError:
        raise FormatError(path, None, "no such file") from None
    except IsADirectoryError:
        raise FormatError(path, None, "is a folder", "a file") from None
    except OSError as exc:
        raise FormatError(path, None, f"cannot read it ({exc.strerror})") from None


def load_motion(
    path: str | Path,
    *,
    fmt: str | None = None,
    robot_type: int | None = None,
    params: tuple[str | Path, ...] | list[str | Path] = (),
    skill: str | None = None,
    strict: bool = False,
) -> KeyframeMotion:
    """Read a keyframe file of any registered format.

    ``fmt`` names the format (else from extension and content); ``robot_type`` overrides what
    the file (or its name) says; ``params`` are UT parameter files applied in order; ``skill``
    picks a UT skill; ``strict`` makes targets outside the joint range an error instead of a
    clip with a ``ClipWarning``. Bad input raises ``FormatError`` naming file and line.
    """
    path = Path(path)
    data = read_bytes(path)
    opts = ReadOptions(robot_type=robot_type, params=tuple(Path(p) for p in params), skill=skill, strict=strict)
    spec = format_of(path, data, fmt, opts)
    if not spec.uses_params and (opts.params or opts.skill):
        raise FormatError(
            path,
            None,
            f"parameter files and skills apply to UT .skl files, not to {spec.name}",
            "no --params/--skill for this format",
        )
    return spec.read(data, path, opts)


def format_of(path: Path, data: bytes, fmt: str | None = None, opts: ReadOptions | None = None) -> FormatSpec:
    """The format ``fmt`` names, else the one extension and content say (``resolve_format``:
    an ambiguity is settled by which candidate reads the file)."""
    opts = ReadOptions() if opts is None else opts
    if fmt is not None:
        return get_format(fmt)
    return resolve_format(path, data, lambda spec: spec.read(data, path, opts))


def save_motion(
    motion: KeyframeMotion,
    path: str | Path,
    *,
    fmt: str | None = None,
    angle_unit: str | None = None,
    params_path: str | Path | None = None,
) -> list[Path]:
    """Write ``motion`` (format from ``fmt`` or the extension), atomically; returns the files
    written (a UT skill with ``params_path`` also writes its parameter file)."""
    path = Path(path)
    spec = format_for_output(path, fmt)
    opts = WriteOptions(angle_unit=angle_unit, params_path=Path(params_path) if params_path else None)
    assert spec.write is not None  # format_for_output only returns formats with a writer
    files = spec.write(motion, path, opts)
    for out, text in files.items():
        write_atomic(out, text)
    return list(files)
