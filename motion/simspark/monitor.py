"""The monitor port: the scene as the server sees it, and the trainer's commands.

The trainer commands (rcssserver3d's TrainerCommandParser) set the play mode, put the ball
somewhere with a velocity (which zeroes its spin), move a robot (upright, facing a yaw, all
velocities zeroed, joint angles kept) and ask for a full scene. The server reads them at the
start of a monitor cycle (k2p's servers run one every cycle, see server.py) and sends the scene
at the end of it, after the physics step; so a command sent before an agent's ``(syn)`` of
cycle n acts in cycle n, and the monitor message of cycle n shows its effect.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ConfigError
from .scene import SceneGraph, Snapshot
from .wire import MessageSocket

DEFAULT_MONITOR_PORT: int = 3200
PLAY_MODES: tuple[str, ...] = ("BeforeKickOff", "PlayOn", "KickOff_Left", "KickOff_Right", "GameOver")
"""The play modes k2p sets (the server knows more)."""


def _vec(v: ArrayLike, what: str) -> str:
    a = np.asarray(v, dtype=float)
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise ConfigError(f"{what} must be 3 finite numbers, got {v!r}")
    return " ".join(f"{x:.6g}" for x in a.tolist())


class MonitorConnection:
    """A monitor/trainer connection; ``scene`` keeps the ball and robot transforms."""

    def __init__(self, sock: MessageSocket) -> None:
        self.sock = sock
        self.scene = SceneGraph()
        self.last: Snapshot | None = None

    @classmethod
    def connect(
        cls, host: str = "127.0.0.1", port: int = DEFAULT_MONITOR_PORT, *, timeout_s: float = 10.0
    ) -> MonitorConnection:
        return cls(MessageSocket(host, port, timeout_s=timeout_s, what="monitor connection"))

    # ---- trainer commands (sent now, acted on in the server's next monitor cycle) ------------

    def play_mode(self, mode: str) -> None:
        if mode not in PLAY_MODES:
            raise ConfigError(f"play mode {mode!r}; valid: {', '.join(PLAY_MODES)}")
        self.sock.send(f"(playMode {mode})")

    def place_ball(self, pos_world_ss: np.ndarray, vel_world_ss: ArrayLike = (0.0, 0.0, 0.0)) -> None:
        """Ball centre at ``pos`` [m] with velocity ``vel`` [m/s] and no spin (field frame)."""
        self.sock.send(f"(ball (pos {_vec(pos_world_ss, 'ball position')})(vel {_vec(vel_world_ss, 'ball velocity')}))")

    def place_agent(self, pos_world_ss: np.ndarray, yaw_deg: float, *, unum: int = 1, team: str = "Left") -> None:
        """Torso centre at ``pos`` [m], upright, facing ``yaw_deg`` (0 = field +x); velocities
        zeroed, joint angles kept."""
        if team not in ("Left", "Right"):
            raise ConfigError(f"team {team!r}; valid: Left, Right")
        # The server's rotation is about z, applied to the robot's own frame, whose forward
        # axis is +Y: facing field +x needs -90°.
        self.sock.send(
            f"(agent (unum {int(unum)})(team {team})(move {_vec(pos_world_ss, 'agent position')} {yaw_deg - 90.0:.6g}))"
        )

    def request_full_state(self) -> None:
        self.sock.send("(reqfullstate)")

    # ---- the scene ---------------------------------------------------------------------------

    def receive(self) -> Snapshot:
        """Apply the next monitor message."""
        self.last = self.scene.update(self.sock.receive())
        return self.last

    def drain(self) -> Snapshot | None:
        """Apply every message already waiting; the newest snapshot (None if none waited)."""
        out = None
        while self.sock.pending():
            out = self.receive()
        return out

    def close(self) -> None:
        self.sock.close()
