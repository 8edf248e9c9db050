"""Kick sources: a path on the command line -> (name, policy factory). The one place that
knows which kinds of file can kick; checkpoint and ONNX kinds plug in here.

A factory makes a fresh Policy each call (evaluation builds one per worker thread).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from k2p.motion.errors import FormatError
from k2p.motion.keyframe import KeyframeMotion
from k2p.motion.player import KeyframePlayer
from k2p.motion.policy import Policy

PolicyFactory = Callable[[], Policy]


def keyframe_source(motion: KeyframeMotion) -> PolicyFactory:
    """Factory of players for one motion."""
    return lambda: KeyframePlayer(motion)


def load_source(
    path: str | Path,
    robot_type: int | None = None,
    *,
    params: tuple[str | Path, ...] = (),
    skill: str | None = None,
    strict: bool = False,
) -> tuple[str, PolicyFactory, int]:
    """(name, make_policy, robot_type) for a kick source file. Keyframe files of every format
    ``k2p.motion.formats`` reads are played by the KeyframePlayer (``params``/``skill``: UT
    parameter files and skill name, ``strict``: out-of-range targets are an error, as in
    ``load_motion``)."""
    path = Path(path)
    if not path.exists():
        raise FormatError(path, None, "no such file", "a keyframe file")
    if path.suffix.lower() == ".pt":  # a fine-tuned kick (k2p finetune)?
        from k2p.finetune.checkpoint import is_finetune_checkpoint

        if is_finetune_checkpoint(path):
            from k2p.finetune.policy import finetune_source

            return finetune_source(path, robot_type)
    if path.suffix.lower() in (".pt", ".onnx"):  # a clone (k2p clone / k2p export)
        from k2p.imitation.policy import clone_source

        return clone_source(path, robot_type)
    from k2p.motion.formats import load_motion

    motion = load_motion(path, robot_type=robot_type, params=tuple(params), skill=skill, strict=strict)
    return (motion.name or path.name), keyframe_source(motion), motion.robot_type
