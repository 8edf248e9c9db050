"""What the robot's agent hears each cycle: the server's perceptor message, parsed.

``(time (now t)) (GS (t g) (pm Mode) …) (GYR (n torso) (rt x y z)) (ACC (n torso) (a x y z))
(HJ (n llj3) (ax 19.70)) … (FRP (n lf) (c px py pz) (f fx fy fz)) (See …)``
(nao-model-facts.md §4). HJ angles come in degrees and become radians in our canonical joint
order (the canonical ids are the server's perceptor names with its signs, so no sign changes);
the gyro (deg/s) and the accelerometer come in the SimSpark torso frame (X right, Y forward,
Z up) and become our torso frame (x forward, y left, z up): x = Y_ss, y = −X_ss, z = Z_ss.
Vision (``See``) is ignored.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ServerError
from .wire import Sexp, number, parse_sexp

FOOT_FORCE_NAMES: tuple[str, ...] = ("lf", "rf", "lf1", "rf1")
"""FRP perceptors: left/right foot, and the toes of type 4."""


def ss_to_ours(v_ss: np.ndarray) -> np.ndarray:
    """A vector in the SimSpark robot frame (X right, Y forward, Z up) in ours (x forward, y left,
    z up). Works on (..., 3) arrays."""
    v = np.asarray(v_ss, dtype=float)
    return np.stack([v[..., 1], -v[..., 0], v[..., 2]], axis=-1)


@dataclass(frozen=True)
class FootForce:
    """One FRP perceptor: contact centre [m] and total force [N], in the foot's frame (ours)."""

    centre_m: np.ndarray
    force_n: np.ndarray


@dataclass(frozen=True)
class Percept:
    """One cycle's perceptor message."""

    time_s: float
    """The server's simulation time (``now``) [s]."""
    game_time_s: float | None
    play_mode: str | None
    q_rad: np.ndarray
    """Joint angles, canonical order [rad]."""
    gyro_rad_s: np.ndarray
    """Torso angular velocity in our torso frame [rad/s]."""
    acc_m_s2: np.ndarray
    """Proper acceleration in our torso frame [m/s²] (about (0, 0, 9.81) at rest)."""
    foot_forces: dict[str, FootForce] = field(default_factory=dict)
    """FRP perceptors in contact this cycle (``lf``, ``rf``, on type 4 also ``lf1``, ``rf1``)."""


def parse_percept(text: str, joint_names: tuple[str, ...]) -> Percept:
    """Parse one perceptor message; every joint of ``joint_names`` must be there."""
    time_s: float | None = None
    game_time: float | None = None
    mode: str | None = None
    angles: dict[str, float] = {}
    gyro = acc = None
    feet: dict[str, FootForce] = {}
    for expr in parse_sexp(text, "perceptor message"):
        if not isinstance(expr, list) or not expr or not isinstance(expr[0], str):
            continue
        head = expr[0]
        if head == "HJ":
            params = _params(expr)
            angles[_atom(params, "n", "HJ")] = math.radians(number(_atom(params, "ax", "HJ"), "HJ angle"))
        elif head == "time":
            time_s = number(_atom(_params(expr), "now", "time"), "time")
        elif head == "GS":
            params = _params(expr)
            if "t" in params:
                game_time = number(params["t"][0], "GS time")
            if "pm" in params:
                mode = str(params["pm"][0])
        elif head == "GYR":
            gyro = np.radians(_vector(_params(expr), "rt", "GYR"))
        elif head == "ACC":
            acc = _vector(_params(expr), "a", "ACC")
        elif head == "FRP":
            params = _params(expr)
            name = _atom(params, "n", "FRP")
            feet[name] = FootForce(ss_to_ours(_vector(params, "c", "FRP")), ss_to_ours(_vector(params, "f", "FRP")))
    missing = [n for n in joint_names if n not in angles]
    if time_s is None or missing or gyro is None or acc is None:
        lacks = (
            (["time"] if time_s is None else [])
            + (["GYR"] if gyro is None else [])
            + (["ACC"] if acc is None else [])
            + [f"HJ {n}" for n in missing[:3]]
            + (["..."] if len(missing) > 3 else [])
        )
        raise ServerError(
            f"malformed perceptor message from the server: no {', '.join(lacks)}; "
            "is the robot's scene rsg/agent/nao/nao_hetero.rsg of rcssserver3d 0.7.x?"
        )
    return Percept(
        time_s=time_s,
        game_time_s=game_time,
        play_mode=mode,
        q_rad=np.array([angles[n] for n in joint_names]),
        gyro_rad_s=ss_to_ours(gyro),
        acc_m_s2=ss_to_ours(acc),
        foot_forces=feet,
    )


def _params(expr: list[Sexp]) -> dict[str, list[Sexp]]:
    """``(HJ (n llj3) (ax 19.7))`` -> {"n": ["llj3"], "ax": ["19.7"]}."""
    out: dict[str, list[Sexp]] = {}
    for item in expr[1:]:
        if isinstance(item, list) and item and isinstance(item[0], str):
            out[item[0]] = item[1:]
    return out


def _atom(params: dict[str, list[Sexp]], key: str, what: str) -> str:
    values = params.get(key)
    if not values or not isinstance(values[0], str):
        raise ServerError(f"malformed {what} perceptor from the server: no ({key} …)")
    return values[0]


def _vector(params: dict[str, list[Sexp]], key: str, what: str) -> np.ndarray:
    values = params.get(key)
    if values is None or len(values) != 3:
        raise ServerError(f"malformed {what} perceptor from the server: ({key} x y z) expected")
    return np.array([number(v, f"{what} {key}") for v in values])
