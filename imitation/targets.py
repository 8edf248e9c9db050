"""What the clone learns: the dataset's path, or the path that reproduces the kick's commands in
the world.

A keyframe runtime is closed loop: each cycle it aims at the frame's target from the *measured*
pose. In the MuJoCo world the servos lag the kinematic path of the dataset, so a clone that
tracks that path cycle by cycle sends other commands than the keyframe player and loses about a
fifth of the distance (docs/cloning.md). What reproduces the kick is its commands. With the
clone's law v_k = (P(t_(k+2)) − q_k − v_(k−1)·dt) / dt (policy.py), the path

    P(t_(k+2)) = q_k + (v_(k−1) + v_k) · dt

built from the keyframe player's measured poses q_k and commands v_k in one world episode (the
nominal, zero-offset trial) makes the clone send exactly the player's commands in that episode.
``world_command_arrays`` records it; ``training_arrays`` gives it (``targets="world"``, or
``"auto"`` when the dataset's source is a keyframe file of the same body type it can replay) or
the dataset's path (``"dataset"``, the default: the 5,123-parameter net smooths the player's
corrections out of P, and both targets then kick alike, see docs/cloning.md).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from k2p.motion.errors import ConfigError, K2PError
from k2p.motion.joints import CYCLE_S
from k2p.motion.keyframe import KeyframeMotion

TARGET_KINDS: tuple[str, ...] = ("auto", "world", "dataset")


@dataclass(frozen=True)
class TrainingArrays:
    """Per-sample arrays to build clone samples from (see ``data.samples_from_arrays``)."""

    time_s: np.ndarray
    phase: np.ndarray
    q_rad: np.ndarray
    """The path to learn (T, J) [rad]."""
    qd_rad_s: np.ndarray
    end_flag: np.ndarray
    state_q_rad: np.ndarray
    """Measured joint angles at each sample (T, J): the state net's inputs."""
    state_qd_rad_s: np.ndarray
    targets: str
    """``world`` or ``dataset``: what ``q_rad`` is."""
    note: str = ""


def world_command_arrays(motion: KeyframeMotion, hold_s: float = 0.1, world_config=None) -> TrainingArrays:
    """Play ``motion`` with the keyframe player in the kick world (ball at its nominal spot) and
    return the command-reproducing path P (module docstring), with the end flag 1 from the
    sample where the clone must say done, and ``hold_s`` of the last pose after it."""
    from k2p.motion.player import KeyframePlayer
    from k2p.motion.world.config import WorldConfig
    from k2p.motion.world.kick_world import KickWorld

    config = world_config or WorldConfig(robot_type=motion.robot_type)
    if config.robot_type != motion.robot_type:
        raise ConfigError(f"the motion is for body type {motion.robot_type}, the world is type {config.robot_type}")
    player = KeyframePlayer(motion)
    n = player.total_cycles
    world = KickWorld(config)
    obs = world.reset(ball_offset_m=(0.0, 0.0))
    player.reset(obs)
    qs, qds, vs = [], [], []
    for _ in range(n + 1):
        qs.append(obs.q_rad)
        qds.append(obs.qd_rad_s)
        action = player.act(obs)
        vs.append(action.joint_velocity_rad_s)
        obs = world.step(action)
    q, qd, v = np.array(qs), np.array(qds), np.array(vs)[:n]
    v_prev = np.vstack([np.zeros((1, v.shape[1])), v[:-1]])
    aims = q[:n] + (v_prev + v) * CYCLE_S  # P(t_(k+2)), k = 0 .. n-1
    n_hold = int(round(hold_s / CYCLE_S))
    path = np.vstack([q[:2], aims, np.repeat(aims[-1:], n_hold, axis=0)])  # samples t_0 .. t_(n+1+hold)
    t = np.arange(len(path)) * CYCLE_S
    end_index = n + 1  # the first sample the clone flags: done at obs n, as the player
    end = (np.arange(len(path)) >= end_index).astype(float)
    phase = np.clip(t / t[end_index], 0.0, 1.0)
    state_q = np.vstack([q, np.repeat(q[-1:], len(path) - len(q), axis=0)])
    state_qd = np.vstack([qd, np.zeros((len(path) - len(qd), qd.shape[1]))])
    return TrainingArrays(
        t,
        phase,
        path,
        np.gradient(path, t, axis=0),
        end,
        state_q,
        state_qd,
        "world",
        f"commands of {motion.name or 'the motion'} in the kick world (nominal trial)",
    )


def training_arrays(dataset, targets: str = "dataset") -> TrainingArrays:
    """The arrays to clone ``dataset`` with: ``world`` (its source replayed in the world, see the
    module docstring), ``dataset`` (its ``q_rad``), or ``auto`` (world when the source is a
    keyframe file of the dataset's body type whose sha256 matches, else dataset)."""
    if targets not in TARGET_KINDS:
        raise ConfigError(f"targets {targets!r} are not known; valid: {', '.join(TARGET_KINDS)}")
    if targets != "dataset":
        motion, why = _replayable_source(dataset)
        if motion is not None:
            return world_command_arrays(motion, hold_s=_hold_s(dataset))
        if targets == "world":
            raise ConfigError(f"cannot replay the dataset's source in the world: {why}; use --targets dataset")
        note = f"dataset path ({why})"
    else:
        note = "dataset path"
    return TrainingArrays(
        np.asarray(dataset.time_s),
        np.asarray(dataset.phase),
        np.asarray(dataset.q_rad),
        np.asarray(dataset.qd_rad_s),
        np.asarray(dataset.end_flag),
        np.asarray(dataset.q_rad),
        np.asarray(dataset.qd_rad_s),
        "dataset",
        note,
    )


def _hold_s(dataset) -> float:
    t = np.asarray(dataset.time_s)
    return float(np.sum(t > t[0] + dataset.motion_duration_s + 1e-9) * dataset.dt_s)


def _replayable_source(dataset) -> tuple[KeyframeMotion | None, str]:
    """The dataset's source motion if it can stand for the dataset in the world."""
    from k2p.motion.dataset import file_sha256
    from k2p.motion.formats import load_motion

    source = Path(str(dataset.source)) if dataset.source else None
    if source is None or not source.is_file():
        return None, "its source file is not available"
    if not str(dataset.interpolation).startswith("executed"):
        return None, f"it is a {dataset.interpolation} interpolation, not the executed motion"
    if dataset.extra.get("retarget"):
        return None, "it is retargeted from another body type"
    if dataset.source_sha256 and file_sha256(source) != dataset.source_sha256:
        return None, f"{source} changed since the dataset was built"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            motion = load_motion(source, robot_type=dataset.robot_type)
    except K2PError as exc:
        return None, f"its source cannot be read ({exc})"
    return motion, ""
