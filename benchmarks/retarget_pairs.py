"""Retarget one keyframe kick between every pair of Nao body types and print the metrics.

    .venv/bin/python benchmarks/retarget_pairs.py KICK [--interp executed] [--params P ...] [--json]

The kick is loaded once per source type (``robot_type`` = that type where the format allows
it, else the file's frames on that type; UT parameter files apply as given), interpolated, and
retargeted to each other type with the default RetargetConfig.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

from k2p.motion.errors import FormatError
from k2p.motion.formats import load_motion
from k2p.motion.interpolate import interpolate
from k2p.motion.joints import joint_names
from k2p.motion.keyframe import Keyframe, KeyframeMotion
from k2p.motion.retarget import nao_adapter, retarget

COLUMNS = (
    ("path_error_max_mm", "path max mm", "{:.2f}"),
    ("path_error_rms_mm", "path rms mm", "{:.2f}"),
    ("path_error_reachable_max_mm", "reachable max mm", "{:.2f}"),
    ("limited_samples", "out of reach (speed/ground/range)", None),
    ("support_slide_max_mm", "slide mm", "{:.3f}"),
    ("penetration_max_mm", "penetration mm", "{:.3f}"),
    ("source_penetration_max_mm", "source pen. mm", "{:.1f}"),
    ("torso_orientation_error_max_deg", "torso deg", "{:.2f}"),
    ("limit_violations", "limit viol.", "{}"),
    ("speed_violations", "speed viol.", "{}"),
)


def _motion_for(path: Path, robot_type: int, params: list[Path]) -> KeyframeMotion:
    try:
        return load_motion(path, robot_type=robot_type, params=params)
    except FormatError:  # a format that fixes its type (native): the same frames on another type
        m = load_motion(path, params=params)
        names = set(joint_names(robot_type))
        frames = tuple(
            Keyframe(
                f.duration_s,
                {j: v for j, v in f.targets_rad.items() if j in names},
                {j: v for j, v in f.scales.items() if j in names},
            )
            for f in m.frames
        )
        return KeyframeMotion(frames, robot_type=robot_type, execution=m.execution, name=m.name)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("kick", type=Path)
    parser.add_argument("--interp", default="executed", choices=("executed", "pchip", "linear"))
    parser.add_argument("--params", type=Path, nargs="*", default=[])
    parser.add_argument("--types", type=int, nargs="*", default=[0, 1, 2, 3, 4])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    rows = []
    for a in args.types:
        traj = interpolate(_motion_for(args.kick, a, args.params), method=args.interp)
        for b in args.types:
            if a == b:
                continue
            t0 = time.perf_counter()
            report = retarget(traj, nao_adapter(a), nao_adapter(b)).report
            rows.append({"from": a, "to": b, "seconds": time.perf_counter() - t0, **report.as_dict()})
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    head = ["from → to", "samples", *[c[1] for c in COLUMNS], "goals", "s"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        cells = [f"{r['from']} → {r['to']}", str(r["samples"])]
        for key, _, fmt in COLUMNS:
            if key == "limited_samples":
                cells.append(
                    f"{r[key]} ({r['speed_limited_samples']}/{r['ground_limited_samples']}/"
                    f"{r['range_limited_samples']})"
                )
            else:
                cells.append("–" if r[key] is None else fmt.format(r[key]))
        cells += ["yes" if r["meets_goals"] else "no", f"{r['seconds']:.2f}"]
        print("| " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
