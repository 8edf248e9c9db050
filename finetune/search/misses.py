"""How close a kick table's choices put the ball: kicks at random targets inside the table's reach.

Targets: a seeded draw of a source, a strength, an offset and an angle, uniform in a grid cell
whose corners all succeeded and in the angle range; the target is the table's predicted rest
point of that draw (so it lies inside the table's reach and off the grid points). The table is
queried for each target, each choice is kicked once under the protocol (trial k from ball offset
k of the trial seed), and the miss is the distance of the ball's rest point, turned by the
chosen angle, from the target.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from k2p.motion.keyframe import KeyframeMotion

from .evaluator import TrialRunner
from .query import TableQuery
from .variants import scaled_kick, turned


@dataclass(frozen=True)
class MissReport:
    targets: int
    median_m: float
    mean_m: float
    p90_m: float
    max_m: float
    predicted_median_m: float
    """Median of the table's own predicted misses (interpolation and angle clipping only)."""
    rows: tuple[dict, ...] = ()

    def to_dict(self, with_rows: bool = False) -> dict:
        out = dataclasses.asdict(self)
        if not with_rows:
            out.pop("rows")
        return out


def random_targets(query: TableQuery, n: int, seed: int) -> np.ndarray:
    """(n, 2) targets inside the table's reach (module docstring)."""
    rng = np.random.default_rng(seed)
    t = query.table
    cells = [np.argwhere(query.good_cells(i)) for i in range(len(t.sources))]
    sources = [i for i, c in enumerate(cells) if len(c)]
    out = []
    for _ in range(n):
        i = sources[rng.integers(len(sources))]
        si, oi = cells[i][rng.integers(len(cells[i]))]
        s = rng.uniform(t.strength[si], t.strength[si + 1])
        o = rng.uniform(t.offset_m[oi], t.offset_m[oi + 1])
        a = rng.uniform(*t.angle_rad)
        out.append(query.predicted_rest(i, s, o, a))
    return np.array(out)


def measure_misses(
    query: TableQuery,
    motions: Sequence[KeyframeMotion],
    runner: TrialRunner,
    targets: np.ndarray,
    *,
    lob: bool = False,
    progress: Callable[[int], None] | None = None,
) -> MissReport:
    """Kick each target once with the table's choice (module docstring)."""
    t = query.table
    choices = [query.query(tuple(x), lob=lob) for x in targets]
    frames = t.header["kick_frames"]
    jobs = []
    for k, c in enumerate(choices):
        first, last = frames[c.source_index]
        motion = scaled_kick(motions[c.source_index], c.strength, first - 1, last - 1)
        config = dataclasses.replace(runner.world_config, ball_lateral_m=c.offset_m)
        jobs.append((motion, config, runner.offsets[k % len(runner.offsets)]))
    results = runner.run_trials(jobs, progress)
    rows, misses = [], []
    for x, c, r in zip(targets, choices, results, strict=True):
        rest = turned(np.array([r.distance_m, r.lateral_m]), c.angle_rad)
        miss = float(np.linalg.norm(rest - x))
        misses.append(miss)
        rows.append(
            {
                "target_m": [float(v) for v in x],
                "choice": c.to_dict(),
                "rest_m": [float(v) for v in rest],
                "miss_m": miss,
                "counted": r.counted,
                "fell": r.fell,
            }
        )
    m = np.array(misses)
    return MissReport(
        len(m),
        float(np.median(m)),
        float(m.mean()),
        float(np.percentile(m, 90)),
        float(m.max()),
        float(np.median([c.predicted_miss_m for c in choices])),
        tuple(rows),
    )
