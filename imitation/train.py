"""Training a clone: full-batch Adam on a speed-weighted MSE, cosine learning-rate decay, stop at
a target mean and largest error.

Seeded and repeatable on CPU: the weights are drawn from a generator seeded with ``seed``
(the global torch RNG is left alone), the batch is the whole dataset (or fixed-order slices of
it), and the thread count is fixed, so two runs with one seed give identical weights.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from k2p.motion.errors import ConfigError
from k2p.motion.joints import RobotId, max_speed_rad_s, robot_label

from .data import CloneSamples, augment_state
from .network import PUBLISHED_HIDDEN, CloneConfig, CloneNet, split_output

SCHEDULES: tuple[str, ...] = ("cosine", "constant")


@dataclass(frozen=True)
class TrainConfig:
    """How to train. The run stops at ``epochs`` or as soon as the mean absolute joint error is
    at most ``target_mae_rad``, the largest at most ``target_max_error_rad``, every sample's flag
    is on the right side of 0.5 and no step is more than ``speed_tolerance`` over the limit."""

    epochs: int = 20000
    lr: float = 3e-3
    lr_final: float = 3e-5
    """Learning rate reached at the last epoch (cosine schedule)."""
    schedule: str = "cosine"
    target_mae_rad: float = 0.0001
    """Stop when reached; 0 trains all epochs."""
    target_max_error_rad: float = 0.005
    """And stop only once the largest absolute joint error (over samples and joints) is at most
    this; 0: no condition on the largest error. The mean alone hides 3-4 degrees on the kicking
    leg at the swing (docs/cloning.md)."""
    fast_weight: float = 20.0
    """Weight of a sample in the joints' MSE: 1 + fast_weight · s², normalised to mean 1, where s
    is the fastest joint step next to the sample as a fraction of the speed limit (time and phase
    nets; 0: all samples alike)."""
    end_weight: float = 0.1
    """Weight of the flag's MSE beside the joints' MSE [rad^2]."""
    speed_weight: float = 100.0
    """Weight of the penalty on steps faster than the speed limit (time and phase nets)."""
    speed_tolerance: float = 0.02
    """The run stops only once no step between samples exceeds the limit by more than this
    fraction (time and phase nets)."""
    batch_size: int = 0
    """0: full batch."""
    seed: int = 0
    check_every: int = 25
    """Epochs between error checks (and progress updates)."""
    time_limit_s: float = 0.0
    """Stop after this wall time (0: no limit)."""

    def __post_init__(self) -> None:
        if self.epochs < 1:
            raise ConfigError(f"epochs must be at least 1, got {self.epochs}")
        if not (self.lr > 0 and 0 < self.lr_final <= self.lr):
            raise ConfigError(f"need 0 < lr_final <= lr, got lr {self.lr}, lr_final {self.lr_final}")
        if self.schedule not in SCHEDULES:
            raise ConfigError(f"schedule {self.schedule!r} is not known; valid: {', '.join(SCHEDULES)}")
        for name in (
            "target_mae_rad",
            "target_max_error_rad",
            "fast_weight",
            "end_weight",
            "speed_weight",
            "speed_tolerance",
            "batch_size",
            "time_limit_s",
        ):
            if getattr(self, name) < 0:
                raise ConfigError(f"{name} must be >= 0, got {getattr(self, name)}")
        if self.check_every < 1:
            raise ConfigError(f"check_every must be at least 1, got {self.check_every}")


@dataclass(frozen=True)
class TrainResult:
    """A trained net and how it got there. Errors are over all samples and joints [rad]."""

    net: CloneNet
    epochs: int
    mae_rad: float
    max_error_rad: float
    flag_accuracy: float
    """Fraction of samples whose flag is on the right side of 0.5."""
    speed_ratio: float
    """Fastest step between consecutive samples as a fraction of the speed limit (nan for the
    state net, whose steps depend on the measured state)."""
    reached_target: bool
    wall_s: float
    history: tuple[tuple[int, float, float, float], ...]
    """(epoch, loss, mae_rad, wall_s) at every check."""
    seed: int


def build_net(
    samples: CloneSamples,
    robot_type: RobotId,
    hidden=(75, 50),
    negative_slope: float = 0.01,
    cycle_s: float = 0.02,
    source: str = "",
    seed: int = 0,
) -> CloneNet:
    """A fresh net sized and normalised for ``samples``; initial weights drawn with ``seed``."""
    config = CloneConfig(
        robot_type=robot_type,
        duration_s=samples.duration_s,
        input=samples.input,
        hidden=tuple(hidden),
        negative_slope=negative_slope,
        cycle_s=cycle_s,
        source=source,
    )
    if samples.q_rad.shape[1] != config.n_joints:
        raise ConfigError(
            f"samples have {samples.q_rad.shape[1]} joints; a {robot_label(robot_type)} has {config.n_joints}"
        )
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed)
        net = CloneNet(config)
    q = torch.as_tensor(np.array(samples.q_rad), dtype=torch.float32)
    # One scale for all joints (the spread of the whole trajectory), so that the loss stays an
    # error in radians and still-standing joints are not blown up.
    scale = q.std(dim=0).max().clamp_min(1e-2).expand(q.shape[1])
    state_mean = state_std = None
    if samples.input == "state":
        state_mean = torch.as_tensor(samples.state_mean, dtype=torch.float32)
        # One spread per group (angles, velocities), like the outputs: a joint that barely moves
        # in the data must not turn a small measured deviation into a huge input.
        std = torch.as_tensor(samples.state_std, dtype=torch.float32)
        j = std.shape[0] // 2
        state_std = torch.cat([std[:j].max().expand(j), std[j:].max().expand(j)])
    net.set_normalisation(state_mean, state_std, q.mean(dim=0), scale)
    return net


def _speed_excess(q_pred: torch.Tensor, max_step_rad: torch.Tensor) -> torch.Tensor:
    """Mean squared excess of the step between consecutive samples over the speed limit [rad^2]."""
    excess = torch.relu(torch.abs(q_pred[1:] - q_pred[:-1]) - max_step_rad)
    return torch.mean(excess**2)


def fast_sample_weights(samples: CloneSamples, robot_type: RobotId, fast_weight: float) -> np.ndarray:
    """(N,) loss weight per sample: 1 + fast_weight · s², normalised to mean 1, with s the fastest
    joint step into or out of the sample as a fraction of the speed limit (the swing of a kick
    gets the most weight)."""
    q = np.asarray(samples.q_rad, dtype=float)
    dt = np.diff(np.asarray(samples.time_s, dtype=float))
    step = (np.abs(np.diff(q, axis=0)) / (dt[:, None] * max_speed_rad_s(robot_type))).max(axis=1)
    s = np.zeros(len(q))
    s[1:] = step
    s[:-1] = np.maximum(s[:-1], step)
    w = 1.0 + fast_weight * s**2
    return w / w.mean()


def _lr_at(config: TrainConfig, epoch: int) -> float:
    if config.schedule == "constant":
        return config.lr
    frac = epoch / max(1, config.epochs - 1)
    return config.lr_final + 0.5 * (config.lr - config.lr_final) * (1 + math.cos(math.pi * frac))


def evaluate(net: CloneNet, samples: CloneSamples) -> tuple[float, float, float]:
    """(mean abs joint error, max abs joint error [rad], flag accuracy) over ``samples``."""
    y = _predict(net, samples)
    err = np.abs(y[:, :-1] - samples.q_rad)
    flag_ok = (y[:, -1] > 0.5) == (samples.end_flag > 0.5)
    return float(err.mean()), float(err.max()), float(flag_ok.mean())


def sample_speed_ratio(net: CloneNet, samples: CloneSamples) -> float:
    """Fastest step of the net between consecutive samples / the speed limit (nan: state net)."""
    if samples.input == "state":
        return float("nan")
    y = _predict(net, samples)[:, :-1]
    dt = np.diff(samples.time_s)
    speed = np.abs(np.diff(y, axis=0)) / dt[:, None]
    return float((speed / max_speed_rad_s(net.config.robot_type)).max())


def _predict(net: CloneNet, samples: CloneSamples) -> np.ndarray:
    with torch.no_grad():
        return net(torch.as_tensor(np.array(samples.x), dtype=torch.float32)).double().numpy()


def train(
    net: CloneNet,
    samples: CloneSamples,
    config: TrainConfig | None = None,
    progress: Callable[[int, float, float], None] | None = None,
    eval_samples: CloneSamples | None = None,
) -> TrainResult:
    """Train ``net`` in place on ``samples``; ``progress(epoch, loss, mae_rad)`` at every check.
    Errors are measured on ``eval_samples`` (default: ``samples``). Runs on torch's present thread
    count: the caller owns that process-wide setting (`k2p clone --threads` sets it)."""
    config = config or TrainConfig()
    return _train(net, samples, eval_samples or samples, config, progress)


def _train(net, samples, eval_samples, config, progress) -> TrainResult:
    j = net.config.n_joints
    x = torch.as_tensor(np.array(samples.x), dtype=torch.float32)
    q = torch.as_tensor(np.array(samples.q_rad), dtype=torch.float32)
    end = torch.as_tensor(np.array(samples.end_flag), dtype=torch.float32)
    n = len(x)
    batch = n if config.batch_size in (0,) or config.batch_size >= n else config.batch_size
    opt = torch.optim.Adam(net.parameters(), lr=config.lr)
    speed_limit = None
    if samples.input != "state" and config.speed_weight > 0:
        # Per-step limit between consecutive samples (time order): max speed × their spacing.
        dt = torch.as_tensor(np.diff(samples.time_s), dtype=torch.float32)
        speed_limit = dt[:, None] * torch.as_tensor(max_speed_rad_s(net.config.robot_type), dtype=torch.float32)
        if batch < n:
            speed_limit = None  # the penalty needs consecutive samples in one batch
    weight = None
    if samples.input != "state" and config.fast_weight > 0:
        weight = fast_sample_weights(samples, net.config.robot_type, config.fast_weight)
        weight = torch.as_tensor(weight, dtype=torch.float32)[:, None]
    history: list[tuple[int, float, float, float]] = []
    start = time.perf_counter()
    mae = float("inf")
    epoch = 0
    reached = False
    for epoch in range(1, config.epochs + 1):
        for group in opt.param_groups:
            group["lr"] = _lr_at(config, epoch - 1)
        for lo in range(0, n, batch):
            q_pred, end_pred = split_output(net(x[lo : lo + batch]), j)
            sq = (q_pred - q[lo : lo + batch]) ** 2
            if weight is not None:
                sq = weight[lo : lo + batch] * sq
            loss = torch.mean(sq) + config.end_weight * torch.mean((end_pred - end[lo : lo + batch]) ** 2)
            if speed_limit is not None:
                loss = loss + config.speed_weight * _speed_excess(q_pred, speed_limit)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
        if epoch % config.check_every == 0 or epoch == config.epochs:
            mae, max_err, flag_acc = evaluate(net, eval_samples)
            loss_value = float(loss.detach())
            history.append((epoch, loss_value, mae, time.perf_counter() - start))
            if progress is not None:
                progress(epoch, loss_value, mae)
            if (
                config.target_mae_rad > 0
                and mae <= config.target_mae_rad
                and flag_acc == 1.0
                and (config.target_max_error_rad <= 0 or max_err <= config.target_max_error_rad)
            ):
                ratio = sample_speed_ratio(net, eval_samples)
                if not ratio > 1 + config.speed_tolerance:  # nan (state net) passes
                    reached = True
                    break
            if config.time_limit_s and time.perf_counter() - start > config.time_limit_s:
                break
    wall = time.perf_counter() - start
    mae, max_err, flag_acc = evaluate(net, eval_samples)
    ratio = sample_speed_ratio(net, eval_samples)
    return TrainResult(net, epoch, mae, max_err, flag_acc, ratio, reached, wall, tuple(history), config.seed)


def fit(
    samples: CloneSamples,
    robot_type: RobotId,
    config: TrainConfig | None = None,
    source: str = "",
    progress: Callable[[int, float, float], None] | None = None,
    hidden: tuple[int, ...] = PUBLISHED_HIDDEN,
) -> TrainResult:
    """Build a net for ``samples`` (the published 75-50 by default; initialised with
    ``config.seed``) and train it;
    the state net trains on noisy copies of its samples too (``augment_state``), its error is
    measured on the clean ones."""
    config = config or TrainConfig()
    net = build_net(samples, robot_type, hidden=hidden, source=source, seed=config.seed)
    return train(net, augment_state(samples, seed=config.seed), config, progress, eval_samples=samples)


def clone_dataset(
    dataset,
    output: str | Path,
    input: str = "time",
    config: TrainConfig | None = None,
    targets: str = "dataset",
    dataset_path: str = "",
    progress: Callable[[int, float, float], None] | None = None,
    hidden: tuple[int, ...] = PUBLISHED_HIDDEN,
) -> dict:
    """Train a clone of ``dataset`` (a ``k2p.motion.dataset.Dataset``) on ``targets``
    (targets.py), write its checkpoint to ``output`` and return the figures (JSON-able) that are
    also stored in the checkpoint."""
    from .checkpoint import config_summary, save_checkpoint
    from .data import samples_from_training_arrays
    from .sampling import speed_ratio
    from .targets import training_arrays

    config = config or TrainConfig()
    arrays = training_arrays(dataset, targets)
    samples = samples_from_training_arrays(arrays, input)
    result = fit(
        samples,
        dataset.robot_type,
        config,
        source=dataset_path or str(dataset.source),
        progress=progress,
        hidden=hidden,
    )
    net = result.net.eval()
    figures = {
        "checkpoint": str(output),
        "dataset": dataset_path,
        "dataset_source": str(dataset.source),
        "dataset_source_sha256": str(dataset.source_sha256),
        "robot_type": dataset.robot_type,
        "input": input,
        "targets": arrays.targets,
        "targets_note": arrays.note,
        "architecture": config_summary(net.config),
        "parameters": net.n_parameters(),
        "samples": samples.n,
        "epochs": result.epochs,
        "mae_rad": result.mae_rad,
        "max_error_rad": result.max_error_rad,
        "flag_accuracy": result.flag_accuracy,
        "target_mae_rad": config.target_mae_rad,
        "target_max_error_rad": config.target_max_error_rad,
        "fast_weight": config.fast_weight,
        "reached_target": result.reached_target,
        "wall_s": result.wall_s,
        "first_below_0.005_rad": _first_below(result.history, 0.005),
        "threads": torch.get_num_threads(),
        "lr": config.lr,
        "schedule": config.schedule,
        "seed": config.seed,
        "speed_ratio": speed_ratio(net) if input != "state" else None,
        "speed_ratio_on_samples": None if input == "state" else result.speed_ratio,
        "torch": torch.__version__,
    }
    save_checkpoint(output, net, meta={"training": figures})
    return figures


def _first_below(history, mae_rad: float) -> dict | None:
    """Epoch and wall time [s] of the first check at or below ``mae_rad`` (None: never)."""
    for epoch, _loss, mae, wall in history:
        if mae <= mae_rad:
            return {"epoch": epoch, "wall_s": wall}
    return None
