"""Kick sources: a file -> a ``KickSource`` (name, policy factory, robot type). The one place
that knows which kinds of file can kick.

Keyframe files of every format ``k2p.motion.formats`` reads are the kind this package owns.
Other packages register their kinds by file suffix with ``register_kind`` when they are
imported (``k2p.imitation.sources``: clone checkpoints ``.pt`` and ONNX files). This module
only lists, in ``PROVIDERS``, the modules that register kinds, and imports them the first time
a kind is looked up; they import nothing heavy themselves (their loaders import torch when they
run), so evaluating a keyframe file never imports torch.

A factory makes a fresh Policy each call (evaluation builds one per worker thread).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .errors import FormatError
from .joints import RobotId, actuation_kind
from .keyframe import KeyframeMotion
from .player import KeyframePlayer
from .policy import Policy

PolicyFactory = Callable[[], Policy]


@dataclass(frozen=True)
class SourceOptions:
    """How to read a source file: keyframe format (None: detected), body type (None: the
    file's), UT parameter files and skill, strict joint ranges (see ``load_motion``)."""

    fmt: str | None = None
    robot_type: int | None = None
    params: tuple[Path, ...] = ()
    skill: str | None = None
    strict: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "params", tuple(Path(p) for p in self.params))


@dataclass(frozen=True)
class KickSource:
    """Something that can kick, read from a file."""

    name: str
    make_policy: PolicyFactory
    robot_type: RobotId
    kind: str = "keyframes"


Loader = Callable[[Path, SourceOptions], KickSource]
Describer = Callable[[Path], dict]


@dataclass(frozen=True)
class SourceKind:
    """A kind of kick-source file: its name, suffixes, loader and (optionally) ``k2p info``."""

    name: str
    suffixes: tuple[str, ...]
    load: Loader
    describe: Describer | None = None
    claims: Callable[[Path], bool] | None = None
    """For a suffix several kinds share (``.pt``: clones and fine-tuned kicks): does this file
    belong to this kind (it reads the file)? Kinds that can claim are asked first; the kind
    without ``claims`` takes the rest."""


_KINDS: dict[str, SourceKind] = {}
PROVIDERS: tuple[str, ...] = ("k2p.imitation.sources", "k2p.finetune.sources")
"""Modules that register kinds when imported (see the module docstring); a missing one (a
package not installed) is skipped."""
_providers_loaded: list[bool] = []


def register_kind(kind: SourceKind) -> None:
    """Add a kind; a suffix belongs to one kind only, unless all but one of its kinds claim
    their files by content (``SourceKind.claims``)."""
    for suffix in kind.suffixes:
        owner = next(
            (
                k.name
                for k in _KINDS.values()
                if suffix in k.suffixes and k.name != kind.name and k.claims is None and kind.claims is None
            ),
            None,
        )
        if owner is not None:
            raise ValueError(f"suffix {suffix} is already the kind {owner!r}")
    _KINDS[kind.name] = kind


def kind_for(path: str | Path) -> SourceKind | None:
    """The registered kind of a file by its suffix (providers imported on demand); None for a
    keyframe file."""
    path = Path(path)
    suffix = path.suffix.lower()
    candidates = [k for k in kinds() if suffix in k.suffixes]
    claimed = next((k for k in candidates if k.claims is not None and path.is_file() and k.claims(path)), None)
    return claimed or next((k for k in candidates if k.claims is None), None)


def kinds() -> tuple[SourceKind, ...]:
    """Every registered kind (the providers imported first)."""
    if not _providers_loaded:
        for module in PROVIDERS:
            try:
                importlib.import_module(module)
            except ModuleNotFoundError as exc:
                if exc.name is None or not module.startswith(exc.name):
                    raise
        _providers_loaded.append(True)
    return tuple(_KINDS.values())


def refuse_keyframe_options(path: Path, options: SourceOptions, what: str, expected: str) -> None:
    """A kind that is not a keyframe file takes no --params, --skill or --from: say so, naming
    ``what`` the file is and the ``expected`` use."""
    if options.params or options.skill or options.fmt:
        raise FormatError(path, None, f"--params, --skill and --from apply to keyframe files, not to {what}", expected)


def keyframe_source(motion: KeyframeMotion) -> PolicyFactory:
    """Factory of players for one motion: the KeyframePlayer (velocity commands), or the
    PDKeyframePlayer for a robot whose server takes PD commands (the T1)."""
    if actuation_kind(motion.robot_type) == "pd":
        from .pd_player import PDKeyframePlayer

        return lambda: PDKeyframePlayer(motion)
    return lambda: KeyframePlayer(motion)


def load_keyframes(path: str | Path, options: SourceOptions = SourceOptions()) -> KeyframeMotion:
    """The keyframe motion of a file of any format ``load_motion`` reads, under ``options``."""
    from .formats import load_motion

    return load_motion(
        path,
        fmt=options.fmt,
        robot_type=options.robot_type,
        params=options.params,
        skill=options.skill,
        strict=options.strict,
    )


RUN_CHECKPOINT = "checkpoint.pt"
"""The checkpoint a ``k2p finetune`` run folder holds (``finetune.runner.CHECKPOINT``)."""


def load_source(path: str | Path, options: SourceOptions = SourceOptions()) -> KickSource:
    """The kick source in a file: a registered kind by suffix, else a keyframe file of any
    format ``load_motion`` reads (played by the KeyframePlayer). A ``k2p finetune`` run folder
    stands for its ``checkpoint.pt``."""
    path = Path(path)
    if path.is_dir():
        if (path / RUN_CHECKPOINT).is_file():
            return load_source(path / RUN_CHECKPOINT, options)
        raise FormatError(path, None, f"is a folder without a {RUN_CHECKPOINT}", "a kick source file or a run folder")
    if not path.exists():
        raise FormatError(path, None, "no such file", "a kick source file")
    kind = kind_for(path)
    if kind is not None:
        return kind.load(path, options)
    motion = load_keyframes(path, options)
    return KickSource(motion.name or path.name, keyframe_source(motion), motion.robot_type)
