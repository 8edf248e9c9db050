"""KickSimulator: what the evaluation protocol needs from a simulator, and the per-trial start.

Two simulators implement it: the MuJoCo kick world (``world.KickWorld``, the default) and the
league's server (``simspark.SimSparkWorld``), so one protocol function (``evaluate.run_trial``)
runs unchanged on either. ``trial_ball_offset(seed, i, range)`` is the one rule for where the
ball of trial i under a seed lies, in every simulator and every command.
"""

from __future__ import annotations

from collections.abc import Callable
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


class WorldSettings(Protocol):
    """What the protocol reads from a world configuration (``WorldConfig`` for the Nao,
    ``t1.sim.T1WorldConfig`` for the T1)."""

    @property
    def robot_type(self) -> RobotId: ...

    @property
    def ball_offset_range_m(self) -> float: ...


WorldFactory = Callable[[Any], KickSimulator]
"""Makes one simulator for a world configuration (evaluation makes one per worker)."""
