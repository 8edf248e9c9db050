"""Training samples for a clone network, built from a dataset's arrays.

Every sample is one instant of the executed trajectory: the network's input at that instant
(time, phase, or time + measured state) and what it should output (joint angles and the ended
flag). The ``time``/``phase`` nets learn q(t) itself; the ``state`` net learns q(t + 2 cycles)
from (t, q(t), qd(t)): the pose that a command sent at t reaches (the server applies it one
cycle late, and it acts for one cycle), i.e. the target of the reach law (imitation/policy.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from k2p.motion.errors import ConfigError

from .network import INPUT_KINDS, STATE_LOOKAHEAD_CYCLES


@dataclass(frozen=True)
class CloneSamples:
    """Inputs (N, n_inputs) in raw units, targets (N, J) [rad], flags (N,) in {0, 1}, in time
    order."""

    x: np.ndarray
    q_rad: np.ndarray
    time_s: np.ndarray
    """(N,) time of each sample from the motion's start [s]."""
    end_flag: np.ndarray
    duration_s: float
    """Time span of the inputs [s]; for the phase net, the time at which phase reaches 1."""
    input: str
    state_mean: np.ndarray | None = None
    """(2J,) mean of the measured q, qd inputs (state variant only)."""
    state_std: np.ndarray | None = None
    """(2J,) spread of the measured q, qd inputs (state variant only)."""

    @property
    def n(self) -> int:
        return len(self.x)


def samples_from_arrays(
    time_s: np.ndarray,
    phase: np.ndarray,
    q_rad: np.ndarray,
    qd_rad_s: np.ndarray,
    end_flag: np.ndarray,
    input: str = "time",
    cycle_s: float = 0.02,
    state_q_rad: np.ndarray | None = None,
    state_qd_rad_s: np.ndarray | None = None,
) -> CloneSamples:
    """Build the samples for one input kind from a dataset's arrays (see the module docstring).
    The state net's inputs are ``state_q_rad``/``state_qd_rad_s`` when given (measured poses
    beside a path to learn), else ``q_rad``/``qd_rad_s``."""
    if input not in INPUT_KINDS:
        raise ConfigError(f"clone input {input!r} is not known; valid: {', '.join(INPUT_KINDS)}")
    t = np.asarray(time_s, dtype=float)
    q = np.asarray(q_rad, dtype=float)
    qd = np.asarray(qd_rad_s, dtype=float)
    end = np.asarray(end_flag, dtype=float)
    if t.ndim != 1 or len(t) < 2:
        raise ConfigError(f"a dataset needs at least 2 samples, got time_s of shape {t.shape}")
    if q.shape[0] != len(t) or qd.shape != q.shape or end.shape != t.shape or np.shape(phase) != t.shape:
        raise ConfigError(
            f"dataset arrays disagree: time_s {t.shape}, phase {np.shape(phase)}, q_rad {q.shape}, "
            f"qd_rad_s {qd.shape}, end_flag {end.shape}"
        )
    t = t - t[0]
    duration = float(t[-1])
    if input == "phase":
        # The phase net's "duration" is the motion's (phase 1), without the final hold.
        ph = np.asarray(phase, dtype=float)
        at_one = np.flatnonzero(ph >= 1 - 1e-9)
        motion_s = float(t[at_one[0]]) if at_one.size else duration
        return CloneSamples(ph[:, None], q, t, end, motion_s, input)
    if input == "time":
        return CloneSamples(t[:, None], q, t, end, duration, input)
    q_next = np.stack([np.interp(t + STATE_LOOKAHEAD_CYCLES * cycle_s, t, q[:, j]) for j in range(q.shape[1])], axis=1)
    sq = q if state_q_rad is None else np.asarray(state_q_rad, dtype=float)
    sqd = qd if state_qd_rad_s is None else np.asarray(state_qd_rad_s, dtype=float)
    if sq.shape != q.shape or sqd.shape != q.shape:
        raise ConfigError(f"state arrays have shapes {sq.shape}, {sqd.shape}; expected {q.shape}")
    state = np.concatenate([sq, sqd], axis=1)
    x = np.concatenate([t[:, None], state], axis=1)
    return CloneSamples(x, q_next, t, end, duration, input, state.mean(axis=0), state.std(axis=0))


def samples_from_dataset(dataset, input: str = "time", cycle_s: float = 0.02) -> CloneSamples:
    """Samples from a ``k2p.motion.dataset.Dataset`` (fits its trajectory ``q_rad``)."""
    return samples_from_arrays(
        dataset.time_s, dataset.phase, dataset.q_rad, dataset.qd_rad_s, dataset.end_flag, input, cycle_s
    )


def samples_from_training_arrays(arrays, input: str = "time", cycle_s: float = 0.02) -> CloneSamples:
    """Samples from ``targets.TrainingArrays`` (a dataset's path or the world-command path)."""
    return samples_from_arrays(
        arrays.time_s,
        arrays.phase,
        arrays.q_rad,
        arrays.qd_rad_s,
        arrays.end_flag,
        input,
        cycle_s,
        arrays.state_q_rad,
        arrays.state_qd_rad_s,
    )


def augment_state(
    samples: CloneSamples,
    copies: int = 16,
    noise_q_rad: float = 0.2,
    noise_qd_rad_s: float = 10.0,
    seed: int = 0,
) -> CloneSamples:
    """The state net's samples plus ``copies`` noisy versions of each: the measured q and qd
    perturbed (Gaussian, seeded), the target left as it is, so the net learns to steer back to
    the path from states near it instead of only on it (the world never matches the data
    exactly). Other inputs are returned unchanged. The default noise is large on purpose: with
    small noise the net leans on the state and drifts off the path in closed loop (docs/cloning.md)."""
    if samples.input != "state" or copies <= 0:
        return samples
    rng = np.random.default_rng(seed)
    j = samples.q_rad.shape[1]
    sigma = np.concatenate([[0.0], np.full(j, noise_q_rad), np.full(j, noise_qd_rad_s)])
    noisy = [samples.x] + [samples.x + rng.normal(size=samples.x.shape) * sigma for _ in range(copies)]
    rep = copies + 1
    return CloneSamples(
        np.concatenate(noisy),
        np.tile(samples.q_rad, (rep, 1)),
        np.tile(samples.time_s, rep),
        np.tile(samples.end_flag, rep),
        samples.duration_s,
        samples.input,
        samples.state_mean,
        samples.state_std,
    )
