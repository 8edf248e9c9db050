"""The options several commands share, defined once; their defaults come from the config
dataclasses (``WorldConfig``, ``Protocol``, ``TrainConfig``), never repeated here."""

from __future__ import annotations

import argparse
import dataclasses
import inspect
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from k2p.motion.sources import KickSource, SourceOptions, load_source

from ._warnings import call_collecting, print_warnings

if TYPE_CHECKING:  # the protocol's modules import MuJoCo: only the commands that simulate load them
    from k2p.motion.evaluate import Protocol, TrialSetup

SOURCE_HELP = "a keyframe file (any format k2p reads), a clone checkpoint .pt or an exported .onnx"

SIMS: tuple[str, ...] = ("mujoco", "simspark")
"""Simulators a Nao kick can run in (``--sim``); the first is the default."""
SIMS_WITH_T1: tuple[str, ...] = (*SIMS, "rcssmj")
"""With ``--robot t1`` (commands that take it): ``mujoco`` is k2p's T1 kick world, ``rcssmj``
the official simulation of RCSSServerMJ in-process; ``simspark`` has no T1."""
ROBOT_CHOICES: tuple[str, ...] = ("nao", "t1")


def default_of(cls: type, name: str):
    """The default of a dataclass field (so a command's default is the config's)."""
    for f in dataclasses.fields(cls):
        if f.name == name:
            if f.default is not dataclasses.MISSING:
                return f.default
            return f.default_factory()  # type: ignore[misc]
    raise KeyError(f"{cls.__name__} has no field {name}")


def default_of_evaluate(name: str):
    """The default of a keyword of ``motion.evaluate.evaluate`` (trials, seed)."""
    from k2p.motion.evaluate import evaluate

    return inspect.signature(evaluate).parameters[name].default


def add_source_options(
    parser: argparse.ArgumentParser, *, robot_type_help: str = "body type 0-4 (default: the file's)"
) -> None:
    """--from, --params, --skill, --robot-type, --strict: how a keyframe file is read."""
    from k2p.motion.formats import FORMATS

    parser.add_argument(
        "--from",
        dest="fmt",
        metavar="F",
        default=None,
        help=f"keyframe format ({', '.join(FORMATS)}); default: detected from extension and content",
    )
    parser.add_argument(
        "--params",
        nargs="+",
        action="extend",
        type=Path,
        default=[],
        metavar="P",
        help="UT parameter files, applied in order (defaultParams.txt then _tN.txt); repeated --params add to the list",
    )
    parser.add_argument(
        "--skill", metavar="S", help="UT skill (default: the first in the file; the command says which)"
    )
    parser.add_argument("--robot-type", type=int, choices=range(5), metavar="T", help=robot_type_help)
    parser.add_argument(
        "--strict", action="store_true", help="targets outside a joint range are an error, not clipped with a warning"
    )


def source_options(args: argparse.Namespace) -> SourceOptions:
    return SourceOptions(
        fmt=args.fmt, robot_type=args.robot_type, params=tuple(args.params), skill=args.skill, strict=args.strict
    )


def load_kick_source(args: argparse.Namespace, command: str, path: Path | None = None) -> KickSource:
    """The kick source of ``path`` (default ``args.source``) under the source options, its
    warnings (and what was picked) printed once."""
    source, record = call_collecting(lambda: load_source(args.source if path is None else path, source_options(args)))
    print_warnings(command, record)
    return source


def say_foot(command: str, name: str, setup: TrialSetup, protocol: Protocol) -> None:
    """Tell which foot kicks (and why, when it was found from the motion)."""
    e = setup.foot_estimate
    if e is None:
        how = "as --foot says"
    elif not e.clear:
        how = (
            f"no foot stands out in the motion: they differ by {100 * e.margin_m:.1f} cm in reach and lift; "
            "--foot chooses"
        )
    else:
        how = (
            f"found from the motion: it gets {100 * e.reach_m[e.foot]:.0f} cm ahead of and "
            f"{100 * e.lift_m[e.foot]:.0f} cm above the other foot; --foot overrides"
        )
    note(command, f"{name}: ball in front of the {setup.foot} foot ({how})")


def say_balls_inside(command: str, config, trials: int, seed: int, setup: TrialSetup) -> None:
    """Warn when the offset range puts some trials' balls inside the kicking foot (the Nao's
    kick world finds them; the server places the ball from the same sole boxes)."""
    from k2p.motion.world.ball_start import balls_inside_robot
    from k2p.motion.world.config import WorldConfig

    if not isinstance(config, WorldConfig):
        return
    inside = balls_inside_robot(config, trials, seed, setup.foot, setup.start_pose_rad)
    if inside:
        print(
            f"k2p {command}: warning: {len(inside)} of the {trials} balls start inside the {setup.foot} foot: "
            f"--ball-offset {config.ball_offset_range_m:g} is more than the {config.ball_gap_m:g} m gap in front "
            f"of its toe; the foot pushes those balls away before the kick",
            file=sys.stderr,
        )


def add_robot_option(parser: argparse.ArgumentParser, derived: str | None = None) -> None:
    """--robot nao|t1: which robot kicks (a Nao kick file with --robot t1 is retargeted to the T1);
    ``derived``: the input that records its robot (``--robot`` then defaults to it and must agree)."""
    if derived is not None:
        parser.add_argument(
            "--robot",
            choices=ROBOT_CHOICES,
            default=None,
            help=f"robot that kicks (default: {derived}; nao or t1, RCSSServerMJ's Booster T1, which needs the "
            "extra .[rcssmj], docs/t1.md); a different one is an error",
        )
        return
    parser.add_argument(
        "--robot",
        choices=ROBOT_CHOICES,
        default=ROBOT_CHOICES[0],
        help="robot that kicks (default: nao, its body type from --robot-type or the file); t1: RCSSServerMJ's "
        "Booster T1 (needs the extra .[rcssmj]): a Nao kick is retargeted to it (docs/t1.md)",
    )


def robot_choice(robot_type) -> str:
    """The ``--robot`` value of a robot id (a Nao body type is ``nao``)."""
    from k2p.motion.joints import is_nao

    return "nao" if is_nao(robot_type) else str(robot_type)


def check_robot_agrees(robot: str | None, robot_type, what: str) -> None:
    """A one-line error when ``--robot`` names another robot than the input's ``robot_type``."""
    if robot is not None and robot != robot_choice(robot_type):
        from k2p.motion.errors import ConfigError

        raise ConfigError(f"{what} for robot {robot_choice(robot_type)}, not --robot {robot}")


def add_sim_options(parser: argparse.ArgumentParser, sims: tuple[str, ...] = SIMS) -> None:
    """--sim (and, where the league's server is a choice, --server and --monitor-port)."""
    parser.add_argument(
        "--sim",
        choices=sims,
        default=sims[0],
        help=f"simulator the kicks run in (default: {sims[0]}, k2p's kick world"
        + (", or simspark: the league's server rcssserver3d" if "simspark" in sims else "")
        + (", or rcssmj: RCSSServerMJ's official simulation in-process, --robot t1 only" if "rcssmj" in sims else "")
        + ")",
    )
    if "simspark" in sims:
        parser.add_argument(
            "--server",
            metavar="HOST[:PORT]",
            help="--sim simspark: a running server's agent port (default: start one local server per worker)",
        )
        parser.add_argument(
            "--monitor-port",
            type=int,
            default=None,
            help="--sim simspark --server: the server's monitor port (default 3200)",
        )


def world_factory_from(args: argparse.Namespace):
    """The simulator factory ``evaluate(make_world=...)`` takes, from --robot/--sim/--server/--monitor-port."""
    from k2p.motion.errors import ConfigError

    if getattr(args, "robot", "nao") == "t1":
        if getattr(args, "server", None) is not None:
            raise ConfigError("--server is SimSpark's; the T1 runs in-process (--sim rcssmj) or in k2p's world")
        if args.sim == "rcssmj":
            from k2p.motion.t1.official import OfficialT1World

            return OfficialT1World
        if args.sim == "mujoco":
            from k2p.motion.t1.world import T1KickWorld

            return T1KickWorld
        raise ConfigError(f"--sim {args.sim} has no T1; valid with --robot t1: mujoco, rcssmj")
    if args.sim == "rcssmj":
        raise ConfigError("--sim rcssmj runs RCSSServerMJ's T1: add --robot t1 (it has no Nao)")
    if args.sim == "mujoco":
        if getattr(args, "server", None) is not None or getattr(args, "monitor_port", None) is not None:
            raise ConfigError("--server and --monitor-port need --sim simspark")
        from k2p.motion.world import KickWorld

        return KickWorld
    import functools

    from k2p.motion.simspark import ServerAddress, SimSparkWorld

    if args.server is None:
        if args.monitor_port is not None:
            raise ConfigError("--monitor-port needs --server (a local server picks its own ports)")
        return SimSparkWorld  # one local server per worker
    if args.workers > 1:
        raise ConfigError("--server drives one robot in one server: use --workers 1, or leave out --server")
    return functools.partial(SimSparkWorld, server=ServerAddress.parse(args.server, args.monitor_port))


def add_protocol_options(parser: argparse.ArgumentParser) -> None:
    """--foot, --start, --after, --ball-offset: the protocol's start and end (motion/evaluate.py)."""
    from k2p.motion.evaluate import AFTERS, STARTS, Protocol
    from k2p.motion.kick_foot import FOOT_CHOICES
    from k2p.motion.world import WorldConfig

    foot, start, after = (default_of(Protocol, n) for n in ("foot", "start", "after"))
    offset = default_of(WorldConfig, "ball_offset_range_m")
    parser.add_argument(
        "--foot",
        choices=FOOT_CHOICES,
        default=foot,
        help=f"kicking foot the ball is placed in front of (default: {foot}, found from the motion)",
    )
    parser.add_argument(
        "--start",
        choices=STARTS,
        default=start,
        help=f"start pose: stand = k2p's standing pose, first-frame = the kick's own first pose (default: {start})",
    )
    parser.add_argument(
        "--after",
        choices=AFTERS,
        default=after,
        help=f"after the kick ends: hold its last pose, or go back to the standing pose as a team "
        f"agent hands over to its walk (default: {after})",
    )
    parser.add_argument(
        "--ball-offset",
        type=float,
        default=offset,
        metavar="M",
        help=f"random ball offset range ± metres in x and y (default: {offset})",
    )


def protocol_from(args: argparse.Namespace) -> Protocol:
    from k2p.motion.evaluate import Protocol

    return Protocol(foot=args.foot, start=args.start, after=args.after)


def world_config_from(args: argparse.Namespace, robot_type):
    """The world configuration for the source's robot (the Nao's ``WorldConfig`` or the T1's)."""
    if robot_type == "t1":
        from k2p.motion.t1.sim import T1WorldConfig

        return T1WorldConfig(ball_offset_range_m=args.ball_offset)
    from k2p.motion.world import WorldConfig

    return WorldConfig(robot_type=robot_type, ball_offset_range_m=args.ball_offset)


def robot_kick_source(
    args: argparse.Namespace, command: str, source: KickSource, path: Path | None = None
) -> KickSource:
    """The source of ``path`` (default ``args.source``) for ``--robot``: as loaded for the Nao; for
    the T1 a T1 file as it is, a Nao keyframe file retargeted to the T1 (its retarget figures noted)."""
    from k2p.motion.errors import ConfigError

    path = args.source if path is None else path
    if getattr(args, "robot", "nao") == "nao":
        if source.robot_type == "t1":
            raise ConfigError(f"{path} is a T1 kick: add --robot t1")
        return source
    if source.robot_type == "t1":
        return source
    if source.kind != "keyframes":
        raise ConfigError(f"--robot t1 retargets Nao keyframe files; {path} is a {source.kind} source of a Nao")
    from k2p.motion.formats import load_motion
    from k2p.motion.sources import keyframe_source
    from k2p.motion.t1.retarget import retarget_to_t1

    motion = call_collecting(
        lambda: load_motion(
            path,
            fmt=args.fmt,
            robot_type=args.robot_type,
            params=tuple(args.params),
            skill=args.skill,
            strict=args.strict,
        )
    )[0]
    kick = retarget_to_t1(motion)
    r = kick.report
    note(
        command,
        f"{source.name} retargeted to the T1: path scale {r.scale:.2f}, path error max {r.path_error_max_mm:.2f} mm, "
        f"support slide {r.support_slide_max_mm:.3f} mm, {r.limited_samples} of {r.samples} samples out of reach",
    )
    return KickSource(kick.motion.name, keyframe_source(kick.motion), "t1")


def note(command: str, text: str) -> None:
    print(f"k2p {command}: {text}", file=sys.stderr)
