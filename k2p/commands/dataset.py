"""``k2p dataset IN -o OUT.npz``: keyframe file -> interpolated (and retargeted) training dataset."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from k2p.motion.joints import ROBOT_TYPES

from ._options import add_source_options
from ._outputs import check_output
from ._warnings import call_collecting, print_warnings


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("input", type=Path, help="keyframe file (any format `k2p convert` reads)")
    parser.add_argument("-o", "--output", type=Path, required=True, help="dataset to write (.npz)")
    parser.add_argument(
        "--interp",
        choices=("executed", "pchip", "linear"),
        default="executed",
        help="executed: the format's own runtime, kinematically (default); pchip; linear",
    )
    add_source_options(parser, robot_type_help="body type of the input (default: what the file says)")
    parser.add_argument(
        "--retarget-to",
        type=int,
        choices=ROBOT_TYPES,
        default=None,
        metavar="T2",
        help="retarget the motion to body type T2 with Pinocchio IK",
    )
    parser.add_argument(
        "--robot",
        choices=("nao", "t1"),
        default="nao",
        help="t1: retarget the Nao motion to RCSSServerMJ's Booster T1 (docs/t1.md; needs the extra .[rcssmj]), "
        "played 1.3 times slower, sampled every 20 ms",
    )
    parser.add_argument("--dt", type=float, default=0.02, metavar="S", help="sample spacing [s] (default: 0.02)")
    parser.add_argument(
        "--hold",
        type=float,
        default=0.1,
        metavar="S",
        help="hold the final pose this long after the end (default: 0.1)",
    )
    parser.add_argument(
        "--support-foot",
        choices=("auto", "left", "right"),
        default="auto",
        help="support foot for retargeting (default: auto)",
    )
    parser.add_argument(
        "--path-scale",
        type=float,
        default=None,
        metavar="S",
        help="scale of the kicking foot's path when retargeting (default: the leg-length ratio)",
    )
    parser.add_argument(
        "--keyframes-out",
        type=Path,
        default=None,
        metavar="PATH",
        help="also write the (retargeted) trajectory as a keyframe file, one reach frame per sample",
    )
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from k2p.motion.dataset import build_dataset, describe_dataset, format_description, save_dataset
    from k2p.motion.formats import load_motion, save_motion
    from k2p.motion.interpolate import interpolate
    from k2p.motion.joints import robot_label

    check_output(args.output, (".npz",), "dataset")
    if args.keyframes_out is not None:
        from k2p.motion.formats import format_for_output

        check_output(args.keyframes_out, (), "keyframe file")
        format_for_output(args.keyframes_out)
    motion, caught = call_collecting(
        lambda: load_motion(
            args.input,
            fmt=args.fmt,
            robot_type=args.robot_type,
            params=args.params,
            skill=args.skill,
            strict=args.strict,
        )
    )
    print_warnings("dataset", caught)
    notes = [str(w.message) for w in caught]
    trajectory = interpolate(motion, method=args.interp, dt_s=args.dt)
    extra: dict = {"format_warnings": notes} if notes else {}
    if args.robot == "t1":
        from k2p.motion.errors import ConfigError
        from k2p.motion.t1.retarget import retarget_trajectory_to_t1

        if args.retarget_to is not None or args.path_scale is not None or args.support_foot != "auto":
            raise ConfigError(
                "--robot t1 retargets with the T1's settings: leave out --retarget-to, --path-scale, --support-foot"
            )
        if args.dt != 0.02:
            raise ConfigError("--robot t1 samples every 20 ms (the server's cycle): leave out --dt")
        with tqdm(total=len(trajectory.time_s), desc="retarget to the T1", unit="sample", file=sys.stderr,
                  disable=None, leave=False, mininterval=0.5) as bar:  # fmt: skip
            trajectory, report = retarget_trajectory_to_t1(trajectory, progress=bar.update)
        extra["retarget"] = report.as_dict()
    elif args.retarget_to is not None:  # the same type too: the ground and speed checks still apply
        from k2p.motion.retarget import RetargetConfig, nao_adapter, retarget

        with tqdm(
            total=len(trajectory.time_s),
            desc=f"retarget to type {args.retarget_to}",
            unit="sample",
            file=sys.stderr,
            disable=None,
            leave=False,
            mininterval=0.5,
        ) as bar:
            result = retarget(
                trajectory,
                nao_adapter(motion.robot_type),
                nao_adapter(args.retarget_to),
                RetargetConfig(support_foot=args.support_foot, path_scale=args.path_scale),
                progress=bar.update,
            )
        trajectory = result.trajectory
        extra["retarget"] = result.report.as_dict()
    dataset = build_dataset(trajectory, hold_s=args.hold, source_path=args.input, extra=extra)
    save_dataset(dataset, args.output)
    if args.keyframes_out is not None:
        from k2p.motion.interpolate import default_start_pose
        from k2p.motion.sampled import keyframes_from_trajectory

        kf = keyframes_from_trajectory(
            trajectory,
            start_q_rad=default_start_pose(trajectory.robot_type),
            name=f"{motion.name or args.input.stem} ({robot_label(trajectory.robot_type)})",
        )
        save_motion(kf, args.keyframes_out)
    info = describe_dataset(dataset)
    if args.json:
        print(json.dumps({"output": str(args.output), **info}, indent=2))
    else:
        print(f"{args.output}:")
        print(format_description(info))
        if args.keyframes_out is not None:
            print(f"keyframes: {args.keyframes_out}")
    return 0


def describe_file(path: Path, args: argparse.Namespace | None = None) -> dict:
    """``k2p info`` for a dataset .npz: loads (and so validates) it, then `describe_dataset`."""
    from k2p.motion.dataset import describe_dataset, load_dataset

    return {"file": str(path), **describe_dataset(load_dataset(path))}
