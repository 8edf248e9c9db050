"""The ball and the server's drag law F = −c·v·(1 + s·b^−|v|).

Constants: mass 0.026 kg, radius 0.042 m (nao-model-facts.md §3), c = 0.018 N·s/m, s = 1.5,
b = 3 (issue [A] item 3). The law is linear in v with a speed-dependent coefficient
c_eff(|v|) = c·(1 + s·b^−|v|); the world applies it as damping of the ball's translational
degrees of freedom (exact within the substeps for the linear part, the factor refreshed each
cycle), so the drag can never reverse the ball.

A ball that rolls without slipping carries the extra inertia of its spin: m_eff = m + I/r² =
1.4·m for a solid sphere. Hence the stopping distance from v0 is
∫₀^v0 m_eff / c_eff(v) dv: 4.48, 8.44 and 12.47 m from 3, 5 and 7 m/s.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import quad, solve_ivp

BALL_MASS_KG: float = 0.026
BALL_RADIUS_M: float = 0.042
DRAG_C: float = 0.018
DRAG_S: float = 1.5
DRAG_B: float = 3.0
ROLLING_MASS_FACTOR: float = 1.4
"""m_eff / m of a rolling solid sphere (1 + 2/5)."""
GRAVITY_M_S2: float = 9.81


def drag_coefficient(speed_m_s: float | np.ndarray) -> float | np.ndarray:
    """c_eff(|v|) = c·(1 + s·b^−|v|) [N·s/m]; the drag force is −c_eff·v."""
    return DRAG_C * (1.0 + DRAG_S * np.power(DRAG_B, -np.abs(speed_m_s)))


def drag_force(vel_m_s: np.ndarray) -> np.ndarray:
    """Drag force on the ball [N] for a velocity vector [m/s]."""
    v = np.asarray(vel_m_s, dtype=float)
    return -drag_coefficient(float(np.linalg.norm(v))) * v


def rolling_stop_distance_m(speed_m_s: float) -> float:
    """Distance a ball rolling without slipping at ``speed_m_s`` covers before it stops."""
    m_eff = ROLLING_MASS_FACTOR * BALL_MASS_KG
    return float(quad(lambda v: m_eff / float(drag_coefficient(v)), 0.0, speed_m_s)[0])


def _vertical_flight(z0_m: float, vz0_m_s: float, stop: str) -> tuple[float, float]:
    """Integrate a vertical flight under gravity and drag until the ball bottom reaches the
    ground (``stop="ground"``) or the apex (``stop="apex"``); returns (height, velocity)."""

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        v = y[1]
        return [v, -GRAVITY_M_S2 - float(drag_coefficient(v)) * v / BALL_MASS_KG]

    def event(_t: float, y: np.ndarray) -> float:
        return y[0] if stop == "ground" else y[1]

    event.terminal, event.direction = True, -1
    sol = solve_ivp(rhs, (0.0, 10.0), [z0_m, vz0_m_s], events=event, rtol=1e-10, atol=1e-12)
    z, v = sol.y_events[0][0]
    return float(z), float(v)


def impact_speed_m_s(drop_height_m: float) -> float:
    """Speed at the ground of a ball dropped from rest, bottom at ``drop_height_m``."""
    return abs(_vertical_flight(drop_height_m, 0.0, "ground")[1])


def bounce_height_m(drop_height_m: float, restitution: float) -> float:
    """Apex (ball bottom) after one bounce of a ball dropped from rest with its bottom at
    ``drop_height_m``: the drag law acts in the air, the bounce is instantaneous."""
    return _vertical_flight(0.0, restitution * impact_speed_m_s(drop_height_m), "apex")[0]


def roll_out(speed_m_s: float, max_time_s: float, stop_speed_m_s: float) -> tuple[float, float]:
    """(distance [m], time [s]) a ball rolling without slipping at ``speed_m_s`` covers until
    its speed falls below ``stop_speed_m_s`` or ``max_time_s`` has passed (drag law only)."""
    if speed_m_s <= stop_speed_m_s or max_time_s <= 0:
        return 0.0, 0.0
    m_eff = ROLLING_MASS_FACTOR * BALL_MASS_KG

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        v = max(y[1], 0.0)
        return [v, -float(drag_coefficient(v)) * v / m_eff]

    def slow(_t: float, y: np.ndarray) -> float:
        return y[1] - stop_speed_m_s

    slow.terminal, slow.direction = True, -1
    sol = solve_ivp(rhs, (0.0, max_time_s), [0.0, speed_m_s], events=slow, rtol=1e-9, atol=1e-12)
    return float(sol.y[0, -1]), float(sol.t[-1])
