"""The kick-source kinds this package owns (``k2p.motion.sources``): clone checkpoints (``.pt``,
from ``k2p clone``) and exported ONNX files (``.onnx``, from ``k2p export``), both played by
``ClonePolicy``. Importing this module registers them; it imports nothing heavy (torch and
onnxruntime are imported when a file is loaded)."""

from __future__ import annotations

from pathlib import Path

from k2p.motion.errors import ConfigError, FormatError
from k2p.motion.sources import KickSource, SourceKind, SourceOptions, kind_for, refuse_keyframe_options, register_kind


def _checkpoint_net(path: Path):
    from .checkpoint import load_checkpoint
    from .policy import torch_evaluator

    clone = load_checkpoint(path)
    return clone.config, torch_evaluator(clone.net)


def _onnx_net(path: Path):
    from .onnx_export import onnx_config
    from .policy import onnx_evaluator

    return onnx_config(path), onnx_evaluator(path)


_NETS = {"checkpoint": _checkpoint_net, "onnx": _onnx_net}


def clone_net(path: str | Path):
    """(CloneConfig, evaluator) of a clone file of any kind this package registers."""
    path = Path(path)
    kind = kind_for(path)
    if kind is None or kind.name not in _NETS:
        raise FormatError(path, None, "not a clone file", "a .pt checkpoint (k2p clone) or an .onnx file (k2p export)")
    if not path.is_file():
        raise FormatError(
            path,
            None,
            "is a folder" if path.is_dir() else "no such file",
            f"a {kind.name} file ({'/'.join(kind.suffixes)})",
        )
    return _NETS[kind.name](path)


def _load(path: Path, options: SourceOptions) -> KickSource:
    from .policy import ClonePolicy

    refuse_keyframe_options(path, options, "a clone", "no --params/--skill/--from with a .pt or .onnx source")
    config, evaluate = clone_net(path)
    if options.robot_type is not None and options.robot_type != config.robot_type:
        raise ConfigError(f"{path} is a clone for robot type {config.robot_type}, not type {options.robot_type}")
    return KickSource(
        path.name, lambda: ClonePolicy(config, evaluate, name=path.name), config.robot_type, kind=kind_for(path).name
    )


def _describe_checkpoint(path: Path) -> dict:
    from .checkpoint import describe_checkpoint

    return describe_checkpoint(path)


def _describe_onnx(path: Path) -> dict:
    from .onnx_export import describe_onnx

    return describe_onnx(path)


register_kind(SourceKind("checkpoint", (".pt",), _load, _describe_checkpoint))
register_kind(SourceKind("onnx", (".onnx",), _load, _describe_onnx))
