"""The demo's pictures as PNGs (matplotlib, Agg, written atomically): where each source's balls
came to rest, and the joint angles of the kicking leg in trial 0, keyframe vs clone vs
fine-tuned. (The learning curve is ``finetune.plot.learning_curve``.)"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from k2p.motion.fileio import atomic_path
from k2p.motion.report import KickReport
from k2p.motion.rollout import Rollout
from k2p.motion.viewer.layout import source_color
from k2p.motion.viewer.plots import kick_window_s

LEG_JOINTS: tuple[str, ...] = ("1", "2", "3", "4", "5", "6")
"""The six leg joints, after the leg's prefix (``rlj``/``llj``): hip yaw-pitch, hip roll, hip
pitch, knee, ankle pitch, ankle roll."""
LEG_JOINT_NAMES: tuple[str, ...] = ("hip yaw-pitch", "hip roll", "hip pitch", "knee", "ankle pitch", "ankle roll")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _rgb(index: int) -> tuple[float, float, float]:
    r, g, b = source_color(index)
    return r / 255, g / 255, b / 255


def _save(fig, path: Path) -> None:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=90, format="png")


def landing_points(panels: Mapping[str, Mapping[str, KickReport]], path: str | Path) -> None:
    """One panel per simulator (``{"kick world": {source: report}, "SimSpark": ...}``): every
    trial's rest point relative to the ball's start, distance along the kick against lateral
    (+ left), with each source's mean marked. The reports need their trials."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(panels), figsize=(6.2 * len(panels), 4.4), squeeze=False)
    for ax, (sim, reports) in zip(axes[0], panels.items(), strict=True):
        for i, (name, report) in enumerate(reports.items()):
            d = np.array([t.distance_m for t in report.results])
            lat = np.array([t.lateral_m for t in report.results])
            ax.scatter(d, lat, s=14, alpha=0.55, color=_rgb(i), label=f"{name} ({report.trials})")
            ax.scatter([d.mean()], [lat.mean()], s=120, marker="+", color=_rgb(i), linewidths=2)
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_xlabel("distance along the kick [m]")
        ax.set_ylabel("lateral, + left [m]")
        ax.set_title(f"ball rest points: {sim}", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    _save(fig, path)
    plt.close(fig)


def joint_trajectories(rollouts: Mapping[str, Rollout], foot: str, path: str | Path) -> None:
    """The kicking leg's six joints [deg] over the kick window (``viewer.plots.kick_window_s``),
    one line per source, all from the same start (trial 0)."""
    plt = _pyplot()
    prefix = "rlj" if foot == "right" else "llj"
    t0, t1 = kick_window_s(list(rollouts.values()))
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.2), sharex=True)
    for ax, joint, label in zip(axes.ravel(), LEG_JOINTS, LEG_JOINT_NAMES, strict=True):
        name = prefix + joint
        for i, (source, r) in enumerate(rollouts.items()):
            k = r.joint_names.index(name)
            ax.plot(r.time_s, np.degrees(r.q_rad[:, k]), color=_rgb(i), lw=1.4, label=source)
        ax.set_xlim(t0, t1)
        ax.set_title(f"{name} ({label})", fontsize=10)
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("time [s]")
    for ax in axes[:, 0]:
        ax.set_ylabel("joint angle [deg]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f"kicking ({foot}) leg, trial 0: executed joint angles in the kick world", fontsize=10)
    fig.tight_layout()
    _save(fig, path)
    plt.close(fig)
