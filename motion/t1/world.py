"""T1KickWorld: k2p's own fast T1 kick world, from the same model files and settings as the official
simulation (for training and quick evaluation).

The scene is compiled once from rcsssmj's ``environments/soccer/world.xml`` (field plane, ball,
``<option timestep="0.005" density="1.2" viscosity="0.00002"/>``) with ``robots/T1/robot.xml``
attached under the prefix the server gives player 1 of the left team, exactly as
``BaseSimulation._attach_agent`` attaches it; stepping is ``mj_step`` × 4 per cycle with the same
PD actuation (``sim.T1Sim``). What the official simulation adds and this world leaves out: the
field markers, goals and referee, the audio engine, the perception encoder (its values truncated
to 0.01°), and a fresh model per trial. A start is cached: the settled state is copied back for
every trial, so trials cost only the kick.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..policy import Observation
from .model import robot_xml, world_xml
from .sim import PARK_BALL_M, SPAWN_HEIGHT_M, T1Sim, T1WorldConfig

PREFIX = "r-1-1-"
"""The server's body prefix for player 1 of the left team (``AgentID(1, 1).prefix``)."""


def build_model() -> mujoco.MjModel:
    """The soccer environment with one T1 attached, as the server builds it."""
    world = mujoco.MjSpec.from_file(str(world_xml()))
    robot = mujoco.MjSpec.from_file(str(robot_xml()))
    frame = world.worldbody.add_frame()
    frame.attach_body(robot.body("torso"), PREFIX, "")
    return world.compile()


class T1KickWorld(T1Sim):
    """One T1, one ball, the package's field and physics (see the module docstring)."""

    def __init__(self, config: T1WorldConfig | None = None) -> None:
        super().__init__(config)
        model = build_model()
        self._bind(model, mujoco.MjData(model), PREFIX)
        self._settled: dict[bytes, mujoco.MjData] = {}

    def _start(self) -> None:
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        d.qpos[self._rq : self._rq + 7] = [0.0, 0.0, SPAWN_HEIGHT_M, 1.0, 0.0, 0.0, 0.0]
        d.qpos[self._jq] = 0.0
        d.ctrl[:] = 0.0
        self._ball_to(np.array([*PARK_BALL_M, 0.11]))

    def reset(
        self,
        seed: int | None = None,
        *,
        ball_offset_m: tuple[float, float] | None = None,
        foot: str = "right",
        start_pose_rad: np.ndarray | None = None,
    ) -> Observation:
        """See ``KickSimulator.reset``; the settled start is computed once per pose and copied back."""
        pose = self.stand_pose_rad if start_pose_rad is None else np.asarray(start_pose_rad, dtype=float)
        key = pose.tobytes()
        if key not in self._settled:
            super().reset(seed, ball_offset_m=(0.0, 0.0), foot=foot, start_pose_rad=pose)
            snapshot = mujoco.MjData(self.model)
            mujoco.mj_copyData(snapshot, self.model, self.data)
            self._settled[key] = snapshot
        mujoco.mj_copyData(self.data, self.model, self._settled[key])
        if ball_offset_m is None:
            from ..simulator import trial_ball_offset

            ball_offset_m = (0.0, 0.0) if seed is None else trial_ball_offset(seed, 0, self.config.ball_offset_range_m)
        self._place_ball(ball_offset_m, foot)
        self.step_count = 0
        return self.observe()
