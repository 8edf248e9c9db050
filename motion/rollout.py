"""Rollout: one simulated episode, step by step, and its ``.npz`` file.

The file holds the arrays below plus ``header``, a JSON string: schema version, kind "rollout",
robot type, joint order, units, dt, the source and the seed. The viewer replays a rollout from
``qpos`` alone (MuJoCo's full configuration: torso free joint wxyz, joints, ball free joint).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import ConfigError, FormatError, K2PError
from .joints import RobotId, check_robot
from .npz_file import read_npz, write_npz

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
    robot_type: RobotId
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
                raise ConfigError(f"rollout array {name} has {arr.shape[:1]} steps, time_s has {n}")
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
        write_npz(path, self.header(), {name: getattr(self, name) for name in _ARRAYS})

    @classmethod
    def load(cls, path: str | Path) -> Rollout:
        header, arrays = read_npz(path, kind="rollout", schema_version=ROLLOUT_SCHEMA_VERSION, arrays=tuple(_ARRAYS))
        try:
            return cls(
                **arrays,
                robot_type=check_robot(header["robot_type"]),
                joint_names=tuple(header["joint_names"]),
                dt_s=float(header["dt_s"]),
                source=header.get("source", ""),
                seed=header.get("seed"),
                extra=header.get("extra", {}),
            )
        except (KeyError, ValueError, K2PError) as exc:
            raise FormatError(path, None, f"inconsistent rollout ({exc})") from None
