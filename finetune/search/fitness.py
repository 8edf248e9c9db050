"""The fitness of a candidate kick: the mean over several protocol trials of a per-trial score,
failures punished hard, minus a multiple of the scores' standard deviation (docs/search.md).

Per trial i, with forward distance d_i and lateral error y_i (the protocol's ``distance_m`` and
``lateral_m``), and ok_i = the kick counted (ball faster than 0.5 m/s) and the robot did not fall:

    s_i = d_i − κ·|y_i|      if ok_i
    s_i = −P                 otherwise

    F = mean(s) − λ·std(s)   (population standard deviation over the N trials)

κ = ``lateral_weight`` (default 0.5), P = ``failure_penalty_m`` (default 5 m), λ =
``std_weight`` (default 0.5). Larger F is better; the optimisers minimise −F.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from k2p.motion.errors import ConfigError
from k2p.motion.report import TrialResult


@dataclass(frozen=True)
class FitnessConfig:
    """How a candidate is scored (see the module docstring for the formula)."""

    trials: int = 5
    """Protocol trials per candidate (the same ball offsets for every candidate)."""
    trial_seed: int = 1000
    """Seed of the trials' ball offsets; not the evaluation seed 0, so the final 100-kick
    evaluation sees kicks the search never did."""
    failure_penalty_m: float = 5.0
    std_weight: float = 0.5
    lateral_weight: float = 0.5

    def __post_init__(self) -> None:
        if not (isinstance(self.trials, int) and self.trials >= 1):
            raise ConfigError(f"fitness trials must be an integer >= 1, got {self.trials!r}")
        for name in ("failure_penalty_m", "std_weight", "lateral_weight"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"fitness {name} must be a number >= 0, got {value!r}")

    def to_dict(self) -> dict:
        return asdict(self)


def trial_score(result: TrialResult, config: FitnessConfig) -> float:
    """s_i of one trial [m]."""
    if not result.counted or result.fell:
        return -config.failure_penalty_m
    return result.distance_m - config.lateral_weight * abs(result.lateral_m)


@dataclass(frozen=True)
class Fitness:
    """F and the figures it came from."""

    value: float
    score_mean: float
    score_std: float
    distance_mean_m: float
    failures: int
    trials: int

    def to_dict(self) -> dict:
        return asdict(self)


def fitness(results: Sequence[TrialResult], config: FitnessConfig) -> Fitness:
    """F = mean(s) − λ·std(s) over the trials (module docstring)."""
    if not results:
        raise ConfigError("a fitness needs at least one trial")
    scores = np.array([trial_score(r, config) for r in results])
    mean, std = float(scores.mean()), float(scores.std())
    return Fitness(
        value=mean - config.std_weight * std,
        score_mean=mean,
        score_std=std,
        distance_mean_m=float(np.mean([r.distance_m for r in results])),
        failures=int(sum(not r.counted or r.fell for r in results)),
        trials=len(results),
    )
