"""The format registry: name -> reader, writer, extensions, content sniffer; format detection."""

from __future__ import annotations

import re
import warnings
from collections.abc import Callable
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


class AmbiguousFormat(FormatError):
    """Extension and content fit several formats (``candidates``); ``resolve_format`` then tries
    them."""

    def __init__(self, path: Path, candidates: tuple[FormatSpec, ...]) -> None:
        self.candidates = candidates
        names = ", ".join(s.name for s in candidates)
        super().__init__(path, None, f"the format is ambiguous (could be: {names})", "--from FORMAT naming one of them")


def _looks_like_ut_params(data: bytes) -> bool:
    text = data[:65536].decode("utf-8", "replace")
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith(("#", "/*", "*"))]
    tabbed = [ln for ln in lines if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*\t.*", ln)]
    return bool(lines) and len(tabbed) >= 0.8 * len(lines)


def resolve_format(path: Path, data: bytes, read: Callable[[FormatSpec], object]) -> FormatSpec:
    """The format of a file: ``detect_format``'s, or, when that is ambiguous, the one candidate
    whose reader (``read(spec)``) takes the file. If none takes it, the error of the candidate
    that read furthest (named in the message) is raised: that names the real line at fault."""
    try:
        return detect_format(path, data)
    except AmbiguousFormat as exc:
        candidates = exc.candidates
        ambiguous = exc
    good: list[FormatSpec] = []
    errors: list[tuple[FormatSpec, FormatError]] = []
    for spec in candidates:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                read(spec)
            good.append(spec)
        except FormatError as err:
            errors.append((spec, err))
    if len(good) == 1:
        return good[0]
    if good:
        raise ambiguous
    furthest = max(e.line or 0 for _, e in errors)
    tied = [(s, e) for s, e in errors if (e.line or 0) == furthest]
    if len(tied) > 1 and furthest:  # the file without the bad line tells which format it is
        rest = b"\n".join(ln for i, ln in enumerate(data.split(b"\n"), 1) if i != furthest)
        tied = [(s, e) for s, e in tied if s.sniff is not None and s.sniff(rest)] or tied
    spec, culprit = tied[0]
    others = " or ".join(s.name for s in candidates if s is not spec)
    raise FormatError(
        culprit.path,
        culprit.line,
        f"{culprit.message} (read as {spec.description}; not a {others} file either; --from names the format)",
        culprit.expected,
    ) from None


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
    if data is not None and _looks_like_ut_params(data):
        raise FormatError(
            path,
            None,
            "this is a UT parameter file (name<TAB>value lines), not a motion",
            "a skill file (.skl) with this file in --params",
        )
    if candidates or data is not None and len(pool) < len(FORMATS):
        raise AmbiguousFormat(path, tuple(pool))
    raise FormatError(
        path,
        None,
        "the format is not recognised from the file name or content",
        f"--from FORMAT, one of {', '.join(FORMATS)}",
    )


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
        raise ConfigError(
            f"format {spec.name!r} can be read but not written; writable: {', '.join(writable_formats())}"
        )
    return spec
