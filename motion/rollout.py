"""Rollout: one simulated episode, step by step, and its ``.npz`` file.

The file holds the arrays below plus ``header``, a JSON string: schema version, kind "rollout",
robot type, joint order, units, dt, the source and the seed. The viewer replays a rollout from
``qpos`` alone (MuJoCo's full configuration: torso free joint wxyz, joints, ball free joint).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from .errors import FormatError
from .fileio import write_with

ROLLOUT_SCHEMA_VERSION = 1

_ARRAYS: dict[str, tuple[str, int | None]] = {
    # name: (unit, trailing width or None for per-joint / model-sized)
    "time_s": ("s", 0),
    "qpos": ("MuJoCo qpos", None),
    "q_rad": ("rad", None),
    "q_target_rad": ("rad", None),
    "joint_velocity_cmd_rad_s": ("rad/s", None),
    "torso_pos_world": ("m", 3),
    "torso_quat_wxyz": ("1", 4),
    "ball_pos_world": ("m", 3),
    "ball_vel_world": ("m/s", 3),
    "foot_contacts": ("bool (left, right)", 2),
}


@dataclass(frozen=True)
class Rollout:
    """Per-cycle record of one episode (T cycles). Frames as in ``Observation``."""

    time_s: np.ndarray
    qpos: np.ndarray
    q_rad: np.ndarray
    q_target_rad: np.ndarray
    joint_velocity_cmd_rad_s: np.ndarray
    torso_pos_world: np.ndarray
    torso_quat_wxyz: np.ndarray
    ball_pos_world: np.ndarray
    ball_vel_world: np.ndarray
    foot_contacts: np.ndarray
    robot_type: int
    joint_names: tuple[str, ...]
    dt_s: float
    source: str = ""
    seed: int | None = None
    extra: dict = field(default_factory=dict, compare=False)
    """Free-form JSON-able metadata (trial parameters, the report of this trial)."""

    def __post_init__(self) -> None:
        n = len(self.time_s)
        for name in _ARRAYS:
            arr = np.asarray(getattr(self, name))
            if arr.shape[:1] != (n,):
                raise ValueError(f"rollout array {name} has {arr.shape[:1]} steps, time_s has {n}")
            arr = arr.copy()
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "joint_names", tuple(self.joint_names))

    @property
    def steps(self) -> int:
        return len(self.time_s)

    def header(self) -> dict:
        return {
            "schema_version": ROLLOUT_SCHEMA_VERSION,
            "kind": "rollout",
            "robot_type": self.robot_type,
            "joint_names": list(self.joint_names),
            "dt_s": self.dt_s,
            "units": {k: u for k, (u, _) in _ARRAYS.items()},
            "source": self.source,
            "seed": self.seed,
            "extra": self.extra,
        }

    def save(self, path: str | Path) -> None:
        arrays = {name: getattr(self, name) for name in _ARRAYS}
        header = np.array(json.dumps(self.header()))
        write_with(path, lambda f: np.savez_compressed(f, header=header, **arrays))

    @classmethod
    def load(cls, path: str | Path) -> Rollout:
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as data:
                header = json.loads(str(data["header"]))
                arrays = {name: data[name] for name in _ARRAYS}
        except FileNotFoundError:
            raise FormatError(path, None, "no such file") from None
        except (KeyError, ValueError, OSError, json.JSONDecodeError) as exc:
            raise FormatError(path, None, f"not a k2p rollout ({exc})", "an .npz written by k2p") from None
        if header.get("kind") != "rollout":
            raise FormatError(path, None, f"kind is {header.get('kind')!r}", "kind 'rollout'")
        if header.get("schema_version") != ROLLOUT_SCHEMA_VERSION:
            raise FormatError(
                path, None, f"schema version {header.get('schema_version')!r}", f"version {ROLLOUT_SCHEMA_VERSION}"
            )
        try:
            return cls(
                **arrays,
                robot_type=int(header["robot_type"]),
                joint_names=tuple(header["joint_names"]),
                dt_s=float(header["dt_s"]),
                source=header.get("source", ""),
                seed=header.get("seed"),
                extra=header.get("extra", {}),
            )
        except (KeyError, ValueError) as exc:
            raise FormatError(path, None, f"inconsistent rollout ({exc})") from None


ROLLOUT_FIELDS = tuple(f.name for f in fields(Rollout))
