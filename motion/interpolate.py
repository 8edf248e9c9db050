"""Keyframes to a dense Trajectory: ``linear``, ``pchip`` (shape-preserving) or ``executed``.

A keyframe is a target to be *reached by the end of its frame*. ``linear`` and ``pchip`` put
knots at t = 0 (the start pose) and at the end of every frame (that frame's absolute targets,
unset joints carried over, clamped to the joint ranges), interpolate between them and then pass
the samples through the joint speed limit (6.1395 rad/s; type 2 ankles their own), so the path
is one a servo could follow. ``executed`` is the motion the server would produce: the format's
own runtime (UT P-control with per-joint scales, FCP reach, RoboNewbie linear), integrated
kinematically by the keyframe player (``motion.player.execute_kinematic``).

Every method reports, in ``Trajectory.unreached``, the frames whose targets were still more than
``tolerance_rad`` away at the frame's end (``executed``: the runtime's frame end, in whole
cycles, plus the one cycle its last command takes to act), and targets beyond a joint's range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from .errors import ConfigError
from .joints import CYCLE_S, RobotId, limits_rad, max_speed_rad_s
from .keyframe import KeyframeMotion
from .player import execute_kinematic, frame_cycles
from .trajectory import Trajectory
from .world.stand import standing_pose_rad

METHODS: tuple[str, ...] = ("executed", "pchip", "linear")

DEFAULT_TOLERANCE_RAD: float = math.radians(2.0)
"""A target counts as reached within 2° (UT's controller tolerance, keyframe-formats.md §1.3)."""


@dataclass(frozen=True)
class FrameTimes:
    """Start and end time of every frame [s], (n_frames,) each."""

    start_s: np.ndarray
    end_s: np.ndarray

    @classmethod
    def of(cls, motion: KeyframeMotion) -> FrameTimes:
        end = np.cumsum([f.duration_s for f in motion.frames])
        start = np.concatenate([[0.0], end[:-1]])
        return cls(start, end)

    def frame_at(self, time_s: np.ndarray) -> np.ndarray:
        """Index of the frame in force at each time (frames are [start, end); after the end:
        the last frame)."""
        idx = np.searchsorted(self.end_s, np.asarray(time_s) + 1e-9, side="right")
        return np.minimum(idx, len(self.end_s) - 1)


def sample_times(duration_s: float, dt_s: float) -> np.ndarray:
    """0, dt, 2dt, … up to the first sample at or after ``duration_s`` [s]."""
    n = max(1, math.ceil(duration_s / dt_s - 1e-9))
    return np.arange(n + 1) * dt_s


def default_start_pose(robot_type: RobotId) -> np.ndarray:
    """The kick world's standing pose (motion/world/stand.py), canonical joint order [rad]."""
    return np.asarray(standing_pose_rad(robot_type), dtype=float)


def interpolate(
    motion: KeyframeMotion,
    *,
    method: str = "executed",
    dt_s: float = 0.02,
    start_q_rad: np.ndarray | None = None,
    tolerance_rad: float = DEFAULT_TOLERANCE_RAD,
) -> Trajectory:
    """Sample ``motion`` every ``dt_s`` seconds from its start pose (default: the world's stand
    pose) with one of ``METHODS``; see the module docstring."""
    if method not in METHODS:
        raise ConfigError(f"interpolation {method!r} is not known; valid: {', '.join(METHODS)}")
    if not (math.isfinite(dt_s) and 0.001 <= dt_s <= 1.0):
        raise ConfigError(f"dt must be between 0.001 and 1 s, got {dt_s!r}")
    names = motion.joint_names
    start = default_start_pose(motion.robot_type) if start_q_rad is None else np.asarray(start_q_rad, float)
    if start.shape != (len(names),):
        raise ConfigError(f"start pose must have {len(names)} joints, got shape {start.shape}")
    lo, hi = limits_rad(motion.robot_type)
    start = np.clip(start, lo, hi)
    raw_targets = motion.target_table_rad(start)
    targets = np.clip(raw_targets, lo, hi)

    if method == "executed":
        t, q, q_target, times = _executed(motion, start, dt_s)
    else:
        times = FrameTimes.of(motion)
        t = sample_times(motion.duration_s, dt_s)
        q_target = targets[times.frame_at(t)]
        knots_t = np.concatenate([[0.0], times.end_s])
        knots_q = np.vstack([start, targets])
        if method == "linear":
            q = np.column_stack([np.interp(t, knots_t, knots_q[:, j]) for j in range(len(names))])
        else:
            q = PchipInterpolator(knots_t, knots_q, axis=0, extrapolate=False)(np.minimum(t, knots_t[-1]))
        q = rate_limit(q, start, max_speed_rad_s(motion.robot_type) * dt_s)

    notes = _clamp_notes(motion, raw_targets, targets)
    notes += unreached_notes(motion, t, q, targets, times, tolerance_rad)
    return Trajectory(
        time_s=t,
        q_rad=q,
        joint_names=names,
        robot_type=motion.robot_type,
        q_target_rad=q_target,
        interpolation=method if method != "executed" else f"executed:{motion.execution.value}",
        source=motion.source,
        unreached=tuple(notes),
    )


def rate_limit(q_rad: np.ndarray, start_q_rad: np.ndarray, max_step_rad: np.ndarray) -> np.ndarray:
    """Follow ``q_rad`` (T, J) from ``start_q_rad`` moving at most ``max_step_rad`` per sample."""
    out = np.empty_like(q_rad)
    current = np.array(start_q_rad, dtype=float)
    for k, wanted in enumerate(q_rad):
        current = current + np.clip(wanted - current, -max_step_rad, max_step_rad)
        out[k] = current
    return out


def unreached_notes(
    motion: KeyframeMotion,
    time_s: np.ndarray,
    q_rad: np.ndarray,
    targets_rad: np.ndarray,
    times: FrameTimes,
    tolerance_rad: float,
) -> list[str]:
    """One note per (frame, joint) whose target is more than ``tolerance_rad`` away at the
    frame's end; only joints the frame sets are checked (carried-over targets were checked at
    their own frame)."""
    names = motion.joint_names
    index = {n: i for i, n in enumerate(names)}
    notes = []
    for k, frame in enumerate(motion.frames):
        sample = min(int(np.searchsorted(time_s, times.end_s[k] - 1e-9)), len(time_s) - 1)
        for name in frame.targets_rad:
            j = index[name]
            miss = float(targets_rad[k, j] - q_rad[sample, j])
            if abs(miss) > tolerance_rad:
                where = f"frame {k}" + (f" (line {frame.source_line})" if frame.source_line else "")
                notes.append(f"{where} {name}: {math.degrees(miss):+.1f} deg short at t={times.end_s[k]:.2f} s")
    return notes


def _clamp_notes(motion: KeyframeMotion, raw: np.ndarray, clamped: np.ndarray) -> list[str]:
    notes = []
    for k, frame in enumerate(motion.frames):
        for name in frame.targets_rad:
            j = motion.joint_names.index(name)
            if abs(raw[k, j] - clamped[k, j]) > 1e-9:
                where = f"frame {k}" + (f" (line {frame.source_line})" if frame.source_line else "")
                notes.append(
                    f"{where} {name}: target {math.degrees(raw[k, j]):.1f} deg is beyond the joint range, "
                    f"clamped to {math.degrees(clamped[k, j]):.1f} deg"
                )
    return notes


def _executed(motion: KeyframeMotion, start_q_rad: np.ndarray, dt_s: float):
    """The player's kinematic execution (its own cycle grid, plus the one cycle the last
    command takes to act), resampled every ``dt_s`` when that is not the cycle."""
    run = execute_kinematic(motion, start_q_rad, hold_s=CYCLE_S)
    cycles = np.cumsum([frame_cycles(f.duration_s, motion.execution) for f in motion.frames])
    # the command of cycle n acts during cycle n + 1: a frame's effect ends one cycle late
    end_s = (cycles + 1) * CYCLE_S
    times = FrameTimes(np.concatenate([[0.0], end_s[:-1]]), end_s)
    index = [run.joint_names.index(n) for n in motion.joint_names]
    assert run.q_target_rad is not None  # execute_kinematic records the targets
    q_run, qt_run = run.q_rad[:, index], run.q_target_rad[:, index]
    if abs(dt_s - CYCLE_S) < 1e-12:
        return run.time_s, q_run, qt_run, times
    t = sample_times(float(run.time_s[-1]), dt_s)
    q = np.column_stack([np.interp(t, run.time_s, q_run[:, j]) for j in range(q_run.shape[1])])
    step = np.minimum(np.searchsorted(run.time_s, t + 1e-9, side="right") - 1, len(run.time_s) - 1)
    return t, q, qt_run[step], times
