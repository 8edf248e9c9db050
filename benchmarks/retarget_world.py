"""Item 3 of issue [C]: a type-0 kick retargeted to types 1-4, each evaluated in the kick world.

    .venv/bin/python benchmarks/retarget_world.py KICK [--trials 100] [--interp executed]
        [--out DIR (default runs/retarget_world)]

For each target type T: ``k2p dataset KICK --retarget-to T --keyframes-out DIR/kick_tT.kf.toml``,
then ``k2p eval`` (``--json``) on the original kick (type 0) and on every retargeted file.
Prints a table: accuracy, distance (all kicks), distance relative to type 0, falls, and the
retarget figures.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

K2P = [sys.executable, "-m", "k2p.cli"]


def _run(args: list[str]) -> dict:
    out = subprocess.run(K2P + args, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("kick", type=Path)
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument(
        "--types",
        type=int,
        nargs="*",
        default=[0, 1, 2, 3, 4],
        help="target types (0: the kick through the same pipeline, beside the original)",
    )
    parser.add_argument("--interp", default="executed")
    parser.add_argument("--out", type=Path, default=Path("runs/retarget_world"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    common = ["--trials", str(args.trials), "--seed", str(args.seed), "--workers", str(args.workers), "--json"]
    rows = [
        {
            "type": "0 (original)",
            "file": str(args.kick),
            "eval": _run(["eval", str(args.kick), *common]),
            "retarget": None,
        }
    ]
    for t in args.types:
        kf = args.out / f"{args.kick.name.split('.')[0]}_t{t}.kf.toml"
        ds = _run(
            [
                "dataset",
                str(args.kick),
                "-o",
                str(args.out / f"kick_t{t}.npz"),
                "--interp",
                args.interp,
                "--retarget-to",
                str(t),
                "--keyframes-out",
                str(kf),
                "--json",
            ]
        )
        rows.append(
            {
                "type": f"0 → {t}",
                "file": str(kf),
                "eval": _run(["eval", str(kf), *common]),
                "retarget": ds["extra"].get("retarget"),
            }
        )
    base = rows[0]["eval"]["distance_mean_m"]
    print(json.dumps(rows, indent=2), file=(args.out / "results.json").open("w"))
    print("| type | accuracy | distance m (all) | vs type 0 | falls | path max / reachable mm | slide mm | pen. mm |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        e, rt = r["eval"], r["retarget"]
        rel = e["distance_mean_m"] / base if base else float("nan")
        fig = (
            ("–", "–", "–")
            if rt is None
            else (
                f"{rt['path_error_max_mm']:.1f} / "
                + ("–" if rt["path_error_reachable_max_mm"] is None else f"{rt['path_error_reachable_max_mm']:.1f}"),
                f"{rt['support_slide_max_mm']:.2f}",
                f"{rt['penetration_max_mm']:.2f}",
            )
        )
        print(
            f"| {r['type']} | {100 * e['accuracy']:.0f} % | {e['distance_mean_m']:.2f} ± {e['distance_std_m']:.2f} | "
            f"{100 * rel:.0f} % | {100 * e['fall_rate']:.0f} % | {fig[0]} | {fig[1]} | {fig[2]} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
