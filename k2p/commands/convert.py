"""``k2p convert IN -o OUT``: convert a keyframe file between formats (optionally mirrored).

The input is read completely before anything is written; the output is written atomically,
so a bad input never leaves a partial output file.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from k2p.motion.formats import format_for_output, load_motion, mirror_motion, save_motion

from ._options import add_source_options
from ._outputs import check_output
from ._warnings import call_collecting, print_warnings


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("input", type=Path, help="keyframe file to read")
    parser.add_argument("-o", "--output", type=Path, required=True, help="file to write (.kf.toml, .skl, .xml)")
    parser.add_argument("--to", dest="fmt_out", metavar="F", help="output format (k2p, ut, fcp); default: extension")
    add_source_options(parser, robot_type_help="body type 0-4 (default: what the file says); the output keeps it")
    parser.add_argument("--mirror", action="store_true", help="mirror left <-> right (Left/Right in the name too)")
    parser.add_argument(
        "--write-params",
        type=Path,
        metavar="FILE",
        help="UT output: write the values into this parameter file and $names into the skill",
    )
    parser.add_argument("--angle-unit", choices=("deg", "rad"), help="native output: angle unit (default deg)")


def run(args: argparse.Namespace) -> int:
    check_output(args.output, (), "converted keyframe file")
    spec_out = format_for_output(args.output, args.fmt_out)
    if args.write_params is not None:
        check_output(args.write_params, (), "UT parameter file")
    motion, record = call_collecting(
        lambda: load_motion(
            args.input,
            fmt=args.fmt,
            robot_type=args.robot_type,
            params=tuple(args.params),
            skill=args.skill,
            strict=args.strict,
        )
    )
    if args.mirror:
        motion = mirror_motion(motion)
    written, more = call_collecting(
        lambda: save_motion(
            motion, args.output, fmt=spec_out.name, angle_unit=args.angle_unit, params_path=args.write_params
        )
    )
    print_warnings("convert", record + more)
    files = ", ".join(str(p) for p in written)
    mirrored = ", mirrored" if args.mirror else ""
    print(
        f"{args.input} -> {files} ({spec_out.name}): {len(motion.frames)} frames, {motion.duration_s:.3f} s, "
        f"robot type {motion.robot_type}{mirrored}"
    )
    return 0
