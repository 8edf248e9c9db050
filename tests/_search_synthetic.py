"""A synthetic search for the tune tests: a space whose "motion" is its parameter vector and a
runner whose trials are a smooth function of it (no simulator). Run as a script, it is the
process the SIGKILL test kills and resumes:

    python tests/_search_synthetic.py HISTORY OUT OPTIMIZER BUDGET [SLEEP_S]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from k2p.finetune.search.fitness import FitnessConfig
from k2p.finetune.search.optimizers import OptimizerConfig
from k2p.finetune.search.space import Parameter, SearchSpace
from k2p.finetune.search.tune import tune
from k2p.motion.report import TrialResult
from k2p.motion.world import WorldConfig


class SyntheticSpace(SearchSpace):
    kind = "synthetic"

    def __init__(self, n: int = 3) -> None:
        self.parameters = tuple(Parameter(f"p{i}", -2.0, 2.0, 1.5, "1") for i in range(n))

    def motion(self, values):
        return np.asarray(values, dtype=float)

    def save(self, values, path: Path, note: str) -> None:
        Path(path).write_text(" ".join(repr(float(v)) for v in values) + "\n")

    def describe(self) -> dict:
        return {**super().describe(), "robot_type": 0}


class SyntheticRunner:
    """Trial i of candidate x: distance 6 − |x − c|² + 0.1·i, lateral 0; fails where x0 > 1.8."""

    sim = "synthetic"
    world_config = WorldConfig()

    def __init__(self, trials: int = 3, sleep_s: float = 0.0) -> None:
        from k2p.motion.evaluate import Protocol

        self.protocol = Protocol()
        self.trials = trials
        self.sleep_s = sleep_s
        self.centre = np.array([0.3, -0.7, 0.1])

    def run(self, motions, progress=None, offsets=None, configs=None):
        out = []
        for x in motions:
            time.sleep(self.sleep_s)
            d = 6.0 - float(np.sum((x - self.centre[: len(x)]) ** 2))
            ok = x[0] <= 1.8
            out.append([TrialResult(d + 0.1 * i, 0.0, 0.1, 3.0, ok, False) for i in range(self.trials)])
        return out


def run(history: Path, out: Path, optimizer: str, budget: int, sleep_s: float = 0.0, resume: bool = False):
    return tune(
        SyntheticSpace(),
        FitnessConfig(trials=3),
        OptimizerConfig(optimizer, budget, seed=7, popsize=4),
        SyntheticRunner(3, sleep_s),
        history,
        out,
        resume=resume,
    )


if __name__ == "__main__":
    h, o, opt, budget = sys.argv[1:5]
    run(Path(h), Path(o), opt, int(budget), float(sys.argv[5]) if len(sys.argv) > 5 else 0.0, resume=True)
