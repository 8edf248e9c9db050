"""KickReport: the numbers of the evaluation protocol, as the published tables give them."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass

import numpy as np

from .errors import ConfigError
from .joints import RobotId


@dataclass(frozen=True)
class TrialResult:
    """One kick. Distances are along the kick direction (world +x) from the ball's start."""

    distance_m: float
    """Ball travel along the kick direction when it stopped (or the episode ended) [m]."""
    lateral_m: float
    """Sideways offset of the ball's rest point, + to the left [m]."""
    height_max_m: float
    """Highest point of the ball's bottom above the ground [m]."""
    launch_speed_m_s: float
    """Peak ball speed after contact [m/s]."""
    counted: bool
    """The ball left faster than 0.5 m/s (the protocol's "accurate" kick)."""
    fell: bool
    """The robot was not upright 1 s after the kick ended."""
    ball_offset_m: tuple[float, float] = (0.0, 0.0)
    """The start offset of the ball in this trial (x, y) [m]."""


@dataclass(frozen=True)
class KickReport:
    """Summary over N trials. ``accuracy`` and ``fall_rate`` are fractions in [0, 1]."""

    source: str
    robot_type: RobotId
    trials: int
    seed: int
    accuracy: float
    distance_mean_m: float
    distance_std_m: float
    distance_counted_mean_m: float
    distance_counted_std_m: float
    lateral_mean_m: float
    lateral_abs_mean_m: float
    height_max_mean_m: float
    fall_rate: float
    results: tuple[TrialResult, ...] = ()
    foot: str = "right"
    """The kicking foot the ball was placed in front of (``Protocol.foot``, found from the motion
    when ``auto``)."""

    @classmethod
    def from_results(
        cls, source: str, robot_type: RobotId, seed: int, results: list[TrialResult], foot: str = "right"
    ) -> KickReport:
        if not results:
            raise ConfigError(f"a report needs at least one trial; {source!r} has none")
        d = np.array([r.distance_m for r in results])
        lat = np.array([r.lateral_m for r in results])
        counted = np.array([r.counted for r in results])
        dc = d[counted]
        return cls(
            source=source,
            robot_type=robot_type,
            trials=len(results),
            seed=seed,
            accuracy=float(counted.mean()),
            distance_mean_m=float(d.mean()),
            distance_std_m=float(d.std()),
            distance_counted_mean_m=float(dc.mean()) if dc.size else 0.0,
            distance_counted_std_m=float(dc.std()) if dc.size else 0.0,
            lateral_mean_m=float(lat.mean()),
            lateral_abs_mean_m=float(np.abs(lat).mean()),
            height_max_mean_m=float(np.mean([r.height_max_m for r in results])),
            fall_rate=float(np.mean([r.fell for r in results])),
            results=tuple(results),
            foot=foot,
        )

    def to_dict(self, with_trials: bool = False) -> dict:
        out = asdict(self)
        if not with_trials:
            out.pop("results")
        return out

    def to_json(self, with_trials: bool = False) -> str:
        return json.dumps(self.to_dict(with_trials), indent=2)

    def summary_line(self) -> str:
        return (
            f"{self.source} ({self.foot} foot): accuracy {100 * self.accuracy:.0f} %, distance "
            f"{self.distance_mean_m:.2f} ± {self.distance_std_m:.2f} m "
            f"(counted {self.distance_counted_mean_m:.2f} m), "
            f"lateral {self.lateral_mean_m:+.2f} m (|{self.lateral_abs_mean_m:.2f}|), height "
            f"{self.height_max_mean_m:.2f} m, falls {100 * self.fall_rate:.0f} %, {self.trials} trials, "
            f"seed {self.seed}"
        )
