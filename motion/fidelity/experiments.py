"""The paired experiments: each a small function of one ``Simulator`` that returns its figures.

A figure is compared between the simulators by its own rule (``Figure.agrees``): a relative
bound (ball roll-out 5 %, bounce apex 10 %, kick distance 15 %), an absolute one (stand), an RMS
bound on a whole trace (joint responses, 0.02 rad), the sign (kick lateral) or the outcome
(falls). ``run_experiments`` runs every experiment on every simulator and pairs the figures.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..joints import CYCLE_S
from ..world.ball import BALL_RADIUS_M
from .backend import Simulator
from .kicks import DEFAULT_EXTERNAL, SharedKick, kick_figures

BALL_START_WORLD = np.array([1.0, 2.0])
"""Where the ball experiments start (x, y): 2 m to the robot's left, clear of it."""
ROLL_SPEEDS_M_S: tuple[float, ...] = (3.0, 5.0, 7.0)
ROLL_STOP_SPEED_M_S: float = 0.01
ROLL_MAX_S: float = 12.0
ROLLING_FACTOR: float = 7.0 / 5.0
"""A sliding ball without spin keeps 5/7 of its speed once it rolls (angular momentum about the
contact point), so a rolling start at v is made by sliding off at 7/5·v, in both simulators."""
DROP_HEIGHT_M: float = 1.0
DROP_S: float = 2.5

RULES: tuple[str, ...] = ("relative", "absolute", "rms", "sign", "outcome", "report")
RELATIVE_FLOOR: float = 0.05
"""Two values both smaller than this (e.g. a ball neither kick touched) agree under the relative rule."""


@dataclass(frozen=True)
class Figure:
    """One figure of one experiment in each simulator. ``trace_*``: the traces an RMS rule
    compares (joint responses); ``value`` is then the trace's last value."""

    experiment: str
    name: str
    unit: str
    rule: str
    bound: float
    values: dict[str, float] = field(default_factory=dict)
    traces: dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    def difference(self, a: str = "mujoco", b: str = "simspark") -> float | None:
        """a − b by the figure's rule: relative (a/b − 1), RMS of the traces, or plain a − b."""
        if a not in self.values or b not in self.values:
            return None
        va, vb = self.values[a], self.values[b]
        if self.rule == "relative":
            if max(abs(va), abs(vb)) < RELATIVE_FLOOR:
                return 0.0
            return va / vb - 1.0 if vb != 0 else math.inf
        if self.rule == "rms":
            ta, tb = self.traces[a], self.traces[b]
            n = min(len(ta), len(tb))
            return float(np.sqrt(np.mean((ta[:n] - tb[:n]) ** 2)))
        return va - vb

    def agrees(self, a: str = "mujoco", b: str = "simspark") -> bool | None:
        d = self.difference(a, b)
        if d is None or self.rule == "report":
            return None
        va, vb = self.values[a], self.values[b]
        if not (math.isfinite(va) and math.isfinite(vb)):
            return None
        if self.rule in ("relative", "absolute", "rms"):
            return abs(d) <= self.bound
        if self.rule == "sign":
            return bool(np.sign(va) == np.sign(vb)) or max(abs(va), abs(vb)) < RELATIVE_FLOOR
        return bool((va >= 0.5) == (vb >= 0.5))  # outcome: fall rate on the same side of one half

    def to_dict(self) -> dict:
        """JSON-ready: a figure a simulator could not give (NaN, e.g. no launch) is null."""

        def finite(x: float | None) -> float | None:
            return x if x is not None and math.isfinite(x) else None

        return {
            "experiment": self.experiment,
            "figure": self.name,
            "unit": self.unit,
            "rule": self.rule,
            "bound": self.bound,
            "values": {k: finite(v) for k, v in self.values.items()},
            "difference": finite(self.difference()),
            "agrees": self.agrees(),
            **({"traces": {k: [round(float(x), 6) for x in v] for k, v in self.traces.items()}} if self.traces else {}),
        }


# ---- the ball --------------------------------------------------------------------------------


def _rest_distance(track: np.ndarray, from_index: int = 0) -> float:
    """Distance in the plane from the track's point ``from_index`` to where the ball stopped."""
    speed = np.linalg.norm(np.diff(track[:, :2], axis=0), axis=1) / CYCLE_S
    stopped = np.nonzero(speed < ROLL_STOP_SPEED_M_S)[0]
    end = int(stopped[stopped >= from_index][0]) + 1 if np.any(stopped >= from_index) else len(track) - 1
    return float(np.linalg.norm(track[end, :2] - track[from_index, :2]))


def ball_rollout(sim: Simulator) -> list[tuple[str, float]]:
    """Rest distance from sliding starts (no spin) at 3, 5, 7 m/s, and from rolling starts
    (measured from the cycle where a ball slid off at 7/5·v has slowed to v)."""
    out = []
    cycles = round(ROLL_MAX_S / CYCLE_S)
    for v in ROLL_SPEEDS_M_S:
        start = np.array([*BALL_START_WORLD, BALL_RADIUS_M])
        track = sim.ball_track(start, np.array([v, 0.0, 0.0]), cycles)
        out.append((f"sliding {v:g} m/s", _rest_distance(np.vstack([start, track]))))
    for v in ROLL_SPEEDS_M_S:
        start = np.array([*BALL_START_WORLD, BALL_RADIUS_M])
        track = np.vstack([start, sim.ball_track(start, np.array([ROLLING_FACTOR * v, 0.0, 0.0]), cycles)])
        speed = np.linalg.norm(np.diff(track[:, :2], axis=0), axis=1) / CYCLE_S
        first = int(np.argmax(speed <= v))  # the cycle whose motion is at v or slower starts at track[first]
        out.append((f"rolling {v:g} m/s", _rest_distance(track, first)))
    return out


def drop_apexes(sim: Simulator) -> list[tuple[str, float]]:
    """First and second apex of the ball's bottom after a drop from rest, bottom at 1 m."""
    start = np.array([*BALL_START_WORLD, DROP_HEIGHT_M + BALL_RADIUS_M])
    z = sim.ball_track(start, np.zeros(3), round(DROP_S / CYCLE_S))[:, 2] - BALL_RADIUS_M
    vz = np.diff(z)
    apexes = [float(z[i]) for i in range(1, len(vz)) if vz[i - 1] > 0 >= vz[i] and z[i] > 0.005]
    apexes += [0.0, 0.0]
    return [("first apex", apexes[0]), ("second apex", apexes[1])]


# ---- joints ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class JointProbe:
    label: str
    joint: str
    in_air: bool
    speed_rad_s: float
    cycles: int = 10
    """Cycles at +speed, then as many at −speed, then as many at 0 (the joint left to its load)."""

    def command(self) -> np.ndarray:
        n = self.cycles
        return np.r_[np.full(n, self.speed_rad_s), np.full(n, -self.speed_rad_s), np.zeros(n)]


JOINT_PROBES: tuple[JointProbe, ...] = (
    JointProbe("air: left shoulder pitch", "laj1", True, 4.0),
    JointProbe("air: right hip pitch", "rlj3", True, 4.0),
    JointProbe("air: right knee", "rlj4", True, -4.0),
    JointProbe("standing: left (support) hip pitch", "llj3", False, 2.0),
    JointProbe("standing: left (support) knee", "llj4", False, -2.0),
    JointProbe("standing: right ankle pitch", "rlj5", False, 2.0),
)


def joint_responses(sim: Simulator) -> list[tuple[str, np.ndarray]]:
    return [(p.label, sim.joint_trace(p.joint, p.command(), p.in_air)) for p in JOINT_PROBES]


# ---- standing --------------------------------------------------------------------------------

STAND_S: float = 10.0


def standing(sim: Simulator) -> list[tuple[str, float]]:
    trace = sim.stand(round(STAND_S / CYCLE_S))
    p = trace.torso_pos_world
    return [
        ("max torso tilt", math.degrees(float(trace.tilt_rad.max()))),
        ("drift", float(np.linalg.norm(p[-1, :2] - p[0, :2]))),
        ("height change", float(p[-1, 2] - p[0, 2])),
    ]


# ---- all of them -----------------------------------------------------------------------------


def run_experiments(
    sims: Sequence[Simulator],
    kicks: Sequence[SharedKick],
    trials: int,
    progress: Callable[[str], None] | None = None,
    external: Path = DEFAULT_EXTERNAL,
) -> list[Figure]:
    """Every experiment on every simulator, paired into figures (in table order)."""
    say = progress or (lambda _msg: None)
    figures: dict[tuple[str, str], Figure] = {}

    def put(
        experiment: str,
        name: str,
        unit: str,
        rule: str,
        bound: float,
        sim: str,
        value: float,
        trace: np.ndarray | None = None,
    ) -> None:
        f = figures.setdefault((experiment, name), Figure(experiment, name, unit, rule, bound))
        f.values[sim] = float(value)
        if trace is not None:
            f.traces[sim] = trace

    for sim in sims:
        say(f"{sim.name}: ball roll-out")
        for name, value in ball_rollout(sim):
            put("ball roll-out", name, "m", "relative", 0.05, sim.name, value)
        say(f"{sim.name}: drop")
        for name, value in drop_apexes(sim):
            put("ball drop from 1 m", name, "m", "relative", 0.10, sim.name, value)
        say(f"{sim.name}: joint responses")
        for name, trace in joint_responses(sim):
            put("joint response", name, "rad", "rms", 0.02, sim.name, trace[-1], trace)
        say(f"{sim.name}: standing {STAND_S:g} s")
        for name, value, bound in zip(
            ("max torso tilt", "drift", "height change"),
            [v for _n, v in standing(sim)],
            (0.5, 0.01, 0.005),
            strict=True,
        ):
            put(
                f"standing {STAND_S:g} s",
                name,
                "deg" if name == "max torso tilt" else "m",
                "absolute",
                bound,
                sim.name,
                value,
            )
        for kick in kicks:
            say(f"{sim.name}: kick {kick.label} ({trials} trials)")
            for name, unit, rule, bound, value in kick_figures(sim, kick, trials, external):
                put(f"kick {kick.label}", name, unit, rule, bound, sim.name, value)
    return list(figures.values())
