"""``k2p export clone.pt -o kick.onnx | kick.kf.toml [--to FORMAT]``: a clone for other runtimes."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from k2p.motion.errors import K2PError

from ._outputs import check_output

# ``--to`` also takes the extension of a format (the issue says ``--to skl`` / ``--to xml``).
_BY_EXTENSION = {"skl": "ut", "xml": "fcp", "toml": "k2p", "kf.toml": "k2p", "native": "k2p"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "checkpoint",
        type=Path,
        help="clone checkpoint (.pt, from `k2p clone`); with --to simspark-log a rollout (.npz)",
    )
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        required=True,
        help="output file: .onnx for ONNX, else a keyframe file (format from --to or the extension)",
    )
    parser.add_argument(
        "--to",
        metavar="FORMAT",
        default=None,
        help="format to write: k2p (kf.toml), ut (skl), fcp (xml) or onnx; default: from the "
        "extension; "
        "simspark-log: a rollout (.npz) as a SimSpark monitor log (docs/logs.md)",
    )
    parser.add_argument(
        "--log-step",
        type=float,
        default=0.02,
        metavar="S",
        help="--to simspark-log: seconds between log lines (default 0.02, every cycle)",
    )
    parser.add_argument("--name", default=None, help="motion name in the keyframe file (default: the output's stem)")
    parser.add_argument("--json", action="store_true", help="print what was written as JSON")


def run(args: argparse.Namespace) -> int:
    if args.to == "simspark-log":
        return _export_simspark_log(args)
    from k2p.finetune.checkpoint import is_finetune_checkpoint
    from k2p.imitation.checkpoint import load_checkpoint

    to_onnx = _to_onnx(args.output, args.to)
    if to_onnx:
        check_output(args.output, (".onnx",), "ONNX export")
    else:
        from k2p.motion.formats import format_for_output

        check_output(args.output, (), "keyframe file")
        format_for_output(args.output, _BY_EXTENSION.get(args.to, args.to) if args.to else None)
    if is_finetune_checkpoint(args.checkpoint):  # a fine-tuned kick (k2p finetune)
        info = _export_finetuned(args)
    else:
        clone = load_checkpoint(args.checkpoint)
        info = _export_onnx(clone, args) if to_onnx else _export_keyframes(clone, args)
    if args.json:
        print(json.dumps(info, indent=2))
    else:
        print(info["summary"])
    return 0


def _to_onnx(output: Path, to: str | None) -> bool:
    """ONNX when ``--to onnx`` or an ``.onnx`` output without ``--to``; a contradiction is refused."""
    onnx_name = output.suffix.lower() == ".onnx"
    if to is None:
        return onnx_name
    if to.lower() == "onnx":
        if not onnx_name:
            raise K2PError(f"{output}: --to onnx writes an .onnx file; name the output OUT.onnx")
        return True
    if onnx_name:
        raise K2PError(
            f"{output}: --to {to} writes a keyframe file, not .onnx; drop --to for ONNX or name the "
            "output for the keyframe format (.kf.toml, .skl, .xml)"
        )
    return False


def _export_onnx(clone, args) -> dict:
    from k2p.imitation.onnx_export import export_onnx

    export_onnx(clone.net, args.output, meta={"checkpoint": str(args.checkpoint), **clone.meta})
    size = args.output.stat().st_size
    return {
        "output": str(args.output),
        "kind": "onnx",
        "bytes": size,
        "inputs": clone.config.n_inputs,
        "outputs": clone.config.n_outputs,
        "summary": f"{args.output}: ONNX, input (batch, {clone.config.n_inputs}) -> output (batch, "
        f"{clone.config.n_outputs}), normalisation in the graph, {size} bytes, one file",
    }


def _export_finetuned(args) -> dict:
    """A fine-tuned kick (k2p finetune): ONNX of the actor, or its kick as 20 ms keyframes."""
    from k2p.finetune import export
    from k2p.finetune.checkpoint import load_checkpoint

    ckpt = load_checkpoint(args.checkpoint)
    if _to_onnx(args.output, args.to):
        export.export_onnx(ckpt, args.output)
        spec = ckpt.model.spec
        return {
            "output": str(args.output),
            "kind": "onnx",
            "bytes": args.output.stat().st_size,
            "inputs": spec.obs_size,
            "outputs": spec.action_size,
            "summary": f"{args.output}: ONNX of the fine-tuned actor, input (batch, {spec.obs_size}) -> output "
            f"(batch, {spec.action_size}), normalisation in the graph, one file",
        }
    return _write_motion(
        export.to_motion(ckpt, name=args.name or args.output.name.split(".")[0], source=str(args.checkpoint)), args
    )


def _export_keyframes(clone, args) -> dict:
    from k2p.imitation.keyframe_export import clone_to_motion

    name = args.name or args.output.name.split(".")[0]
    return _write_motion(clone_to_motion(clone.net, name=name, source=str(args.checkpoint)), args)


def _write_motion(motion, args) -> dict:
    from k2p.motion.formats import save_motion

    from ._warnings import call_collecting, print_warnings

    fmt = _BY_EXTENSION.get(args.to, args.to) if args.to else None
    files, record = call_collecting(lambda: save_motion(motion, args.output, fmt=fmt))
    print_warnings("export", record)
    return {
        "output": str(args.output),
        "files": [str(f) for f in files],
        "kind": "keyframes",
        "format": fmt,
        "frames": len(motion.frames),
        "duration_s": motion.duration_s,
        "summary": f"{', '.join(str(f) for f in files)}: {len(motion.frames)} {motion.execution.value} frames of 20 ms "
        f"({motion.duration_s:.2f} s), type {motion.robot_type}",
    }


def _export_simspark_log(args) -> int:
    from k2p.motion.logs import LogWriteConfig, write_log
    from k2p.motion.rollout import Rollout

    info = write_log(Rollout.load(args.checkpoint), args.output, LogWriteConfig(step_s=args.log_step))
    print(
        json.dumps(info, indent=2)
        if args.json
        else f"{args.output}: SimSpark monitor log, {info['lines']} lines every {info['step_s']:g} s "
        f"({info['full_messages']} full), type-{info['robot_type']} robot {info['side']} #{info['unum']}"
    )
    return 0
