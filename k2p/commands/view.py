"""``k2p view SOURCE...``: the web viewer. Every source (keyframe file of any format, checkpoint,
ONNX file: anything ``k2p.motion.sources.load_source`` turns into a policy) is simulated from the same
start, trial 0 of the protocol under ``--seed``; a recorded rollout (``.npz``) is shown as it is.

Serves on 127.0.0.1 unless ``--host`` says otherwise, prints the URL and runs until Ctrl-C.
``--screenshot PNG`` renders the page once in headless Chromium instead; ``--bench`` measures
server-side playback updates per second (with a headless Chromium client when one is found).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

from k2p.motion.errors import K2PError
from k2p.motion.viewer.layout import CAMERA_PRESETS, LAYOUTS

from ._options import (
    SOURCE_HELP,
    add_protocol_options,
    add_robot_option,
    add_sim_options,
    add_source_options,
    load_kick_source,
    protocol_from,
    robot_kick_source,
    say_foot,
    world_config_from,
)
from ._outputs import check_output

LOCAL_HOSTS = ("127.0.0.1", "localhost", "::1")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "sources",
        type=Path,
        nargs="+",
        metavar="SOURCE",
        help=f"{SOURCE_HELP}, a recorded rollout .npz, or a SimSpark monitor log (.log, .log.gz, "
        ".log.bz2: its robots replayed)",
    )
    parser.add_argument("--team", help="SimSpark log sources: only this team's robots (name, left or right)")
    parser.add_argument("--unum", type=int, help="SimSpark log sources: only this uniform number")
    parser.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to bind (default 127.0.0.1: this machine only; others get a warning)",
    )
    parser.add_argument("--port", type=int, default=8080, help="port (default 8080; 0: any free port)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the start and of evaluations (default 0)")
    add_source_options(parser, robot_type_help="body type 0-4 (default: each file's)")
    add_robot_option(parser)
    add_sim_options(parser, sims=("mujoco",))  # the viewer simulates in the robot's kick world
    add_protocol_options(parser)
    parser.add_argument("--layout", choices=LAYOUTS, default="lanes", help="side by side or overlaid (default lanes)")
    parser.add_argument("--camera", choices=CAMERA_PRESETS, default="side", help="camera preset (default side)")
    parser.add_argument(
        "--joint", default=None, help="joint shown in the plots (default: the right hip pitch, rlj3; the T1's rle1)"
    )
    parser.add_argument("--step", type=int, default=0, help="timeline step shown first (default 0)")
    parser.add_argument(
        "--screenshot",
        type=Path,
        metavar="PNG",
        help="render the viewer once in headless Chromium, write the PNG and exit",
    )
    parser.add_argument("--size", default="1600x900", help="screenshot size WxH (default 1600x900)")
    parser.add_argument(
        "--record",
        type=Path,
        metavar="DIR",
        help="also write each simulated source's rollout to DIR/<name>.npz (viewable later)",
    )
    parser.add_argument("--bench", action="store_true", help="measure playback updates/s and exit")
    parser.add_argument("--json", action="store_true", help="with --bench: print the figures as JSON")


def load_sources(args: argparse.Namespace) -> list:
    """ViewerSources for the command line's files, simulated or loaded, in order."""
    from tqdm import tqdm

    from k2p.motion.evaluate import prepare
    from k2p.motion.logs.replay import is_log_path
    from k2p.motion.sources import KickSource
    from k2p.motion.viewer.names import distinct_names
    from k2p.motion.viewer.sources import log_sources, rollout_source, simulate_source

    protocol = protocol_from(args)
    loaded: list = []  # (name, a recorded ViewerSource or a KickSource, path), before any simulation
    for path in args.sources:
        if path.suffix.lower() == ".npz":
            recorded = rollout_source(path)
            loaded.append((recorded.name, recorded, path))
        elif is_log_path(path):
            loaded += [(s.name, s, path) for s in log_sources(path, args.team, args.unum)]
        else:
            source = robot_kick_source(args, "view", load_kick_source(args, "view", path), path)
            loaded.append((source.name, source, path))
    names = distinct_names([name for name, _, _ in loaded], [path for _, _, path in loaded])
    out = []
    with tqdm(
        total=len(loaded), desc="view: simulating", unit="source", file=sys.stderr, disable=None, leave=False
    ) as bar:
        for name, (_, what, _) in zip(names, loaded, strict=True):
            if isinstance(what, KickSource):
                setup = prepare(what.make_policy, protocol)
                say_foot("view", name, setup, protocol)
                out.append(
                    simulate_source(
                        name,
                        what.make_policy,
                        world_config_from(args, what.robot_type),
                        seed=args.seed,
                        protocol=protocol,
                        setup=setup,
                    )
                )
            else:
                out.append(replace(what, name=name))
            bar.update(1)
    return out


def run(args: argparse.Namespace) -> int:
    from k2p.motion.viewer import KickViewer

    if args.port < 0 or args.port > 65535:
        raise K2PError(f"--port {args.port}; valid: 0..65535")
    size = _size(args.size)
    if args.screenshot is not None:
        check_output(args.screenshot, (".png",), "screenshot")
    if args.record is not None and args.record.exists() and not args.record.is_dir():
        raise K2PError(f"{args.record}: is a file; --record names a folder for the rollouts")
    sources = load_sources(args)
    if args.record is not None:
        for source in sources:
            if source.evaluate is not None:  # simulated here (a loaded rollout is on disk already)
                path = args.record / f"{_file_name(source.name)}.npz"
                source.rollout.save(path)
                print(f"k2p view: recorded {source.name} to {path}", file=sys.stderr)
    offline = args.screenshot is not None or args.bench
    host = "127.0.0.1" if offline else args.host
    if host not in LOCAL_HOSTS:
        print(
            f"k2p view: warning: binding {host}: anyone who can reach this machine can open the viewer "
            "(and start evaluations); there is no login",
            file=sys.stderr,
        )
    viewer = KickViewer(
        sources, host=host, port=0 if offline else args.port, layout=args.layout, camera=args.camera, joint=args.joint
    )
    try:
        viewer.show_step(args.step)
        if args.screenshot is not None:
            _screenshot(viewer, args.screenshot, size)
            print(f"{args.screenshot}: {len(sources)} sources at step {viewer.step} ({size[0]}x{size[1]})")
            return 0
        if args.bench:
            figures = _bench(viewer)
            if args.json:
                print(json.dumps(figures, indent=2))
            else:
                client = figures["updates_per_s_with_browser"]
                print(
                    f"{figures['sources']} sources, {figures['updates']} updates: "
                    f"{figures['updates_per_s']:.0f} updates/s without a client"
                    + (
                        f", {client:.0f} with headless Chromium connected; playback at 1x sends "
                        f"{figures['playback_updates_per_s_with_browser']:.0f}/s"
                        if client
                        else ""
                    )
                )
            return 0
        print(f"k2p view: {len(sources)} sources at {viewer.url} (Ctrl-C to stop)", flush=True)
        try:
            viewer.wait()
        except KeyboardInterrupt:
            pass
        return 0
    finally:
        viewer.stop()


def _file_name(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name).strip(".") or "source"


def _size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise K2PError(f"--size {text!r}; expected WxH, e.g. 1600x900") from None
    if not (320 <= w <= 4096 and 240 <= h <= 4096):
        raise K2PError(f"--size {text!r}; valid: 320..4096 x 240..4096")
    return w, h


def _screenshot(viewer, path: Path, size: tuple[int, int]) -> None:
    from k2p.motion.viewer.browser import HeadlessChromium, save_png, scene_drawn

    with HeadlessChromium(*size) as browser:
        browser.open(viewer.url)
        browser.wait_for(lambda image: scene_drawn(image, viewer), timeout_s=180)
        save_png(path, browser.settled(timeout_s=120))


def _bench(viewer, updates: int = 500) -> dict:
    from k2p.motion.viewer import update_rate
    from k2p.motion.viewer.browser import HeadlessChromium, find_chromium, scene_drawn

    figures = {
        "sources": len(viewer.lanes),
        "updates": updates,
        "updates_per_s": update_rate(viewer, updates),
        "updates_per_s_with_browser": None,
        "playback_updates_per_s_with_browser": None,
    }
    if find_chromium():
        with HeadlessChromium() as browser:
            browser.open(viewer.url)
            browser.wait_for(lambda image: scene_drawn(image, viewer), timeout_s=180)
            figures["updates_per_s_with_browser"] = update_rate(viewer, updates)
            figures["playback_updates_per_s_with_browser"] = _playback_rate(viewer)
    return figures


def _playback_rate(viewer, seconds: float = 3.0) -> float:
    """Updates per second the playback thread sends at 1x (one per 20 ms cycle at most)."""
    viewer.show_step(0)
    viewer.set_speed(1.0)
    start = viewer.updates
    t0 = time.perf_counter()
    viewer.play()
    time.sleep(min(seconds, 0.9 * viewer.steps * viewer.dt_s))
    viewer.pause()
    return (viewer.updates - start) / (time.perf_counter() - t0)
