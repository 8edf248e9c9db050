"""The demo's comparison: one row per kick source in the style of the published tables
(accuracy, distance mean ± std, max height, distance of the counted kicks, lateral, falls, seed),
a share of the keyframe kick's distance, and a SimSpark column when the league's server ran the
same trials. Pure: KickReports in, rows, Markdown and JSON out."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass

from k2p.motion.errors import FormatError
from k2p.motion.report import KickReport, TrialResult

BASELINE = "keyframes"
"""The row every other row's distance is compared with."""


@dataclass(frozen=True)
class SimFigures:
    """A source's figures in one simulator. Fractions in [0, 1], lengths in metres."""

    trials: int
    seed: int
    accuracy: float
    distance_mean_m: float
    distance_std_m: float
    counted_mean_m: float
    counted_std_m: float
    height_max_mean_m: float
    lateral_mean_m: float
    lateral_abs_mean_m: float
    fall_rate: float

    @classmethod
    def of(cls, report: KickReport) -> SimFigures:
        return cls(
            trials=report.trials,
            seed=report.seed,
            accuracy=report.accuracy,
            distance_mean_m=report.distance_mean_m,
            distance_std_m=report.distance_std_m,
            counted_mean_m=report.distance_counted_mean_m,
            counted_std_m=report.distance_counted_std_m,
            height_max_mean_m=report.height_max_mean_m,
            lateral_mean_m=report.lateral_mean_m,
            lateral_abs_mean_m=report.lateral_abs_mean_m,
            fall_rate=report.fall_rate,
        )


@dataclass(frozen=True)
class ComparisonRow:
    source: str
    kick_world: SimFigures
    share_of_baseline: float | None
    """Mean distance over the baseline's mean distance in the kick world (None without a
    baseline row or when the baseline's mean distance is not positive)."""
    simspark: SimFigures | None = None


def comparison_rows(
    kick_world: Mapping[str, KickReport], simspark: Mapping[str, KickReport] | None = None
) -> list[ComparisonRow]:
    """Rows in the order of ``kick_world``; ``simspark`` may hold some or all of the sources."""
    simspark = simspark or {}
    base = kick_world.get(BASELINE)
    base_m = base.distance_mean_m if base is not None else 0.0
    rows = []
    for name, report in kick_world.items():
        share = report.distance_mean_m / base_m if base_m > 0 else None
        ss = simspark.get(name)
        rows.append(ComparisonRow(name, SimFigures.of(report), share, SimFigures.of(ss) if ss is not None else None))
    return rows


def _pct(fraction: float) -> str:
    return f"{100 * fraction:.0f} %"


def _pm(mean: float, std: float) -> str:
    return f"{mean:.2f} ± {std:.2f}"


def _sim_cell(f: SimFigures | None) -> str:
    if f is None:
        return "–"
    return f"{_pct(f.accuracy)}, {_pm(f.distance_mean_m, f.distance_std_m)} m, falls {_pct(f.fall_rate)}"


COLUMNS: tuple[str, ...] = (
    "source",
    "accuracy",
    "distance [m]",
    "max height [m]",
    "counted kicks [m]",
    "lateral, mean / mean abs [m]",
    "falls",
    "seed",
    "distance vs keyframes",
)


def markdown_table(rows: list[ComparisonRow]) -> str:
    """The table in Markdown; the SimSpark column only when some row has SimSpark figures."""
    with_ss = any(r.simspark is not None for r in rows)
    ss_trials = sorted({r.simspark.trials for r in rows if r.simspark is not None})
    header = list(COLUMNS)
    if with_ss:
        header.append(f"SimSpark ({'/'.join(map(str, ss_trials))} kicks)")
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        f = r.kick_world
        cells = [
            r.source,
            _pct(f.accuracy),
            _pm(f.distance_mean_m, f.distance_std_m),
            f"{f.height_max_mean_m:.2f}",
            _pm(f.counted_mean_m, f.counted_std_m),
            f"{f.lateral_mean_m:+.2f} / {f.lateral_abs_mean_m:.2f}",
            _pct(f.fall_rate),
            str(f.seed),
            "–" if r.share_of_baseline is None else _pct(r.share_of_baseline),
        ]
        if with_ss:
            cells.append(_sim_cell(r.simspark))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def rows_as_json(rows: list[ComparisonRow]) -> list[dict]:
    return [asdict(r) for r in rows]


def report_from_dict(data: dict, where: str = "") -> KickReport:
    """A ``KickReport`` back from ``KickReport.to_dict(with_trials=True)``."""
    try:
        fields = dict(data)
        trials = tuple(
            TrialResult(**{**t, "ball_offset_m": tuple(t.get("ball_offset_m", (0.0, 0.0)))})
            for t in fields.pop("results", ())
        )
        return KickReport(**fields, results=trials)
    except (TypeError, ValueError) as exc:
        raise FormatError(where or "report", None, f"not a k2p evaluation report ({exc})") from None
