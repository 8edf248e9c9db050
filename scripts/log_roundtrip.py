"""Round trip of the log writer and importer on UT's kick, per body type (docs/logs.md).

    .venv/bin/python scripts/log_roundtrip.py [--step 0.02] [--hold]

``--hold``: read lagging parts as they were last sent, without the importer's interpolation.
"""

from __future__ import annotations

import argparse
import tempfile
import warnings
from pathlib import Path

import numpy as np

from k2p.motion.episode import run_episode
from k2p.motion.fidelity.kicks import DEFAULT_EXTERNAL
from k2p.motion.logs import ImportOptions, LogWriteConfig, import_log, write_log
from k2p.motion.logs.kicks import find_kicks
from k2p.motion.rollout import Rollout
from k2p.motion.sources import SourceOptions, load_source
from k2p.motion.world import WorldConfig
from k2p.motion.world.kick_world import KickWorld

UT = DEFAULT_EXTERNAL / "utaustinvilla"


def ut_kick_rollout(robot_type: int, seconds: float = 3.0) -> Rollout:
    """UT's right-leg kick (kick.skl, defaultParams.txt + _t<T>) played in the kick world."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        params = (UT / "paramfiles" / "defaultParams.txt", UT / "paramfiles" / f"defaultParams_t{robot_type}.txt")
        options = SourceOptions(robot_type=robot_type, params=params, skill="SKILL_KICK_RIGHT_LEG")
        make = load_source(UT / "skills" / "kick.skl", options).make_policy
    return run_episode(KickWorld(WorldConfig(robot_type=robot_type)), make(), max_time_s=seconds)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--step", type=float, default=0.02)
    ap.add_argument("--hold", action="store_true")
    a = ap.parse_args()
    print(
        "| type | exact log: max error [rad] | server log (0.005): max / mean [rad] | resent joints: max [rad] "
        "| kick frame (true) |"
    )
    print("|---|---|---|---|---|")
    for t in range(5):
        r = ut_kick_rollout(t)
        every = int(round(a.step / r.dt_s))
        truth = r.q_rad[::every]
        with tempfile.TemporaryDirectory() as tmp:
            cells = []
            for threshold in (0.0, 0.005):
                path = Path(tmp) / f"t{t}.log"
                write_log(r, path, LogWriteConfig(step_s=a.step, threshold=threshold))
                content = import_log(path, ImportOptions(delta_threshold=0.0) if a.hold else ImportOptions())
                robot = content.robots[0]
                err = np.abs(robot.q_rad - truth)
                cells.append((err, robot.exact, find_kicks(content.robots, content.ball, content.step_s)))
        (e0, _, _), (e1, exact, kicks) = cells
        moving = np.flatnonzero(np.linalg.norm(r.ball_vel_world, axis=1) > 0.5)
        true = f"{-(-moving[0] // every)}" if len(moving) else "no kick"  # the first log frame showing it
        found = ", ".join(str(k.frame) for k in kicks) or "none"
        print(
            f"| {t} | {e0.max():.1e} | {e1.max():.4f} / {e1.mean():.5f} | {e1[exact].max():.1e} | {found} ({true}) |"
            f"  > 1e-3: {100 * (e1 > 1e-3).mean():.0f} %"
        )


if __name__ == "__main__":
    main()
