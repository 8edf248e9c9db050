"""Kicks and robot tracks of an imported log as files: native keyframes and datasets.

Per kick: ``<side>_<unum>_kick<i>.kf.toml`` (20 ms ``reach`` frames, a lead-in from our
standing pose first) and ``<side>_<unum>_kick<i>.npz`` (a dataset, motion/dataset.py), ready
for ``k2p eval`` and ``k2p clone``. Without ``kicks_only``, each robot's every run of
consecutive frames as well, ``<side>_<unum>_run<i>.*``. And ``log.json``: what the log held.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..dataset import build_dataset, save_dataset
from ..errors import ConfigError
from ..fileio import write_atomic
from ..formats import save_motion
from ..joints import limits_rad
from ..sampled import keyframes_from_trajectory
from ..trajectory import Trajectory
from ..world.stand import standing_pose_rad
from .kicks import Kick, KickConfig, cut_kick, find_kicks
from .tracks import LogContent, RobotTrack, interpolation_label, resample


def _within_limits(trajectory: Trajectory) -> tuple[Trajectory, int]:
    """The trajectory clipped to the joint ranges (a simulated joint overshoots its stop by a few
    degrees; a keyframe target there would only be clipped again), and how many values moved."""
    lo, hi = limits_rad(trajectory.robot_type)
    q = np.clip(trajectory.q_rad, lo, hi)
    moved = int(np.sum(q != trajectory.q_rad))
    return replace(trajectory, q_rad=q), moved


def _write_pair(trajectory: Trajectory, stem: Path, log_path: str, extra: dict) -> list[str]:
    trajectory, clipped = _within_limits(trajectory)
    extra = {**extra, "clipped_to_range": clipped}
    motion = keyframes_from_trajectory(trajectory, start_q_rad=standing_pose_rad(trajectory.robot_type), name=stem.name)
    files = [str(f) for f in save_motion(motion, stem.with_name(stem.name + ".kf.toml"), fmt="k2p")]
    dataset = build_dataset(trajectory, source_path=log_path, extra=extra)
    save_dataset(dataset, stem.with_name(stem.name + ".npz"))
    return files + [str(stem.with_name(stem.name + ".npz"))]


def run_trajectory(robot: RobotTrack, rows: np.ndarray, step_s: float, source: str) -> Trajectory:
    """One run of a robot's frames resampled to 50 Hz, from t = 0."""
    grid, q = resample(robot.time_s[rows], robot.q_rad[rows])
    return Trajectory(
        grid - grid[0], q, robot.joint_names, robot.robot_type, interpolation=interpolation_label(step_s), source=source
    )


def export_log(
    content: LogContent, out_dir: str | Path, *, kicks_only: bool = False, config: KickConfig | None = None
) -> dict:
    """Write the kicks (and, unless ``kicks_only``, every run) of ``content``'s robots to ``out_dir``."""
    config = KickConfig() if config is None else config
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ConfigError(f"output {out} exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    kicks = find_kicks(content.robots, content.ball, content.step_s, config)
    written: list[str] = []
    kick_rows = []
    for robot in content.robots:
        label = f"{robot.side}_{robot.unum}"
        own: list[Kick] = [k for k in kicks if (k.side, k.unum) == (robot.side, robot.unum)]
        for i, kick in enumerate(own):
            trajectory = cut_kick(robot, kick, content.step_s, config, source=content.path)
            extra = {"log": content.path, "kick": kick.describe()}
            files = _write_pair(trajectory, out / f"{label}_kick{i}", content.path, extra)
            written += files
            kick_rows.append({**kick.describe(), "files": files, "duration_s": round(trajectory.duration_s, 3)})
        if not kicks_only:
            for i, rows in enumerate(r for r in robot.runs() if len(r) >= 2):
                trajectory = run_trajectory(robot, rows, content.step_s, content.path)
                written += _write_pair(
                    trajectory,
                    out / f"{label}_run{i}",
                    content.path,
                    {"log": content.path, "frames": [int(robot.frame[rows[0]]), int(robot.frame[rows[-1]])]},
                )
    summary = {**content.describe(), "kicks": kick_rows, "files": written}
    write_atomic(out / "log.json", json.dumps(summary, indent=2) + "\n")
    return summary
