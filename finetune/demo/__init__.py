"""``k2p demo``: the whole idea in one run. Our default kick becomes a dataset, a clone and a
fine-tuned kick; the three kick under one protocol and the same trial seeds, in the kick world
and (when a server is found) in SimSpark, and are compared in a table, plots and the viewer.

One concept per module: ``config`` (DemoConfig, the full and quick budgets, the fine-tuning
settings), ``stages`` (content-checked stamps that make a run resumable), ``pipeline`` (the
stages in order), ``report`` (the comparison table), ``plots`` (the PNGs).
"""

from __future__ import annotations

from .config import FULL, QUICK, DemoConfig, demo_config
from .pipeline import SIMSPARK_CHOICES, Demo, DemoResult, run_demo

__all__ = ["FULL", "QUICK", "SIMSPARK_CHOICES", "Demo", "DemoConfig", "DemoResult", "demo_config", "run_demo"]
