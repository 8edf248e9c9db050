"""Paired experiments: the same small experiments in our MuJoCo world and in SimSpark, and the
table that compares them (``k2p fidelity``)."""

from .backend import MujocoSimulator, Simulator
from .experiments import Figure, run_experiments

__all__ = ["Figure", "MujocoSimulator", "Simulator", "run_experiments"]
