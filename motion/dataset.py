"""Dataset: a dense, checked trajectory for learning, and its ``.npz`` file (docs/dataset.md).

The file holds the arrays of `ARRAYS` plus ``header``, a JSON string: schema version, kind
"dataset", robot type, joint order, units, dt, interpolation, the source file and its sha256,
the frame of the FK features and a sha256 of the arrays themselves (the loader recomputes it,
so a damaged or edited file is caught). FK features come from Pinocchio and are in the **torso
frame** (x forward, y left, z up, origin at the torso centre): the sole centres of both feet
and the whole-robot CoM.

Schema 2 (written now) names the FK arrays with their frame and unit (``lfoot_pos_torso_m``,
``rfoot_pos_torso_m``, ``com_pos_torso_m``); schema 1 files (``lfoot_pos``, ``rfoot_pos``,
``com_pos``, otherwise identical) are still read.

After the motion's last sample the dataset holds the final pose for ``hold_s`` more (zero
velocity, same target); ``end_flag`` is 1 from the motion's end on, so a policy can learn to
say "done".
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import ConfigError, FormatError
from .joints import RobotId, check_robot, is_nao, robot_label
from .joints import joint_names as canonical_joint_names
from .npz_file import read_npz, write_npz
from .trajectory import Trajectory

DATASET_SCHEMA_VERSION = 2
FK_FRAME = "torso"

ARRAYS: dict[str, tuple[str, str]] = {
    # name: (unit, shape: "T" one value per sample, "TJ" per joint, "T3" a 3-vector)
    "time_s": ("s", "T"),
    "phase": ("1 (0 at the start, 1 at the motion's end)", "T"),
    "q_rad": ("rad", "TJ"),
    "qd_rad_s": ("rad/s", "TJ"),
    "q_target_rad": ("rad", "TJ"),
    "end_flag": ("1 (0 or 1)", "T"),
    "lfoot_pos_torso_m": ("m, torso frame, left sole centre", "T3"),
    "rfoot_pos_torso_m": ("m, torso frame, right sole centre", "T3"),
    "com_pos_torso_m": ("m, torso frame, whole-robot CoM", "T3"),
}

SCHEMA_1_NAMES: dict[str, str] = {
    "lfoot_pos_torso_m": "lfoot_pos",
    "rfoot_pos_torso_m": "rfoot_pos",
    "com_pos_torso_m": "com_pos",
}
"""Schema 1's names of the arrays renamed in schema 2 (the others kept theirs)."""


def _file_names(schema_version: int) -> tuple[str, ...]:
    """The array names in a file of ``schema_version``, in `ARRAYS` order."""
    renamed = SCHEMA_1_NAMES if schema_version == 1 else {}
    return tuple(renamed.get(name, name) for name in ARRAYS)


@dataclass(frozen=True)
class Dataset:
    """One motion, sampled every ``dt_s``; arrays are read-only, shapes as in `ARRAYS`."""

    time_s: np.ndarray
    phase: np.ndarray
    q_rad: np.ndarray
    qd_rad_s: np.ndarray
    q_target_rad: np.ndarray
    end_flag: np.ndarray
    lfoot_pos_torso_m: np.ndarray
    rfoot_pos_torso_m: np.ndarray
    com_pos_torso_m: np.ndarray
    joint_names: tuple[str, ...]
    robot_type: RobotId
    dt_s: float
    interpolation: str
    source: str = ""
    source_sha256: str = ""
    motion_duration_s: float = 0.0
    """Time of the motion's last sample (where end_flag turns 1) [s]."""
    extra: dict = field(default_factory=dict, compare=False)
    """JSON-able metadata (e.g. the retarget report, unreached targets)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "joint_names", tuple(self.joint_names))
        problem = _shape_problem({n: np.asarray(getattr(self, n)) for n in ARRAYS}, len(self.joint_names))
        if problem:
            raise ConfigError(problem)
        for name in ARRAYS:
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def samples(self) -> int:
        return len(self.time_s)

    def header(self) -> dict:
        return {
            "schema_version": DATASET_SCHEMA_VERSION,
            "kind": "dataset",
            "robot_type": self.robot_type,
            "joint_names": list(self.joint_names),
            "dt_s": self.dt_s,
            "interpolation": self.interpolation,
            "source": self.source,
            "source_sha256": self.source_sha256,
            "motion_duration_s": self.motion_duration_s,
            "fk_frame": FK_FRAME,
            "units": {k: u for k, (u, _) in ARRAYS.items()},
            "arrays_sha256": arrays_sha256({n: getattr(self, n) for n in ARRAYS}),
            "extra": self.extra,
        }


def file_sha256(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 16), b""):
            h.update(chunk)
    return h.hexdigest()


def arrays_sha256(arrays: dict[str, np.ndarray], schema_version: int = DATASET_SCHEMA_VERSION) -> str:
    """sha256 over the arrays in `ARRAYS` order: name (as the file of ``schema_version`` spells
    it), shape and float64 little-endian bytes."""
    h = hashlib.sha256()
    for name, file_name in zip(ARRAYS, _file_names(schema_version), strict=True):
        arr = np.ascontiguousarray(arrays[name], dtype="<f8")
        h.update(file_name.encode())
        h.update(str(arr.shape).encode())
        h.update(arr.tobytes())
    return h.hexdigest()


def fk_features(robot_type: RobotId, q_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(left sole, right sole, CoM) in the torso frame, (T, 3) each, from Pinocchio."""
    from .retarget.nao import nao_adapter

    if is_nao(robot_type):
        robot = nao_adapter(int(robot_type))
    else:
        from .t1.model import t1_adapter

        robot = t1_adapter()
    feats = [robot.features_in_torso(q) for q in np.atleast_2d(q_rad)]
    left = np.array([f.sole_pose["left"].translation for f in feats])
    right = np.array([f.sole_pose["right"].translation for f in feats])
    com = np.array([f.com_m for f in feats])
    return left, right, com


def build_dataset(
    trajectory: Trajectory,
    *,
    hold_s: float = 0.1,
    source_path: str | Path | None = None,
    extra: dict | None = None,
) -> Dataset:
    """Dataset of a trajectory: velocities by finite differences, the final pose held for
    ``hold_s`` (end flag 1 from the last trajectory sample on), FK features from Pinocchio.

    ``source_path`` (default: ``trajectory.source`` when it names a file) is hashed into the
    header. Targets default to the angles themselves when the trajectory has none.
    """
    if len(trajectory.time_s) < 2:
        raise ConfigError("a dataset needs a trajectory of at least 2 samples")
    if not (math.isfinite(hold_s) and hold_s >= 0):
        raise ConfigError(f"hold must be >= 0 s, got {hold_s!r}")
    dt = round(trajectory.dt_s, 12)  # the median spacing, without its float noise
    n_hold = int(round(hold_s / dt))
    t = np.asarray(trajectory.time_s)
    q = np.asarray(trajectory.q_rad)
    qt = np.asarray(trajectory.q_target_rad) if trajectory.q_target_rad is not None else q
    qd = np.gradient(q, t, axis=0)
    qd[-1] = 0.0  # the motion ends at rest: the hold follows
    t_end = float(t[-1])
    if n_hold:
        t = np.concatenate([t, t_end + dt * np.arange(1, n_hold + 1)])
        q = np.vstack([q, np.repeat(q[-1:], n_hold, axis=0)])
        qt = np.vstack([qt, np.repeat(qt[-1:], n_hold, axis=0)])
        qd = np.vstack([qd, np.zeros((n_hold, q.shape[1]))])
    start = float(t[0])
    phase = np.clip((t - start) / (t_end - start), 0.0, 1.0)
    end_flag = (t >= t_end - 1e-9).astype(float)
    problem = _value_problem({"time_s": t, "phase": phase, "end_flag": end_flag}, float(dt))
    if problem:
        raise ConfigError(f"cannot build a dataset: {problem}")
    left, right, com = fk_features(trajectory.robot_type, q)
    path = Path(source_path) if source_path is not None else _as_file(trajectory.source)
    info = dict(extra or {})
    if trajectory.unreached:
        info.setdefault("unreached", list(trajectory.unreached))
    return Dataset(
        time_s=t,
        phase=phase,
        q_rad=q,
        qd_rad_s=qd,
        q_target_rad=qt,
        end_flag=end_flag,
        lfoot_pos_torso_m=left,
        rfoot_pos_torso_m=right,
        com_pos_torso_m=com,
        joint_names=trajectory.joint_names,
        robot_type=trajectory.robot_type,
        dt_s=float(dt),
        interpolation=trajectory.interpolation,
        source=str(path) if path is not None else trajectory.source,
        source_sha256=file_sha256(path) if path is not None else "",
        motion_duration_s=t_end - start,
        extra=info,
    )


def save_dataset(dataset: Dataset, path: str | Path) -> None:
    """Write ``dataset`` to ``path`` (.npz) atomically."""
    write_npz(path, dataset.header(), {name: getattr(dataset, name) for name in ARRAYS})


def load_dataset(path: str | Path, *, check_source: bool = False) -> Dataset:
    """Read and validate a dataset file; FormatError names the file and what is wrong.

    Reads schema 2 and schema 1 (whose FK arrays are renamed on reading). Checks: kind and
    schema version, the header's keys, every array's presence, shape and
    finiteness, the joint order for the robot type, time, phase and end flag, and the arrays'
    sha256. With ``check_source``, also that the source file (if it still exists) has the
    recorded sha256.
    """
    path = Path(path)
    header, arrays = read_npz(
        path, kind="dataset", schema_version=DATASET_SCHEMA_VERSION, arrays=tuple(ARRAYS), older={1: _file_names(1)}
    )
    version = int(header["schema_version"])
    arrays = {name: arrays[file_name] for name, file_name in zip(ARRAYS, _file_names(version), strict=True)}
    for key in ("robot_type", "joint_names", "dt_s", "interpolation", "arrays_sha256"):
        if key not in header:
            raise FormatError(path, None, f"header has no {key!r}", "a complete dataset header")
    try:
        robot_type = check_robot(header["robot_type"])
    except ConfigError as exc:
        raise FormatError(path, None, str(exc)) from None
    names = tuple(header["joint_names"])
    if names != canonical_joint_names(robot_type):
        raise FormatError(
            path,
            None,
            f"joint order {' '.join(names)} is not type {robot_type}'s",
            " ".join(canonical_joint_names(robot_type)),
        )
    problem = _shape_problem(arrays, len(names)) or _value_problem(arrays, float(header["dt_s"]))
    if problem:
        raise FormatError(path, None, problem)
    if arrays_sha256(arrays, version) != header["arrays_sha256"]:
        raise FormatError(path, None, "the arrays do not match the header's arrays_sha256 (file damaged or edited)")
    source = header.get("source", "")
    if check_source and header.get("source_sha256") and Path(source).is_file():
        if file_sha256(source) != header["source_sha256"]:
            raise FormatError(path, None, f"source {source} changed since the dataset was built (sha256 differs)")
    return Dataset(
        **arrays,
        joint_names=names,
        robot_type=robot_type,
        dt_s=float(header["dt_s"]),
        interpolation=str(header["interpolation"]),
        source=source,
        source_sha256=header.get("source_sha256", ""),
        motion_duration_s=float(header.get("motion_duration_s", 0.0)),
        extra=header.get("extra", {}),
    )


def describe_dataset(dataset: Dataset) -> dict:
    """JSON-able summary for ``k2p info``."""
    return {
        "kind": "dataset",
        "schema_version": DATASET_SCHEMA_VERSION,
        "robot_type": dataset.robot_type,
        "joints": len(dataset.joint_names),
        "samples": dataset.samples,
        "dt_s": dataset.dt_s,
        "motion_duration_s": dataset.motion_duration_s,
        "hold_samples": int(np.sum(dataset.time_s > dataset.time_s[0] + dataset.motion_duration_s + 1e-9)),
        "interpolation": dataset.interpolation,
        "source": dataset.source,
        "source_sha256": dataset.source_sha256,
        "fk_frame": FK_FRAME,
        "q_range_deg": [round(float(np.degrees(v)), 3) for v in (dataset.q_rad.min(), dataset.q_rad.max())],
        "qd_abs_max_rad_s": round(float(np.abs(dataset.qd_rad_s).max()), 5),
        "lfoot_pos_range_m": _ranges(dataset.lfoot_pos_torso_m),
        "rfoot_pos_range_m": _ranges(dataset.rfoot_pos_torso_m),
        "com_pos_range_m": _ranges(dataset.com_pos_torso_m),
        "arrays": {n: list(getattr(dataset, n).shape) for n in ARRAYS},
        "extra": dataset.extra,
    }


def format_description(info: dict) -> str:
    """Human-readable lines of `describe_dataset`."""
    lines = [
        f"dataset (schema {info['schema_version']}): {robot_label(info['robot_type'])}, {info['joints']} joints, "
        f"{info['samples']} samples every {info['dt_s'] * 1000:.0f} ms "
        f"({info['motion_duration_s']:.2f} s motion + {info['hold_samples']} hold)",
        f"interpolation: {info['interpolation']}",
        f"source: {info['source'] or '-'}"
        + (f" (sha256 {info['source_sha256'][:16]}…)" if info["source_sha256"] else ""),
        f"joint angles {info['q_range_deg'][0]:.1f} … {info['q_range_deg'][1]:.1f} deg, "
        f"|velocity| ≤ {info['qd_abs_max_rad_s']:.2f} rad/s",
        f"FK features ({info['fk_frame']} frame): "
        + ", ".join(
            f"{k.replace('_range_m', '')} z {v[2][0]:.3f} … {v[2][1]:.3f} m"
            for k, v in info.items()
            if k.endswith("_range_m")
        ),
        "arrays: " + ", ".join(f"{n} {tuple(s)}" for n, s in info["arrays"].items()),
    ]
    report = info.get("extra", {}).get("retarget")
    if report:
        lines.append(
            f"retargeted {report['source']} -> {report['target']} on the {report['support_foot']} support foot: "
            f"path error max {report['path_error_max_mm']:.2f} mm "
            f"(reachable {_mm(report['path_error_reachable_max_mm'])}; {report['limited_samples']} of "
            f"{report['samples']} samples out of reach), slide {report['support_slide_max_mm']:.2f} mm, "
            f"penetration {report['penetration_max_mm']:.2f} mm, violations {report['limit_violations']} limit / "
            f"{report['speed_violations']} speed"
        )
    unreached = info.get("extra", {}).get("unreached", [])
    if unreached:
        lines.append(f"unreached targets: {len(unreached)} (first: {unreached[0]})")
    return "\n".join(lines)


def _mm(value: float | None) -> str:
    return "none reachable" if value is None else f"{value:.2f} mm"


def _ranges(values: np.ndarray) -> list[list[float]]:
    """Per axis [min, max], rounded to 0.01 mm."""
    return [[round(float(values[:, i].min()), 5), round(float(values[:, i].max()), 5)] for i in range(values.shape[1])]


def _as_file(source: str) -> Path | None:
    if not source:
        return None
    p = Path(source)
    return p if p.is_file() else None


def _shape_problem(arrays: dict[str, np.ndarray], n_joints: int) -> str | None:
    n = len(np.asarray(arrays["time_s"]))
    expected = {"T": (n,), "TJ": (n, n_joints), "T3": (n, 3)}
    for name, (_, kind) in ARRAYS.items():
        arr = np.asarray(arrays[name])
        if arr.shape != expected[kind]:
            return f"array {name} has shape {arr.shape}; expected {expected[kind]} ({n} samples, {n_joints} joints)"
        if not np.issubdtype(arr.dtype, np.number) or not np.all(np.isfinite(arr)):
            return f"array {name} has non-numeric or non-finite values"
    return None


def _value_problem(arrays: dict[str, np.ndarray], dt_s: float) -> str | None:
    t = arrays["time_s"]
    if len(t) < 2:
        return "fewer than 2 samples"
    if not np.all(np.diff(t) > 0):
        return "time_s is not strictly increasing"
    if not np.allclose(np.diff(t), dt_s, rtol=1e-6, atol=1e-9):
        return f"time_s is not sampled every dt_s = {dt_s} s"
    if np.any(arrays["phase"] < 0) or np.any(arrays["phase"] > 1) or np.any(np.diff(arrays["phase"]) < 0):
        return "phase is not non-decreasing within [0, 1]"
    flag = arrays["end_flag"]
    if not np.all((flag == 0) | (flag == 1)):
        return "end_flag has values other than 0 and 1"
    if np.any(np.diff(flag) < 0):
        return "end_flag falls back to 0 after the end"
    return None
