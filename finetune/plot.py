"""The learning curve of a run as a PNG: kick distance and episode return against samples."""

from __future__ import annotations

from pathlib import Path

from k2p.motion.fileio import atomic_path


def learning_curve(history: list[dict], path: str | Path, title: str = "") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    samples, total = [], 0
    for row in history:
        total += row["samples"]
        samples.append(total)
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4))
    for ax, key, label in zip(
        axes,
        ("kick/distance_m", "reward/episode_return", "kick/fall_rate"),
        ("predicted kick distance [m]", "episode return", "fall rate"),
        strict=True,
    ):
        points = [(s, row[key]) for s, row in zip(samples, history, strict=True) if key in row]
        if points:
            ax.plot(*zip(*points, strict=True), lw=1.5)
        ax.set_xlabel("samples")
        ax.set_title(label, fontsize=10)
        ax.grid(alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=90, format="png")
    plt.close(fig)
