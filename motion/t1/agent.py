"""T1Agent: a client of the rcssservermj server over its TCP protocol, that beams, waits and kicks.

Wire: every message is a 4-byte big-endian length, then an ASCII S-expression, as SimSpark's
(``simspark.wire``: the same framing, parser and socket).
The agent sends ``(init T1 <team> <unum>)`` first; then, once per server cycle (the server in sync
mode, ``--no-realtime``, waits for one message per agent and cycle), one message of 23 joint
commands ``(<effector> <q deg> <dq deg/s> <kp> <kd> <tau>)``, and a ``(beam x y theta_deg)`` while
the play mode allows it. Perceptions read: ``(time (now t))``, ``(GS ... (pm mode))``, the torso's
``(pos (n torso_pos) (p x y z))`` and ``(quat (n torso_quat) (q w x y z))``, the joints'
``(HJ (n q_llj1) (ax deg) (vx deg/s))`` (perceptor names, mapped to effector ids by
``t1.table``), and the ball in vision, ``(See (B (pol dist az el)) ...)``, turned into field
coordinates through the camera site's pose from the model's forward kinematics (torso pose and
head joints as perceived).

The plan: beam behind the ball (at the centre spot before kick-off) so that it lies in front of
the right foot, hold the standing pose for ``wait_s``, play the kick source (any Policy; its PD
targets are sent), then hold until ``after_s`` more have passed; the ball positions seen along
the way are kept.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from ..errors import ConfigError
from ..joints import CYCLE_S
from ..policy import Observation, Policy
from ..simspark.wire import MessageSocket, Sexp, number, parse_sexp
from ..world.stand import standing_pose_rad
from . import table
from .model import model_qpos_address, mujoco_robot


@dataclass
class Percept:
    """What one server message told the agent (None / empty where it said nothing)."""

    time_s: float | None = None
    play_mode: str | None = None
    torso_pos: np.ndarray | None = None
    torso_quat_wxyz: np.ndarray | None = None
    joints_deg: dict[str, tuple[float, float]] = field(default_factory=dict)
    ball_pol: tuple[float, float, float] | None = None


def read_percept(text: str) -> Percept:
    """The parts of one server message the agent uses (``wire.parse_sexp``; a bad number is a
    ``ServerError``)."""
    p = Percept()
    for node in parse_sexp(text, "perception"):
        if not isinstance(node, list) or not node or not isinstance(node[0], str):
            continue
        head, rest = node[0], node[1:]
        if head == "time":
            p.time_s = number(_sub(rest, "now")[0], "time")
        elif head == "GS":
            pm = _sub(rest, "pm")
            p.play_mode = str(pm[0]) if pm else None
        elif head == "pos":
            p.torso_pos = np.array([number(x, "torso position") for x in _sub(rest, "p")])
        elif head == "quat":
            p.torso_quat_wxyz = np.array([number(x, "torso orientation") for x in _sub(rest, "q")])
        elif head == "HJ":
            name = str(_sub(rest, "n")[0])
            p.joints_deg[name] = (
                number(_sub(rest, "ax")[0], "joint angle"),
                number(_sub(rest, "vx")[0], "joint speed"),
            )
        elif head == "See":
            for obj in rest:
                if isinstance(obj, list) and obj and obj[0] == "B":
                    pol = _sub(obj[1:], "pol")
                    p.ball_pol = (number(pol[0], "ball"), number(pol[1], "ball"), number(pol[2], "ball"))
    return p


def _sub(nodes: list[Sexp], key: str) -> list[Sexp]:
    for n in nodes:
        if isinstance(n, list) and n and n[0] == key:
            return n[1:]
    return [""]


class Camera:
    """The camera site's pose from the torso pose and the joint angles (the T1 model's FK)."""

    def __init__(self) -> None:
        self.model = mujoco_robot()
        self.data = mujoco.MjData(self.model)
        self._jq = model_qpos_address(self.model)
        self._site = self.model.site("camera").id

    def ball_world(self, torso_pos: np.ndarray, quat_wxyz: np.ndarray, q_rad: np.ndarray, pol) -> np.ndarray:
        d = self.data
        d.qpos[:3], d.qpos[3:7], d.qpos[self._jq] = torso_pos, quat_wxyz, q_rad
        mujoco.mj_kinematics(self.model, d)
        dist, az, el = pol[0], math.radians(pol[1]), math.radians(pol[2])
        local = dist * np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
        return d.site_xpos[self._site] + d.site_xmat[self._site].reshape(3, 3) @ local


@dataclass(frozen=True)
class AgentPlan:
    beam_xy_m: tuple[float, float] = (-0.28, 0.106)
    """Where the torso is beamed (field frame, left team: x towards the right goal); the ball waits
    at the centre spot, about 0.03 m in front of the right toe (as the evaluation protocol places it)."""
    wait_s: float = 1.0
    after_s: float = 4.0
    head_pitch_rad: float = 1.0
    """The head pitch the agent holds whatever the kick says: the ball 0.3 m ahead lies 70° below
    the camera's axis with the head level, outside the ±60° field of view."""


@dataclass
class AgentResult:
    ball_seen: list[tuple[float, np.ndarray]]
    """(server time, ball in field coordinates) each time the ball was seen."""
    cycles: int

    def ball_moved_m(self) -> float:
        """How far the ball's last seen position is from its first (0 when seen fewer than twice)."""
        if len(self.ball_seen) < 2:
            return 0.0
        return float(np.linalg.norm(self.ball_seen[-1][1][:2] - self.ball_seen[0][1][:2]))


class T1Agent:
    def __init__(self, host: str, port: int, team: str, unum: int, make_policy: Callable[[], Policy]) -> None:
        self.address = (host, port)
        self.team, self.unum = team, unum
        self.policy = make_policy()
        if self.policy.robot_type != table.ROBOT:
            raise ConfigError(f"the agent plays a T1 kick; the source is for robot {self.policy.robot_type!r}")
        self.camera = Camera()
        self._perceptor = {j.perceptor: i for i, j in enumerate(table.JOINTS)}
        self._head_pitch = table.JOINT_NAMES.index("he2")
        self.kp = np.array([j.kp for j in table.JOINTS])
        self.kd = np.array([j.kd for j in table.JOINTS])

    def run(self, plan: AgentPlan = AgentPlan(), timeout_s: float = 30.0) -> AgentResult:
        sock = MessageSocket(
            *self.address,
            timeout_s=timeout_s,
            what="agent connection",
            server="rcssservermj",
            sync_hint="rcssservermj --no-realtime",
        )
        try:
            sock.send(f"(init {table.MODEL_NAME} {self.team} {self.unum})")
            return self._loop(sock, plan)
        finally:
            sock.close()

    def _loop(self, sock: MessageSocket, plan: AgentPlan) -> AgentResult:
        stand = standing_pose_rad(table.ROBOT)
        n_wait, n_after = round(plan.wait_s / CYCLE_S), round(plan.after_s / CYCLE_S)
        seen: list[tuple[float, np.ndarray]] = []
        q = np.zeros(len(stand))
        qd = np.zeros(len(stand))
        torso = np.zeros(3)
        quat = np.array([1.0, 0.0, 0.0, 0.0])
        cycle, kick_start, kick_end = 0, n_wait, None
        while True:
            p = read_percept(sock.receive())
            for name, (ax, vx) in p.joints_deg.items():
                i = self._perceptor.get(name.removeprefix("q_"))
                if i is not None:
                    q[i], qd[i] = math.radians(ax), math.radians(vx)
            if p.torso_pos is not None:
                torso = p.torso_pos
            if p.torso_quat_wxyz is not None:
                quat = p.torso_quat_wxyz
            if p.ball_pol is not None and p.time_s is not None:
                seen.append((p.time_s, self.camera.ball_world(torso, quat, q, p.ball_pol)))
            commands = ""
            if cycle < kick_start:
                target, velocity = stand, np.zeros(len(stand))
                if p.play_mode in ("BeforeKickOff", "Goal_Left", "Goal_Right") and cycle < 5:
                    commands += f"(beam {plan.beam_xy_m[0]:.4f} {plan.beam_xy_m[1]:.4f} 0)"
            else:
                obs = _observation(cycle - kick_start, q, qd, torso, quat)
                if cycle == kick_start:
                    self.policy.reset(obs)
                action = self.policy.act(obs)
                target, velocity = action.q_target_rad, action.joint_velocity_rad_s
                if action.done and kick_end is None:
                    kick_end = cycle
            target = np.array(target, dtype=float)
            target[self._head_pitch] = plan.head_pitch_rad  # look down at the ball (vision: ±60°)
            commands += self._joint_commands(target, velocity)
            sock.send(commands)
            cycle += 1
            if kick_end is not None and cycle - kick_end >= n_after:
                return AgentResult(seen, cycle)

    def _joint_commands(self, q_rad: np.ndarray, dq_rad_s: np.ndarray) -> str:
        parts = [
            f"({j.name} {math.degrees(q):.3f} {math.degrees(dq):.3f} {kp:.2f} {kd:.2f} 0)"
            for j, q, dq, kp, kd in zip(table.JOINTS, q_rad, dq_rad_s, self.kp, self.kd, strict=True)
        ]
        return "".join(parts)


def _observation(step: int, q: np.ndarray, qd: np.ndarray, torso: np.ndarray, quat: np.ndarray) -> Observation:
    zeros = np.zeros(3)
    return Observation(step * CYCLE_S, step, q.copy(), qd.copy(), torso.copy(), quat.copy(), zeros, zeros, zeros)
