"""OfficialT1World: the official simulation, rcsssmj 0.2.1's ``SoccerSimulation``, driven in-process.

A fresh simulation per trial (its referee, play time and model start anew): ``init()``, one
``step`` before the player joins (quirk (a) of 0.2.1: ``add_players`` before the first step fails
in the audio engine), ``add_players([InitRequest("T1", team, 1)])``, then every control input
cleared (quirk (b): after the recompile ``data.ctrl`` holds garbage). The player is beamed to the
centre spot facing +x (``beam_agent``, allowed before kick-off), holds the start pose with PD
commands sent as ``MotorAction`` s through the agent, exactly what the server does with a
client's ``(lle1 q dq kp kd tau)``, and the ball is dropped in front of its kicking foot with the
referee's ``drop_ball`` (play on). The joint angles the policy sees are the perception encoder's
(degrees truncated to 0.01); torso and ball come from the simulation's state.
"""

from __future__ import annotations

import contextlib
import sys
import threading
from typing import Any

import mujoco
import numpy as np

from ..errors import ConfigError
from .model import EXTRA_HINT
from .sim import PARK_BALL_M, T1Sim, T1WorldConfig
from .table import MODEL_NAME

TEAM = "k2p"


def _rcsssmj():
    try:
        from rcsssmj.games.soccer.sim.soccer_sim import SoccerSimulation
        from rcsssmj.games.soccer.soccer_fields import create_soccer_field
        from rcsssmj.games.soccer.soccer_rules import create_soccer_rule_book
        from rcsssmj.sim.actions import InitRequest, MotorAction
    except ModuleNotFoundError as exc:
        raise ConfigError(EXTRA_HINT) from exc
    return SoccerSimulation, create_soccer_field, create_soccer_rule_book, InitRequest, MotorAction


_WARNING_LOCK = threading.Lock()


@contextlib.contextmanager
def _quirk_b_warnings_held():
    """MuJoCo's "Nan, Inf or huge value in CTRL" warnings of quirk (b), printed to stdout by
    default (they would spoil ``--json``), held back while a player joins: the control inputs are
    cleared right after. Other warnings pass to the previous handler."""
    with _WARNING_LOCK:
        previous = mujoco.get_mju_user_warning()

        def hold(message: str) -> None:
            if "in CTRL" not in message:
                if previous is not None:
                    previous(message)
                else:
                    print(f"WARNING: {message}", file=sys.stderr)

        mujoco.set_mju_user_warning(hold)
        try:
            yield
        finally:
            mujoco.set_mju_user_warning(previous)


def _trunc2(values: np.ndarray) -> np.ndarray:
    return np.trunc(values * 100.0) / 100.0


class OfficialT1World(T1Sim):
    """The KickSimulator over rcsssmj's SoccerSimulation (see the module docstring)."""

    def __init__(self, config: T1WorldConfig | None = None) -> None:
        super().__init__(config)
        self._lib = _rcsssmj()
        self.sim: Any = None
        self.agent: Any = None
        self._start()

    def _start(self) -> None:
        soccer_sim, create_field, create_rules, init_request, _ = self._lib
        sim = soccer_sim(field=create_field("fifa7vs7"), rules=create_rules("ssim"))
        if not sim.init():
            raise ConfigError("rcsssmj: SoccerSimulation.init() failed")
        sim.step([])  # quirk (a)
        with _quirk_b_warnings_held():
            agent = sim.add_players([init_request(MODEL_NAME, TEAM, 1)])[0]
        if agent is None:
            raise ConfigError("rcsssmj refused the T1 player")
        sim.mj_data.ctrl[:] = 0.0  # quirk (b)
        self.sim, self.agent = sim, agent
        prefix = agent.agent_id.prefix
        self._bind(sim.mj_model, sim.mj_data, prefix)
        sim.request_place_ball((*PARK_BALL_M, 0.11))
        sim.beam_agent(prefix + "beam", (0.0, 0.0, 0.0))

    def set_pd(self, q_target_rad: np.ndarray, dq_target_rad_s: np.ndarray) -> None:
        """The commands as the server's action parser makes them: one MotorAction per joint."""
        motor = self._lib[4]
        prefix = self.agent.agent_id.prefix
        self.agent.set_actions(
            [
                motor(prefix + name, float(q), float(dq), float(kp), float(kd), 0.0)
                for name, q, dq, kp, kd in zip(
                    self.joint_names, q_target_rad, dq_target_rad_s, self.kp, self.kd, strict=True
                )
            ]
        )

    def _cycle(self) -> None:
        self.sim.step([])

    def _place_ball(self, offset_m: tuple[float, float], foot: str) -> None:
        super()._place_ball(offset_m, foot)
        self.sim.request_drop_ball((float(self.ball_start_world[0]), float(self.ball_start_world[1])))
        self.ball_start_world = self.data.qpos[self._bq : self._bq + 3].copy()

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(q, dq) as the perception encoder reports them (degrees truncated to 0.01)."""
        q, dq = super().joint_state()
        return np.radians(_trunc2(np.degrees(q))), np.radians(_trunc2(np.degrees(dq)))
