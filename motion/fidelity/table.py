"""The fidelity table: text for the terminal, JSON and Markdown files, and the MuJoCo-against-
SimSpark picture (one point per figure, the line y = x)."""

from __future__ import annotations

import io
import json
from collections.abc import Sequence

import numpy as np

from .experiments import Figure

SIMS: tuple[str, str] = ("mujoco", "simspark")


def _fmt(x: float | None, unit: str = "") -> str:
    if x is None or not np.isfinite(x):
        return "—"
    if unit == "fraction":
        return f"{100 * x:.0f} %"
    return f"{x:.3f}" if abs(x) < 100 else f"{x:.1f}"


def _difference(f: Figure) -> str:
    d = f.difference()
    if d is None:
        return "—"
    if f.rule == "relative":
        return f"{100 * d:+.1f} %"
    if f.rule == "rms":
        return f"RMS {d:.4f}"
    if f.unit == "fraction":
        return f"{100 * d:+.0f} pts"
    return f"{d:+.3f}"


def _bound(f: Figure) -> str:
    return {
        "relative": f"±{100 * f.bound:g} %",
        "absolute": f"±{f.bound:g}",
        "rms": f"RMS ≤ {f.bound:g}",
        "sign": "same side",
        "outcome": "same outcome",
        "report": "",
    }[f.rule]


def _agrees(f: Figure) -> str:
    a = f.agrees()
    return "" if a is None else ("yes" if a else "NO")


def rows(figures: Sequence[Figure]) -> list[list[str]]:
    return [
        [
            f.experiment,
            f.name,
            f.unit,
            _fmt(f.values.get(SIMS[0]), f.unit),
            _fmt(f.values.get(SIMS[1]), f.unit),
            _difference(f),
            _bound(f),
            _agrees(f),
        ]
        for f in figures
    ]


HEADER = ["experiment", "figure", "unit", "MuJoCo", "SimSpark", "difference", "bound", "agrees"]


def text_table(figures: Sequence[Figure]) -> str:
    table = [HEADER, *rows(figures)]
    widths = [max(len(r[i]) for r in table) for i in range(len(HEADER))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in table)


def markdown_table(figures: Sequence[Figure]) -> str:
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    lines += ["| " + " | ".join(r) + " |" for r in rows(figures)]
    return "\n".join(lines) + "\n"


def summary(figures: Sequence[Figure]) -> dict:
    judged = [f for f in figures if f.agrees() is not None]
    return {"figures": len(figures), "compared": len(judged), "agree": sum(bool(f.agrees()) for f in judged)}


def to_json(figures: Sequence[Figure], extra: dict) -> str:
    return json.dumps({**extra, "summary": summary(figures), "figures": [f.to_dict() for f in figures]}, indent=2)


def png(figures: Sequence[Figure]) -> bytes:
    """MuJoCo (y) against SimSpark (x) for every figure both have, by experiment kind; the line
    y = x. Axes are symmetric-log so that metres, degrees and radians share one picture."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    paired = [f for f in figures if all(np.isfinite(f.values.get(s, np.nan)) for s in SIMS)]
    fig, ax = plt.subplots(figsize=(7.5, 7.5), dpi=110)
    kinds = sorted({f.experiment.split(" ")[0] for f in paired})
    markers = dict(zip(kinds, "osD^vP*Xh<>", strict=False))
    for kind in kinds:
        pts = [f for f in paired if f.experiment.split(" ")[0] == kind]
        x = np.array([f.values[SIMS[1]] for f in pts])
        y = np.array([f.values[SIMS[0]] for f in pts])
        agree = np.array([bool(f.agrees()) for f in pts])
        ax.scatter(x[agree], y[agree], marker=markers[kind], s=36, label=f"{kind} (agrees)", alpha=0.85)
        if (~agree).any():
            ax.scatter(
                x[~agree],
                y[~agree],
                marker=markers[kind],
                s=36,
                facecolors="none",
                edgecolors="red",
                label=f"{kind} (differs)",
            )
    values = [abs(v) for f in paired for v in f.values.values()] or [1.0]
    lim = 1.2 * max(values)
    ax.plot([-lim, lim], [-lim, lim], color="grey", lw=1, label="y = x")
    ax.set_xscale("symlog", linthresh=0.05)
    ax.set_yscale("symlog", linthresh=0.05)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_xlabel("SimSpark 0.7.3")
    ax.set_ylabel("k2p MuJoCo world")
    ax.set_title("k2p fidelity: one point per figure (m, m/s, deg, rad, fraction)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()
