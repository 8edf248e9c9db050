"""The search loop of ``k2p tune``: a seeded optimiser over a search space, scored by the
fitness of protocol trials, recorded in a journal (resumable), the best written as it improves.

Evaluation 0 is the file's own values (the base; not counted in the budget); then the optimiser
spends ``budget`` evaluations. The best candidate is written to ``out`` whenever it improves, so a
usable result is on disk at every moment, and again at the end.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .evaluator import TrialRunner
from .fitness import FitnessConfig, fitness
from .journal import Journal
from .optimizers import BudgetSpent, OptimizerConfig, optimize
from .space import SearchSpace


@dataclass(frozen=True)
class TuneResult:
    best: dict
    """The journal entry of the best candidate (values, fitness figures)."""
    base: dict
    """The journal entry of the file's own values."""
    evaluations: int
    """Optimiser evaluations (the base not included)."""
    replayed: int
    """Evaluations answered from the history of an earlier session (``--resume``)."""
    wall_s: float
    """Wall time of all evaluations over all sessions [s]."""


def run_header(
    space: SearchSpace, fitness_config: FitnessConfig, optimizer: OptimizerConfig, runner: TrialRunner
) -> dict:
    """The settings that make a run (a resumed run must have the same)."""
    return {
        "space": space.describe(),
        "fitness": fitness_config.to_dict(),
        "optimizer": optimizer.to_dict(),
        "sim": runner.sim,
        "world": dataclasses.asdict(runner.world_config),
        "protocol": dataclasses.asdict(runner.protocol),
    }


def tune(
    space: SearchSpace,
    fitness_config: FitnessConfig,
    optimizer: OptimizerConfig,
    runner: TrialRunner,
    history: Path,
    out: Path,
    *,
    resume: bool = False,
    progress: Callable[[int, dict], None] | None = None,
    note: str = "",
) -> TuneResult:
    """Run the search (module docstring). ``progress(n, best_entry)`` after each batch of n."""
    header = run_header(space, fitness_config, optimizer, runner)
    journal = Journal.resume(history, header) if resume else Journal(history, header)
    recorded = len(journal.entries)
    state = {"count": 0, "best": -np.inf}

    def evaluate(units: np.ndarray, first: int, role: str) -> list[dict]:
        entries = [journal.replayed(first + k, u) for k, u in enumerate(units)]
        new = [k for k, e in enumerate(entries) if e is None]
        if new:
            start = time.perf_counter()
            values = [space.values(units[k]) for k in new]
            trials = runner.run([space.motion(v) for v in values])
            for k, v, results in zip(new, values, trials, strict=True):
                entries[k] = {
                    "i": first + k,
                    "role": role,
                    "unit": [float(x) for x in units[k]],
                    "values": space.named(v),
                    "fitness": fitness(results, fitness_config).to_dict(),
                    "distance_m": [round(r.distance_m, 4) for r in results],
                }
                journal.add(entries[k])
            journal.wall_s += time.perf_counter() - start
            journal.save()
        best = journal.best()
        if best is not None and best["fitness"]["value"] > state["best"]:
            state["best"] = best["fitness"]["value"]
            space.save(np.array(list(best["values"].values())), out, _note(note, best, header))
        if progress is not None:
            progress(len(units), best)
        return entries

    base = evaluate(space.unit(space.base)[None, :], 0, "base")[0]

    def loss(units: np.ndarray) -> np.ndarray:
        units = np.atleast_2d(np.asarray(units, dtype=float))
        room = optimizer.budget - state["count"]
        if room <= 0:
            raise BudgetSpent
        take = units[:room]
        entries = evaluate(take, 1 + state["count"], "search")
        state["count"] += len(take)
        if len(take) < len(units):
            raise BudgetSpent
        return np.array([-e["fitness"]["value"] for e in entries])

    optimize(loss, space.unit(space.base), optimizer)
    journal.save(done=True)
    best = journal.best()
    space.save(np.array(list(best["values"].values())), out, _note(note, best, header))
    return TuneResult(
        best=best,
        base=base,
        evaluations=state["count"],
        replayed=min(recorded, 1 + state["count"]),
        wall_s=journal.wall_s,
    )


def _note(note: str, best: dict, header: dict) -> str:
    opt, fit = header["optimizer"], header["fitness"]
    figures = best["fitness"]
    return (
        f"{note}tuned by k2p tune ({opt['name']}, budget {opt['budget']}, seed {opt['seed']}, {fit['trials']} "
        f"trials per candidate, trial seed {fit['trial_seed']}, sim {header['sim']}): evaluation {best['i']}, "
        f"fitness {figures['value']:.3f}, mean distance {figures['distance_mean_m']:.2f} m, "
        f"{figures['failures']} failures; docs/search.md"
    )
