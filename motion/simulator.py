"""KickSimulator: what the evaluation protocol needs from a simulator, and the per-trial start.

Two simulators implement it: the MuJoCo kick world (``world.KickWorld``, the default) and the
league's server (``simspark.SimSparkWorld``), so one protocol function (``evaluate.run_trial``)
runs unchanged on either. ``trial_ball_offset(seed, i, range)`` is the one rule for where the
ball of trial i under a seed lies, in every simulator and every command.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np

from .joints import RobotId
from .policy import Action, Observation


def trial_ball_offset(seed: int, trial: int, range_m: float) -> tuple[float, float]:
    """The ball offset (x, y) of trial ``trial`` under ``seed`` [m]: uniform in ± ``range_m``."""
    rng = np.random.default_rng([int(seed), int(trial)])
    dx, dy = rng.uniform(-range_m, range_m, size=2)
    return float(dx), float(dy)


@runtime_checkable
class KickSimulator(Protocol):
    """One robot and one ball, stepped one 20 ms server cycle at a time. Frames as in
    ``Observation`` (x = kick direction, y left, z up; the torso starts at x = y = 0)."""

    @property
    def robot_type(self) -> RobotId:
        """A Nao body type 0-4 or ``"t1"`` (read-only here: an ``int`` attribute satisfies it)."""
        ...

    joint_names: tuple[str, ...]
    ball_start_world: np.ndarray
    """Where the ball lay at time 0 of the current trial (3,) [m]."""
    stand_pose_rad: np.ndarray
    """The standing pose the start settles in (n_joints,) [rad]."""

    def reset(
        self,
        seed: int | None = None,
        *,
        ball_offset_m: tuple[float, float] | None = None,
        foot: str = "right",
        start_pose_rad: np.ndarray | None = None,
    ) -> Observation:
        """The robot settled in ``start_pose_rad`` (default: the standing pose), the ball in
        front of ``foot`` ("right" or "left"; the left foot's spot is the mirror image of the
        right's) offset by ``ball_offset_m`` (or by ``trial_ball_offset(seed, 0, range)``; none
        without either); the first observation (time 0)."""
        ...

    def step(self, action: Action | np.ndarray) -> Observation:
        """One cycle: ``action`` goes in flight, the previous one acts."""
        ...

    def torso_tilt_rad(self) -> float:
        """Angle between the torso's z axis and the vertical."""
        ...

    def torso_height_m(self) -> float:
        """Height of the torso centre above the field."""
        ...

    def ball_angvel_world(self) -> np.ndarray | None:
        """The ball's spin (3,) [rad/s], or None when the simulator does not report it (the
        protocol then simulates every roll to its end)."""
        ...

    def close(self) -> None:
        """Release what the simulator holds (a server process, connections)."""
        ...


def step_simulators(worlds: Sequence[KickSimulator], actions: Sequence[Action | np.ndarray]) -> list[Observation]:
    """``world.step(action)`` for each simulator and its action, taken together where they can be:
    our kick worlds a cycle at once (``world.kick_world.step_worlds``: the motor's vector work once
    for all, bit for bit the same physics), and simulators that split a step in two
    (``send_step``/``receive_step``: the league's server, one process per world) are all sent
    their command before any is read, so the servers run their cycles side by side. The rest
    step in turn. Returns the observations in the worlds' order."""
    from .world.kick_world import KickWorld, step_worlds

    out: list[Observation | None] = [None] * len(worlds)
    kick = [(i, w) for i, w in enumerate(worlds) if isinstance(w, KickWorld)]
    split = [i for i, w in enumerate(worlds) if not isinstance(w, KickWorld) and hasattr(w, "send_step")]
    for i in split:  # the servers run their cycles while our worlds step here
        worlds[i].send_step(actions[i])  # type: ignore[attr-defined]
    if kick:
        for (i, _), obs in zip(kick, step_worlds([w for _, w in kick], [actions[i] for i, _ in kick]), strict=True):
            out[i] = obs
    for i in split:
        out[i] = worlds[i].receive_step()  # type: ignore[attr-defined]
    return [o if o is not None else w.step(a) for w, a, o in zip(worlds, actions, out, strict=True)]


class WorldSettings(Protocol):
    """What the protocol reads from a world configuration (``WorldConfig`` for the Nao,
    ``t1.sim.T1WorldConfig`` for the T1)."""

    @property
    def robot_type(self) -> RobotId: ...

    @property
    def ball_offset_range_m(self) -> float: ...


WorldFactory = Callable[[Any], KickSimulator]
"""Makes one simulator for a world configuration (evaluation makes one per worker)."""
