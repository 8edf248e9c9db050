"""``k2p demo``: the searched default kick -> dataset -> clone -> fine-tuned kick, compared with the
default kick under the 100-kick protocol (table, plots), then the viewer (``k2p.finetune.demo``)."""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path

from ._options import note


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from k2p.finetune.demo import SIMSPARK_CHOICES
    from k2p.finetune.demo.config import SEARCHED_KICK

    parser.add_argument(
        "--quick", action="store_true", help="small budgets (8 PPO updates, 4 SimSpark kicks per source): minutes"
    )
    parser.add_argument("--no-view", action="store_true", help="do not open the viewer at the end")
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        default=None,
        help="demo folder; a second run reuses its finished stages (default runs/demo, runs/demo-quick)",
    )
    parser.add_argument("--seed", type=int, default=0, help="clone, PPO and trial seed (default 0)")
    parser.add_argument(
        "--kick",
        type=Path,
        default=None,
        help="keyframe file to clone and fine-tune (default: our keyframes/k2p_kick_right_searched.kf.toml, "
        f"the searched {SEARCHED_KICK.name.replace('_searched', '')})",
    )
    parser.add_argument(
        "--baseline",
        type=Path,
        default=None,
        help="keyframe file KICK was searched from (k2p tune): kicked beside it, the row every distance is "
        "compared with (default: our keyframes/k2p_kick_right.kf.toml without --kick, none with it)",
    )
    parser.add_argument(
        "--simspark",
        choices=SIMSPARK_CHOICES,
        default="auto",
        help="evaluate in SimSpark too: auto = when a server is found (K2P_SIMSPARK_PREFIX, PATH), on, off "
        "(default auto)",
    )
    parser.add_argument("--port", type=int, default=8080, help="viewer port (default 8080; 0: any free port)")
    parser.add_argument("--json", action="store_true", help="print report.json instead of the table")


def run(args: argparse.Namespace) -> int:
    import torch
    from tqdm import tqdm

    from k2p.finetune.demo import demo_config, run_demo

    from ._outputs import check_output

    folder = args.output or Path("runs/demo-quick" if args.quick else "runs/demo")
    check_output(folder / "report.md", (".md",), "demo report")
    config = demo_config(args.quick, args.seed)
    if args.kick is not None:  # another kick: no baseline unless one is named
        config = replace(config, kick=args.kick, baseline=args.baseline)
    elif args.baseline is not None:
        config = replace(config, baseline=args.baseline)
    torch.set_num_threads(1)  # the command owns its process; PPO's learner runs on one thread too

    def bar(desc: str, total: int, unit: str):
        return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, disable=None, leave=False, unit_scale=True)

    result = run_demo(config, folder, simspark=args.simspark, bar=bar, say=lambda text: note("demo", text))
    if args.json:
        print(json.dumps(result.summary, indent=2))
    else:
        print(result.markdown)
        print(f"written: {folder / 'report.md'}, report.json, learning_curve.png, landing.png, joints.png")
    if args.no_view:
        return 0
    from . import view

    parser = argparse.ArgumentParser(prog="k2p view")
    view.add_arguments(parser)
    sources = [str(p) for p in result.sources.values()]
    return view.run(parser.parse_args([*sources, "--seed", str(args.seed), "--port", str(args.port)]))
