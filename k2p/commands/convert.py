"""``k2p convert IN -o OUT``: convert a keyframe file between formats (optionally mirrored).

The input is read completely before anything is written; the output is written atomically,
so a bad input never leaves a partial output file.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from k2p.motion.formats import FORMATS, format_for_output, load_motion, mirror_motion, save_motion

from ._warnings import call_collecting, print_warnings


def add_arguments(parser: argparse.ArgumentParser) -> None:
    names = ", ".join(FORMATS)
    parser.add_argument("input", type=Path, help="keyframe file to read")
    parser.add_argument("-o", "--output", type=Path, required=True, help="file to write (.kf.toml, .skl, .xml)")
    parser.add_argument("--from", dest="fmt_in", metavar="F", help=f"input format ({names}); default: detected")
    parser.add_argument("--to", dest="fmt_out", metavar="F", help="output format (k2p, ut, fcp); default: extension")
    parser.add_argument("--params", nargs="+", type=Path, default=[], metavar="P",
                        help="UT parameter files, applied in order (defaultParams.txt then _tN.txt)")
    parser.add_argument("--robot-type", type=int, choices=range(5), metavar="T", help="body type 0-4")
    parser.add_argument("--skill", metavar="S", help="UT skill to convert (default: the first in the file)")
    parser.add_argument("--mirror", action="store_true", help="mirror left <-> right")
    parser.add_argument("--strict", action="store_true", help="targets outside a joint's range are an error")
    parser.add_argument("--write-params", type=Path, metavar="FILE",
                        help="UT output: write the values into this parameter file and $names into the skill")
    parser.add_argument("--angle-unit", choices=("deg", "rad"), help="native output: angle unit (default deg)")


def run(args: argparse.Namespace) -> int:
    spec_out = format_for_output(args.output, args.fmt_out)
    motion, record = call_collecting(
        lambda: load_motion(args.input, fmt=args.fmt_in, robot_type=args.robot_type, params=tuple(args.params),
                            skill=args.skill, strict=args.strict)
    )
    if args.mirror:
        motion = mirror_motion(motion)
    written, more = call_collecting(
        lambda: save_motion(motion, args.output, fmt=spec_out.name, angle_unit=args.angle_unit,
                            params_path=args.write_params)
    )
    print_warnings("convert", record + more)
    files = ", ".join(str(p) for p in written)
    mirrored = ", mirrored" if args.mirror else ""
    print(f"{args.input} -> {files} ({spec_out.name}): {len(motion.frames)} frames, {motion.duration_s:.3f} s, "
          f"robot type {motion.robot_type}{mirrored}")
    return 0
