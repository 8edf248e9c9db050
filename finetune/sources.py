"""The kick-source kind this package owns (``k2p.motion.sources``): fine-tuned kicks (``.pt``
checkpoints of ``k2p finetune``), played by ``FinetunedPolicy``. They share the ``.pt`` suffix
with clone checkpoints and claim their files by the checkpoint's kind. Importing this module
registers the kind; torch is imported when a file is read."""

from __future__ import annotations

from pathlib import Path

from k2p.motion.sources import KickSource, SourceKind, SourceOptions, refuse_keyframe_options, register_kind


def _claims(path: Path) -> bool:
    from .checkpoint import is_finetune_checkpoint

    return is_finetune_checkpoint(path)


def _load(path: Path, options: SourceOptions) -> KickSource:
    from .policy import finetune_source

    refuse_keyframe_options(
        path, options, "a fine-tuned kick", "no --params/--skill/--from with a k2p finetune checkpoint"
    )
    name, make_policy, robot_type = finetune_source(path, options.robot_type)
    return KickSource(name, make_policy, robot_type, kind="finetuned")


register_kind(SourceKind("finetuned", (".pt",), _load, claims=_claims))
