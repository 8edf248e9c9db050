"""The format registry: name -> reader, writer, extensions, content sniffer; format detection."""

from __future__ import annotations

from pathlib import Path
from types import MappingProxyType

from ..errors import ConfigError, FormatError
from . import aiut, bhuman_mof, dreamwing, fcp, magma, native, robonewbie, runswift_pos, ut
from .common import FormatSpec

FORMATS: MappingProxyType[str, FormatSpec] = MappingProxyType(
    {
        spec.name: spec
        for spec in (
            native.SPEC,
            ut.SPEC,
            fcp.SPEC,
            robonewbie.SPEC,
            dreamwing.SPEC,
            aiut.SPEC,
            magma.SPEC,
            bhuman_mof.SPEC,
            runswift_pos.SPEC,
        )
    }
)
"""Every format by its ``--from``/``--to`` name, in a fixed order."""


UNSUPPORTED: MappingProxyType[str, str] = MappingProxyType(
    {
        ".kmc": "a B-Human KickEngine file: Cartesian Bezier paths of feet, arms and CoM that need the real "
        "Nao's IK and balance control, not joint keyframes",
    }
)
"""Known motion files no reader handles, by extension, with the reason."""


def get_format(name: str) -> FormatSpec:
    try:
        return FORMATS[name]
    except KeyError:
        raise ConfigError(f"format {name!r} is not known; valid: {', '.join(FORMATS)}") from None


def writable_formats() -> tuple[str, ...]:
    return tuple(n for n, s in FORMATS.items() if s.write is not None)


def _by_extension(path: Path) -> list[FormatSpec]:
    name = path.name.lower()
    best: list[FormatSpec] = []
    best_len = 0
    for spec in FORMATS.values():
        for ext in spec.extensions:
            if name.endswith(ext) and len(ext) >= best_len:
                if len(ext) > best_len:
                    best, best_len = [], len(ext)
                if spec not in best:
                    best.append(spec)
    return best


def detect_format(path: str | Path, data: bytes | None = None) -> FormatSpec:
    """The format of a file from its extension and content; an ambiguity is an error that
    lists the candidates."""
    path = Path(path)
    for ext, why in UNSUPPORTED.items():
        if path.name.lower().endswith(ext):
            raise FormatError(path, None, f"not supported: {why}", f"one of the formats {', '.join(FORMATS)}")
    candidates = _by_extension(path)
    if len(candidates) == 1:
        return candidates[0]
    pool = candidates or list(FORMATS.values())
    if data is not None:
        sniffed = [s for s in pool if s.sniff is not None and s.sniff(data)]
        if len(sniffed) == 1:
            return sniffed[0]
        if sniffed:
            pool = sniffed
    names = ", ".join(s.name for s in pool)
    if candidates or data is not None and len(pool) < len(FORMATS):
        raise FormatError(path, None, f"the format is ambiguous (could be: {names})", "--from FORMAT naming one of them")
    raise FormatError(path, None, "the format is not recognised from the file name or content",
                      f"--from FORMAT, one of {', '.join(FORMATS)}")


def format_for_output(path: str | Path, to: str | None = None) -> FormatSpec:
    """The writer for an output path: ``to`` if given, else from the extension."""
    if to is not None:
        spec = get_format(to)
    else:
        candidates = [s for s in _by_extension(Path(path)) if s.write is not None]
        if len(candidates) != 1:
            valid = ", ".join(f"{n} ({'/'.join(FORMATS[n].extensions)})" for n in writable_formats())
            what = "ambiguous" if candidates else "not known"
            raise ConfigError(f"output format of {path} is {what} from its extension; use --to, one of {valid}")
        spec = candidates[0]
    if spec.write is None:
        raise ConfigError(f"format {spec.name!r} can be read but not written; writable: {', '.join(writable_formats())}")
    return spec
