"""The optimisers of ``k2p tune``, all well-kept library code working on the unit box [0, 1]^n:

* ``sa``: ``scipy.optimize.dual_annealing`` with ``no_local_search=True`` (generalized simulated
  annealing without the L-BFGS-B polish, whose finite differences would waste evaluations on a
  noisy, piecewise-constant kick fitness); one candidate at a time.
* ``ga``: ``scipy.optimize.differential_evolution`` (scipy has no genetic algorithm; DE is the
  evolutionary population method it keeps), ``updating="deferred"`` so that a whole generation
  is evaluated as one parallel batch, ``polish=False``, no convergence stop (``tol=0``).
* ``cma``: pycma's ``CMAEvolutionStrategy`` (ask/tell, bounds [0, 1], σ0 = 0.25), one
  generation per batch. pycma's seed 0 means "from the clock", so it gets ``seed + 1``.

Each optimiser minimises ``loss(batch of unit points) -> losses`` and starts from ``x0`` (the
file's values). The budget (number of candidate evaluations) is enforced by the loss itself: it
raises ``BudgetSpent`` once the budget is used, which ends the optimiser; the caller keeps the
best candidate. A seeded run repeats exactly (the loss must be deterministic, as the kick world
is, or replayed from a journal, as a resumed run is).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from k2p.motion.errors import ConfigError

OPTIMIZERS: tuple[str, ...] = ("sa", "ga", "cma")

BatchLoss = Callable[[np.ndarray], np.ndarray]
"""(k, n) unit points -> (k,) losses (lower is better)."""


class BudgetSpent(Exception):
    """Raised by the loss when the evaluation budget is used up."""


@dataclass(frozen=True)
class OptimizerConfig:
    name: str = "cma"
    budget: int = 100
    """Candidate evaluations (each is ``trials`` protocol kicks)."""
    seed: int = 0
    popsize: int = 0
    """Candidates per generation for ga and cma; 0: pycma's default 4 + ⌊3 ln n⌋ for both."""
    sigma0: float = 0.25
    """cma: initial step in the unit box."""

    def __post_init__(self) -> None:
        if self.name not in OPTIMIZERS:
            raise ConfigError(f"optimizer {self.name!r}; valid: {', '.join(OPTIMIZERS)}")
        if not (isinstance(self.budget, int) and self.budget >= 1):
            raise ConfigError(f"budget must be an integer >= 1, got {self.budget!r}")
        if not (isinstance(self.popsize, int) and self.popsize >= 0):
            raise ConfigError(f"popsize must be an integer >= 0, got {self.popsize!r}")
        if not (math.isfinite(self.sigma0) and 0 < self.sigma0 <= 1):
            raise ConfigError(f"sigma0 must be in (0, 1], got {self.sigma0!r}")

    def population(self, n: int) -> int:
        return self.popsize or 4 + int(3 * math.log(n))

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "budget": self.budget,
            "seed": self.seed,
            "popsize": self.popsize,
            "sigma0": self.sigma0,
        }


def optimize(loss: BatchLoss, x0: np.ndarray, config: OptimizerConfig) -> None:
    """Run the configured optimiser on ``loss`` from ``x0`` until the budget is spent (or the
    optimiser stops by itself). The caller records every evaluation (the loss sees them all)."""
    x0 = np.clip(np.asarray(x0, dtype=float), 0.0, 1.0)
    try:
        _RUNNERS[config.name](loss, x0, config)
    except BudgetSpent:
        pass


def _sa(loss: BatchLoss, x0: np.ndarray, config: OptimizerConfig) -> None:
    from scipy.optimize import dual_annealing

    n = len(x0)
    dual_annealing(
        lambda u: float(loss(u[None, :])[0]),
        [(0.0, 1.0)] * n,
        x0=x0,
        rng=config.seed,
        no_local_search=True,
        maxiter=10**9,
        maxfun=10**9,
    )


def _ga(loss: BatchLoss, x0: np.ndarray, config: OptimizerConfig) -> None:
    from scipy.optimize import differential_evolution

    n = len(x0)
    multiplier = max(1, math.ceil(config.population(n) / n))

    def batch_map(_func, points) -> list[float]:
        return list(loss(np.array(list(points))))

    differential_evolution(
        lambda u: 0.0,
        [(0.0, 1.0)] * n,
        x0=x0,
        rng=config.seed,
        popsize=multiplier,
        maxiter=10**9,
        tol=0.0,
        atol=0.0,
        polish=False,
        updating="deferred",
        workers=batch_map,
    )


def _cma(loss: BatchLoss, x0: np.ndarray, config: OptimizerConfig) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pycma warns that matplotlib is missing (plots only)
        import cma

    options = {
        "seed": config.seed + 1,
        "bounds": [0.0, 1.0],
        "popsize": config.population(len(x0)),
        "verbose": -9,
        "tolfun": 0.0,
        "tolfunhist": 0.0,
        "tolflatfitness": 10**9,
        "tolx": 1e-12,
        "maxfevals": 10**9,
    }
    es = cma.CMAEvolutionStrategy(list(x0), config.sigma0, options)
    while not es.stop():
        points = es.ask()
        es.tell(points, list(loss(np.array(points))))


_RUNNERS = {"sa": _sa, "ga": _ga, "cma": _cma}
