"""One robot's connection to the server's agent port, in sync mode.

``AgentConnection.connect`` creates the robot (``(scene …)`` with the body type, then
``(init …)``) and returns the first percept; every ``step(joint_velocity_rad_s)`` sends one
command per joint and ``(syn)``, and returns the next percept. Measured timing: a command sent
with a cycle's ``(syn)`` acts in that cycle's physics step, and the percept that arrives after
it shows the state before that step; so a command answering the percept of cycle n acts from
n + 1 to n + 2, the kick world's one-cycle lag. ``close`` removes the robot from the server.
"""

from __future__ import annotations

import numpy as np

from ..joints import joint_names as canonical_joint_names
from .effectors import SYN, beam_message, effector_name, init_message, joint_velocity_message, scene_message
from .perceptors import Percept, parse_percept
from .wire import MessageSocket

DEFAULT_AGENT_PORT: int = 3100
TEAM_NAME: str = "k2p"


class AgentConnection:
    """A Nao of body type ``robot_type`` in the server, driven cycle by cycle."""

    def __init__(self, sock: MessageSocket, robot_type: int) -> None:
        self.sock = sock
        self.robot_type = robot_type
        self.joint_names: tuple[str, ...] = canonical_joint_names(robot_type)
        self.effectors: tuple[str, ...] = tuple(effector_name(n) for n in self.joint_names)
        self.percept: Percept | None = None

    @classmethod
    def connect(
        cls,
        host: str = "127.0.0.1",
        port: int = DEFAULT_AGENT_PORT,
        *,
        robot_type: int = 0,
        unum: int = 1,
        team: str = TEAM_NAME,
        timeout_s: float = 10.0,
    ) -> AgentConnection:
        """Create the robot; after this, ``percept`` holds the first percept."""
        sock = MessageSocket(host, port, timeout_s=timeout_s, what="agent connection")
        agent = cls(sock, robot_type)
        try:
            sock.send(scene_message(robot_type))
            sock.send(SYN)
            agent.receive()
            sock.send(init_message(unum, team) + SYN)
            agent.receive()
        except BaseException:
            sock.close()
            raise
        return agent

    def step(self, joint_velocity_rad_s: np.ndarray | None = None, extra: str = "") -> Percept:
        """Send this cycle's joint velocities [rad/s, canonical order] (None: no joint command)
        and any ``extra`` effector text (e.g. a beam), then ``(syn)``; return the next percept."""
        self.send(joint_velocity_rad_s, extra)
        return self.receive()

    def send(self, joint_velocity_rad_s: np.ndarray | None = None, extra: str = "") -> None:
        """The first half of ``step``: the command and ``(syn)`` go out; ``receive`` reads the percept."""
        text = extra
        if joint_velocity_rad_s is not None:
            text += joint_velocity_message(self.effectors, joint_velocity_rad_s)
        self.sock.send(text + SYN)

    def beam(self, x_m: float, y_m: float, yaw_deg: float = 0.0) -> Percept:
        """Beam to field (x, y) facing ``yaw_deg`` (0 = +x; only before kick-off, x <= 0)."""
        return self.step(None, beam_message(x_m, y_m, yaw_deg))

    def receive(self) -> Percept:
        """The second half of ``step``: the next percept."""
        self.percept = parse_percept(self.sock.receive(), self.joint_names)
        return self.percept

    def close(self) -> None:
        self.sock.close()
