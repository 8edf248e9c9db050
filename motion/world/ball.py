"""The ball and the server's drag: a linear force −c·v and a torque −c_w·ω (ball.rsg's
DragController: LinearDrag 0.01, AngularDrag 5e-5, added to the ODE body every step).

Constants: mass 0.026 kg, radius 0.042 m (naosoccersim.rb), solid-sphere inertia 2/5·m·r².
A ball rolling without slipping at v spins at ω = v/r; the angular drag then acts like a force
c_w/r² at the contact, and the spin adds the inertia I/r² = 2/5·m, so the rolling ball slows
exponentially, dv/dt = −k·v with k = (c + c_w/r²)/(7/5·m) = 1.052 /s: it stops after v0/k
(2.85, 4.75, 6.65 m from 3, 5, 7 m/s). A ball set moving without spin (the trainer's
``(ball (vel ...))``) first slides; friction spins it up until it rolls at 5/7 of its speed
(angular momentum about the contact point is kept), so it stops after 5/7·v0/k. The same sums
hold for the server's explicit 20 ms steps: Σ h·v0·(1 − h·k)^n = v0/k.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

BALL_MASS_KG: float = 0.026
BALL_RADIUS_M: float = 0.042
LINEAR_DRAG_N_S_M: float = 0.01
ANGULAR_DRAG_N_M_S: float = 5e-5
ROLLING_MASS_FACTOR: float = 1.4
"""m_eff / m of a rolling solid sphere (1 + 2/5)."""
ROLLING_SPEED_FRACTION: float = 5.0 / 7.0
"""Speed a ball sliding without spin keeps once it rolls."""
GRAVITY_M_S2: float = 9.81
ROLLING_DECAY_PER_S: float = (LINEAR_DRAG_N_S_M + ANGULAR_DRAG_N_M_S / BALL_RADIUS_M**2) / (
    ROLLING_MASS_FACTOR * BALL_MASS_KG
)
"""k of dv/dt = −k·v for a rolling ball: 1.052 /s."""


def drag_force(vel_m_s: np.ndarray) -> np.ndarray:
    """Linear drag force on the ball [N] for a velocity vector [m/s]."""
    return -LINEAR_DRAG_N_S_M * np.asarray(vel_m_s, dtype=float)


def rolling_stop_distance_m(speed_m_s: float) -> float:
    """Distance a ball rolling without slipping at ``speed_m_s`` covers before it stops."""
    return speed_m_s / ROLLING_DECAY_PER_S


def sliding_stop_distance_m(speed_m_s: float) -> float:
    """Distance a ball set moving at ``speed_m_s`` without spin covers before it stops (the
    short sliding phase counted at the rolling speed)."""
    return rolling_stop_distance_m(ROLLING_SPEED_FRACTION * speed_m_s)


def roll_out(speed_m_s: float, max_time_s: float, stop_speed_m_s: float) -> tuple[float, float]:
    """(distance [m], time [s]) a ball rolling without slipping at ``speed_m_s`` covers until
    its speed falls below ``stop_speed_m_s`` or ``max_time_s`` has passed."""
    if speed_m_s <= stop_speed_m_s or max_time_s <= 0:
        return 0.0, 0.0
    k = ROLLING_DECAY_PER_S
    t = min(math.log(speed_m_s / stop_speed_m_s) / k, max_time_s)
    return speed_m_s * (1.0 - math.exp(-k * t)) / k, t


def _vertical_flight(z0_m: float, vz0_m_s: float, stop: str) -> tuple[float, float]:
    """Integrate a vertical flight under gravity and linear drag until the ball bottom reaches
    the ground (``stop="ground"``) or the apex (``stop="apex"``); returns (height, velocity)."""
    k = LINEAR_DRAG_N_S_M / BALL_MASS_KG

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        return [y[1], -GRAVITY_M_S2 - k * y[1]]

    def event(_t: float, y: np.ndarray) -> float:
        return y[0] if stop == "ground" else y[1]

    event.terminal, event.direction = True, -1
    sol = solve_ivp(rhs, (0.0, 10.0), [z0_m, vz0_m_s], events=event, rtol=1e-10, atol=1e-12)
    z, v = sol.y_events[0][0]
    return float(z), float(v)


def impact_speed_m_s(drop_height_m: float) -> float:
    """Speed at the ground of a ball dropped from rest, bottom at ``drop_height_m``."""
    return abs(_vertical_flight(drop_height_m, 0.0, "ground")[1])


def apex_after_launch_m(vz_m_s: float) -> float:
    """Apex of the ball's bottom after leaving the ground upwards at ``vz_m_s``."""
    return _vertical_flight(0.0, vz_m_s, "apex")[0]


def bounce_height_m(drop_height_m: float, restitution: float) -> float:
    """Apex (ball bottom) after one bounce of a ball dropped from rest with its bottom at
    ``drop_height_m``: linear drag in the air, an instantaneous bounce."""
    return apex_after_launch_m(restitution * impact_speed_m_s(drop_height_m))
