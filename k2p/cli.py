"""The ``k2p`` command line: parses arguments and hands over to one command module.

Each command lives in ``k2p/commands/<name>.py`` with ``add_arguments(parser)`` and
``run(args) -> int``; this file only lists them. Errors that k2p raises on purpose
(``K2PError``: bad input files, bad options) are printed as one line, never as a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
import threading

# name: (module under k2p.commands, one-line help). Commands are imported only when run.
COMMANDS: dict[str, tuple[str, str]] = {
    "info": ("info", "describe a keyframe file, dataset, checkpoint or rollout"),
    "convert": ("convert", "convert a keyframe file between team formats"),
    "eval": ("eval", "run the 100-kick evaluation protocol on a kick source"),
    "bench": ("bench", "control steps per second of the kick world vs bare MuJoCo"),
    "fidelity": ("fidelity", "the same experiments in the MuJoCo world and in SimSpark, side by side"),
    "dataset": ("dataset", "build a training dataset from a keyframe file"),
    "clone": ("clone", "clone a kick into the 75-50-23 network"),
    "finetune": ("finetune", "fine-tune a cloned kick with PPO (the hybrid model), or a baseline from scratch"),
    "export": ("export", "export a clone as ONNX or as a keyframe file"),
    "view": ("view", "web viewer: kicks side by side"),
    "log-import": ("log_import", "robots, joint angles and kicks from a SimSpark monitor log"),
    "tune": ("tune", "search a keyframe kick's parameters (simulated annealing, DE, CMA-ES)"),
    "kick-table": ("kick_table", "kick look-up table: build a grid of kick variants, query it for a target"),
    "agent": ("agent", "a Booster T1 client of RCSSServerMJ that beams, waits and kicks"),
    "demo": ("demo", "the whole idea in one run: default kick -> dataset -> clone -> fine-tuned, compared and viewed"),
}


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    from k2p import __version__

    parser = argparse.ArgumentParser(prog="k2p", description="keyframe-to-policy for the RoboCup 3D simulated Nao")
    parser.add_argument("--version", action="version", version=f"k2p {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (module, help_text) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        if only is None or name == only:
            _module(module).add_arguments(p)
    return parser


def _module(name: str):
    return importlib.import_module(f"k2p.commands.{name}")


class Terminated(BaseException):
    """SIGTERM, raised where the command is, so its clean-up (workers, servers, outputs) runs; a
    BaseException like KeyboardInterrupt, so no ``except Exception`` swallows it."""


def _terminate(signum, frame) -> None:
    raise Terminated


def main(argv: list[str] | None = None) -> int:
    from k2p.motion.errors import K2PError

    argv = sys.argv[1:] if argv is None else argv
    chosen = next((a for a in argv if a in COMMANDS), None)
    parser = build_parser(only=chosen if chosen else "__none__")
    args = parser.parse_args(argv)
    on_main = threading.current_thread() is threading.main_thread()  # where signal handlers may be set
    previous = signal.signal(signal.SIGTERM, _terminate) if on_main else None
    try:
        return int(_module(COMMANDS[args.command][0]).run(args) or 0)
    except K2PError as exc:
        print(f"k2p {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"k2p {args.command}: interrupted", file=sys.stderr)
        return 130
    except Terminated:
        print(f"k2p {args.command}: terminated", file=sys.stderr)
        return 143
    except BrokenPipeError:  # `k2p info ... | head`: the reader went away; not an error of ours
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    finally:
        if on_main:
            signal.signal(signal.SIGTERM, previous)


if __name__ == "__main__":
    sys.exit(main())
