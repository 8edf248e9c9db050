"""SimSparkWorld: the league's server behind the kick-world interface (``KickSimulator``).

One robot joins the game once per world (the server takes a second or two to build it); every
``reset`` then brings it to the same start as the kick world's, whatever the last kick did:

1. the game clock goes back to 0 in PlayOn (the monitor stream and the agent's percepts are
   paired by game time, which only runs in PlayOn);
2. the robot is held in the air, upright at the start spot (moved there every cycle, all
   velocities zeroed), while the hold controller (``world.stand``) drives its joints to the
   standing pose, until every joint is within 0.05° of it (at least ``pose_time_s[0]``, at
   most ``pose_time_s[1]``; the server cannot set joint angles, only joint velocities);
3. it is moved upright onto the field with its lowest sole corner 0.5 mm above it (as
   ``stand.place_on_ground`` does in the kick world) and holds the pose for
   ``WorldConfig.settle_s``;
4. the ball is put in front of the right foot as in the kick world (toe edge + ``ball_gap_m``
   + radius + offset in x, the foot's centre line + ``ball_lateral_m`` + offset in y), read
   from the server's exact foot transform; the next cycle is time 0.

Each cycle the agent gets the joint commands and ``(syn)``; the monitor sends the full scene
(requested every cycle: deltas lag up to 5 mm). Observations: q from the HJ perceptors, qd by
difference, the torso pose and the ball from the full scene (ball velocity by difference of
exact positions: the server's integrator moves a body by its new velocity times the cycle),
the gyro from GYR. Frames as in the kick world: x = kick direction, y left, z up, origin at
the start spot. The ball's spin is not reported, so the protocol simulates every roll to its
end here.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ConfigError, ServerError
from ..joints import CYCLE_S, joint_names
from ..policy import Action, Observation
from ..robot.nao_tables import nao_table
from ..simulator import trial_ball_offset
from ..world.ball import BALL_RADIUS_M
from ..world.config import WorldConfig
from ..world.stand import hold_velocity_rad_s, standing_pose_rad
from .agent import DEFAULT_AGENT_PORT, AgentConnection
from .frames import body_rotation_ours, box_corners_world, quat_wxyz
from .monitor import DEFAULT_MONITOR_PORT, MonitorConnection
from .perceptors import Percept
from .scene import Snapshot
from .server import LocalServer

SOLE_CLEARANCE_M: float = 0.0005
"""As ``stand.place_on_ground``: the lowest sole corner this far above the field."""
AIR_HEIGHT_M: float = 0.8
"""Where the robot is held (moved there every cycle, upright, velocities zeroed) while its
joints go to the standing pose: in the air nothing but the joint motors moves them."""
POSE_TOLERANCE_RAD: float = math.radians(0.05)
WAKE_RAD_S: float = 1e-3
GAME_TIME_MATCH_S: float = 0.006
"""A percept and a monitor message are of one cycle when their game times agree this well
(the percept prints two decimals)."""


@dataclass(frozen=True)
class ServerAddress:
    """Where a running server listens."""

    host: str = "127.0.0.1"
    agent_port: int = DEFAULT_AGENT_PORT
    monitor_port: int = DEFAULT_MONITOR_PORT

    @classmethod
    def parse(cls, text: str, monitor_port: int | None = None) -> ServerAddress:
        """``HOST[:PORT]`` (the agent port, default 3100); the monitor port defaults to 3200."""
        host, _, port = text.rpartition(":") if ":" in text else (text, "", "")
        try:
            agent = int(port) if port else DEFAULT_AGENT_PORT
        except ValueError:
            raise ConfigError(f"server {text!r}: expected HOST[:PORT] with a numeric port") from None
        for name, p in (("agent port", agent), ("monitor port", monitor_port)):
            if p is not None and not 0 < p < 65536:
                raise ConfigError(f"server {text!r}: {name} {p} is not in 1..65535")
        return cls(host or "127.0.0.1", agent, DEFAULT_MONITOR_PORT if monitor_port is None else monitor_port)


def sole_sizes(robot_type: int) -> dict[str, tuple[float, ...]]:
    """The box sizes of the parts a robot stands on, by monitor part name (``lfoot``, ``rtoe``, ...)."""
    bodies = {b.base: b.size_ss for b in nao_table(robot_type).bodies}
    return {f"{side}{b}": bodies[b] for side in "lr" for b in ("foot", "toe") if b in bodies}


def ball_spot(
    parts: dict[str, np.ndarray],
    soles: dict[str, tuple[float, ...]],
    config: WorldConfig,
    offset_m: tuple[float, float],
    foot: str = "right",
) -> np.ndarray:
    """The ball centre in the field frame, as ``KickWorld._place_ball`` puts it: ``ball_gap_m``
    ahead of the front edge of ``foot``'s sole boxes (foot and toe, from the parts' transforms),
    ``ball_lateral_m`` beside the foot, plus ``offset_m`` (the left foot's ball is the mirror
    image of the right foot's)."""
    side = foot[0]
    mirror = -1.0 if foot == "left" else 1.0
    toe_x = max(box_corners_world(parts[n], size)[:, 0].max() for n, size in soles.items() if n[0] == side)
    foot_y = float(parts[f"{side}foot"][1, 3])
    return np.array(
        [
            toe_x + config.ball_gap_m + BALL_RADIUS_M + offset_m[0],
            foot_y + mirror * (config.ball_lateral_m + offset_m[1]),
            BALL_RADIUS_M,
        ]
    )


class SimSparkWorld:
    """One robot and the ball in rcssserver3d (a running one, or a local one of its own)."""

    def __init__(
        self,
        config: WorldConfig | None = None,
        server: ServerAddress | None = None,
        *,
        timeout_s: float = 30.0,  # a loaded machine (load 20 on 2 cores) made 10 s too short
        spot_m: tuple[float, float] = (-5.0, 0.0),
        pose_time_s: tuple[float, float] = (0.2, 3.0),
        monitor_log_step_s: float | None = None,
    ) -> None:
        """``monitor_log_step_s``: a local server records its own monitor log at that step
        (``self.local.monitor_log_path``, as a match's log)."""
        self.config = config or WorldConfig()
        self.robot_type = self.config.robot_type
        self.joint_names: tuple[str, ...] = joint_names(self.robot_type)
        self.stand_pose_rad = standing_pose_rad(self.robot_type)
        self._pose_rad = self.stand_pose_rad
        self.timeout_s = timeout_s
        self.spot_field = np.array([spot_m[0], spot_m[1], 0.0])
        self.min_air_cycles, self.max_air_cycles = (round(t / CYCLE_S) for t in pose_time_s)
        self.settle_cycles = max(1, round(self.config.settle_s / CYCLE_S))
        self._sole_sizes = sole_sizes(self.robot_type)
        self.local: LocalServer | None = None
        self.agent: AgentConnection | None = None
        self.monitor: MonitorConnection | None = None
        self.step_count = 0
        self.ball_start_world = np.zeros(3)
        self.ball_offset_m = (0.0, 0.0)
        self.percept: Percept | None = None
        self.snapshot: Snapshot | None = None
        self._q_prev = np.zeros(len(self.joint_names))
        self._ball_prev = np.zeros(3)
        self._wake_sign = 1.0
        self._trainer: list[str] = []
        self._ball_placing: np.ndarray | None = None
        self._ball_placed: np.ndarray | None = None
        try:
            if server is None:
                self.local = LocalServer(monitor_log_step_s=monitor_log_step_s).start()
                server = ServerAddress("127.0.0.1", self.local.agent_port, self.local.monitor_port)
            self.server = server
            with self._guard():
                self.monitor = MonitorConnection.connect(server.host, server.monitor_port, timeout_s=timeout_s)
        except BaseException:
            self.close()
            raise

    # ---- episode control -------------------------------------------------------------------

    def reset(
        self,
        seed: int | None = None,
        *,
        ball_offset_m: tuple[float, float] | None = None,
        foot: str = "right",
        start_pose_rad: np.ndarray | None = None,
    ) -> Observation:
        """The start (module docstring) in ``start_pose_rad`` (default: the standing pose), the
        ball in front of ``foot`` (mirrored for the left foot, as in ``KickWorld.reset``) offset
        by ``ball_offset_m`` or by ``trial_ball_offset(seed, 0, range)``; the first observation
        (time 0)."""
        if foot not in ("left", "right"):
            raise ConfigError(f"foot {foot!r}; valid: left, right")
        self._pose_rad = self.stand_pose_rad if start_pose_rad is None else np.asarray(start_pose_rad, dtype=float)
        if ball_offset_m is None:
            ball_offset_m = (0.0, 0.0) if seed is None else trial_ball_offset(seed, 0, self.config.ball_offset_range_m)
        self._trainer, self._ball_placing, self._ball_placed = [], None, None
        with self._guard():
            if self.agent is None:
                self._connect()
            hold = self._hold
            air = self._move_text(AIR_HEIGHT_M)
            self._cycle(hold(), ["(playMode PlayOn)", air], restart_clock=True)
            for n in range(1, self.max_air_cycles):
                error = np.abs(self._pose_rad - self.percept.q_rad).max()  # type: ignore[union-attr]
                if n >= self.min_air_cycles and error < POSE_TOLERANCE_RAD:
                    break
                self._cycle(hold(), [air])
            self._cycle(hold(), [self._move_text(self._standing_height())])
            for _ in range(self.settle_cycles - 1):
                self._cycle(hold())
            ball = self._ball_spot(ball_offset_m, foot)
            self._cycle(hold(), [self._ball_text(ball)])
            self._q_prev = self.percept.q_rad.copy()  # type: ignore[union-attr]
            self._ball_prev = ball - self.spot_field
            self._cycle(hold())
            self.step_count = 0
            obs = self._observe()
        self.ball_start_world = obs.ball_pos_world.copy()
        self.ball_offset_m = (float(ball_offset_m[0]), float(ball_offset_m[1]))
        return obs

    def step(self, action: Action | np.ndarray) -> Observation:
        """One 20 ms cycle: the previous command acts, ``action``'s goes to the server and acts
        in the next cycle (the kick world's one-cycle lag)."""
        self.send_step(action)
        return self.receive_step()

    def send_step(self, action: Action | np.ndarray) -> None:
        """The first half of ``step``: ``action`` (and any trainer command) goes to the server,
        which runs its cycle while this process goes on (``step_simulators`` sends to many
        servers before it reads any); ``receive_step`` reads the cycle's percept and scene."""
        command = action.joint_velocity_rad_s if isinstance(action, Action) else action
        if self.agent is None:
            raise ServerError("step() before reset(): the server has no robot of ours yet")
        with self._guard():
            self._q_prev = self.percept.q_rad  # type: ignore[union-attr]
            # the velocity by difference starts from where the trainer put the ball, if it did
            self._ball_prev = self._ball_pos() if self._ball_placed is None else self._ball_placed
            self._ball_placed, self._ball_placing = self._ball_placing, None
            trainer, self._trainer = self._trainer, []
            self._send_cycle(np.asarray(command, dtype=float), trainer)

    def receive_step(self) -> Observation:
        """The second half of ``step``: the observation of the cycle ``send_step`` began."""
        with self._guard():
            self._receive_cycle()
            self.step_count += 1
            return self._observe()

    def set_ball(self, pos_world: np.ndarray, vel_world: ArrayLike = (0.0, 0.0, 0.0)) -> None:
        """Put the ball at ``pos_world`` with ``vel_world`` (our frame) and no spin (the trainer
        zeroes it): for ball experiments. It acts in the cycle of the next ``step``, so the
        observation of the step after that shows it (the kick world's ``set_ball`` acts at once)."""
        field = np.asarray(pos_world, dtype=float) + self.spot_field
        vel = np.asarray(vel_world, dtype=float)
        self._trainer.append("(ball (pos {:.6g} {:.6g} {:.6g})(vel {:.6g} {:.6g} {:.6g}))".format(*field, *vel))
        self._ball_placing = field - self.spot_field

    # ---- reading the state -------------------------------------------------------------------

    @property
    def time_s(self) -> float:
        return self.step_count * CYCLE_S

    def torso_transform_ss(self) -> np.ndarray:
        """The torso's 4×4 transform in the server's field frame."""
        assert self.snapshot is not None
        return self.snapshot.robot_parts["torso"]

    def torso_tilt_rad(self) -> float:
        return float(math.acos(max(-1.0, min(1.0, float(self.torso_transform_ss()[2, 2])))))

    def torso_height_m(self) -> float:
        return float(self.torso_transform_ss()[2, 3])

    def ball_angvel_world(self) -> None:
        """Not reported by the monitor (see the module docstring)."""
        return None

    def foot_contacts(self) -> np.ndarray:
        """(left, right): does the foot (or its toe) touch anything (FRP perceptors)?"""
        feet = self.percept.foot_forces if self.percept is not None else {}
        return np.array([any(n in feet for n in ("lf", "lf1")), any(n in feet for n in ("rf", "rf1"))])

    def _observe(self) -> Observation:
        p = self.percept
        assert p is not None and self.snapshot is not None
        torso = self.torso_transform_ss()
        ball = self._ball_pos()
        return Observation(
            time_s=self.step_count * CYCLE_S,
            step=self.step_count,
            q_rad=p.q_rad.copy(),
            qd_rad_s=(p.q_rad - self._q_prev) / CYCLE_S,
            torso_pos_world=torso[:3, 3] - self.spot_field,
            torso_quat_wxyz=quat_wxyz(body_rotation_ours(torso)),
            torso_angvel_local_rad_s=p.gyro_rad_s.copy(),
            ball_pos_world=ball,
            ball_vel_world=(ball - self._ball_prev) / CYCLE_S,
        )

    def _ball_pos(self) -> np.ndarray:
        assert self.snapshot is not None
        if self.snapshot.ball_world_ss is None:
            raise ServerError("the server's scene has no ball (is it the soccer simulation, naosoccersim.rb?)")
        return self.snapshot.ball_world_ss[:3, 3] - self.spot_field

    # ---- the start ---------------------------------------------------------------------------

    def _hold(self) -> np.ndarray:
        """The hold controller's command; never all zero: a zero command would let the
        server's physics put a still robot to sleep (auto-disable; a nonzero joint command
        wakes it), so a pose held exactly gets ±1e-3 rad/s on the neck yaw, alternating."""
        assert self.percept is not None
        command = hold_velocity_rad_s(self._pose_rad, self.percept.q_rad)
        if not np.any(command):
            self._wake_sign = -self._wake_sign
            command[0] = WAKE_RAD_S * self._wake_sign
        return command

    def _connect(self) -> None:
        """Our robot joins the game (connecting takes the server a second or two: once per world)."""
        assert self.monitor is not None
        self._monitor_until(lambda s: not s.robot_parts, "a server without robots (is another program using it?)")
        self.monitor.play_mode("PlayOn")
        self.agent = AgentConnection.connect(
            self.server.host, self.server.agent_port, robot_type=self.robot_type, timeout_s=self.timeout_s
        )
        self.percept = self.agent.percept
        self._pair()

    def _monitor_until(self, done, what: str) -> Snapshot:
        assert self.monitor is not None
        deadline = time.monotonic() + self.timeout_s
        while time.monotonic() < deadline:
            snap = self.monitor.receive()
            if self.monitor.scene.play_modes and done(snap):
                return snap
        raise ServerError(f"waited {self.timeout_s:g} s for {what}")

    def _move_text(self, height_m: float) -> str:
        x, y, _ = self.spot_field
        return f"(agent (unum 1)(team Left)(move {x:.6g} {y:.6g} {height_m:.6g} -90))"

    def _ball_text(self, pos_field: np.ndarray) -> str:
        return "(ball (pos {:.6g} {:.6g} {:.6g})(vel 0 0 0))".format(*pos_field.tolist())

    def _standing_height(self) -> float:
        """Torso height that puts the lowest sole corner ``SOLE_CLEARANCE_M`` above the field
        once the robot is turned upright (the move keeps the body relative to the torso)."""
        parts = self.snapshot.robot_parts  # type: ignore[union-attr]
        torso = parts["torso"]
        rel_z = [
            ((box_corners_world(parts[name], size) - torso[:3, 3]) @ torso[:3, :3])[:, 2].min()
            for name, size in self._sole_sizes.items()
        ]
        return SOLE_CLEARANCE_M - float(min(rel_z))

    def _ball_spot(self, offset_m: tuple[float, float], foot: str = "right") -> np.ndarray:
        return ball_spot(self.snapshot.robot_parts, self._sole_sizes, self.config, offset_m, foot)  # type: ignore[union-attr]

    # ---- one cycle -------------------------------------------------------------------------

    def _cycle(
        self,
        command_rad_s: np.ndarray | None,
        trainer: tuple[str, ...] | list[str] = (),
        *,
        restart_clock: bool = False,
    ) -> None:
        """Trainer commands and a full-scene request, then the joint command and ``(syn)``;
        the next percept and the monitor message of the same cycle. ``restart_clock``: set the
        game clock to 0 in this cycle (the percept of this cycle still shows the old clock)."""
        self._send_cycle(command_rad_s, trainer, restart_clock=restart_clock)
        self._receive_cycle(restart_clock=restart_clock)

    def _send_cycle(
        self,
        command_rad_s: np.ndarray | None,
        trainer: tuple[str, ...] | list[str] = (),
        *,
        restart_clock: bool = False,
    ) -> None:
        assert self.agent is not None and self.monitor is not None
        clock = "(time 0)" if restart_clock else ""
        self.monitor.sock.send(clock + "".join(trainer) + "(reqfullstate)")
        self.agent.send(command_rad_s)

    def _receive_cycle(self, *, restart_clock: bool = False) -> None:
        assert self.agent is not None
        self.percept = self.agent.receive()
        if restart_clock:
            self._monitor_until(
                lambda s: s.game_time_s is not None and s.game_time_s < 0.5, "the game clock to restart"
            )
            return
        self._pair()

    def _pair(self) -> None:
        """The monitor message of the percept's cycle (the same game time): the last one read,
        or one that follows (the server sends the scene of a cycle right after its physics)."""
        assert self.monitor is not None and self.percept is not None
        want = self.percept.game_time_s
        if want is None:
            raise ServerError("malformed perceptor message from the server: no game time (GS t)")
        snap = self.monitor.last
        while snap is None or snap.game_time_s is None or snap.game_time_s < want - GAME_TIME_MATCH_S:
            snap = self.monitor.receive()
        if snap.game_time_s > want + GAME_TIME_MATCH_S or not snap.robot_parts:
            raise ServerError(
                f"the monitor stream does not match the robot's percepts (game time {snap.game_time_s:g} s vs "
                f"{want:g} s); k2p needs a server in sync mode with the monitor every cycle ($agentSyncMode = true, "
                "$monitorStep = 0.02, as the servers k2p starts itself) and nothing else driving it"
            )
        self.snapshot = snap

    # ---- errors and cleanup ------------------------------------------------------------------

    def _guard(self):
        return _ServerGuard(self)

    def close(self) -> None:
        """Disconnect; stop the local server if this world started one."""
        for conn in (self.agent, self.monitor):
            if conn is not None:
                conn.close()
        self.agent = self.monitor = None
        if self.local is not None:
            self.local.stop()
            self.local = None

    def __enter__(self) -> SimSparkWorld:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class _ServerGuard:
    """Turns a lost connection to our own server into the server's own story (exit code, its
    last output lines), and closes the world on any error."""

    def __init__(self, world: SimSparkWorld) -> None:
        self.world = world

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind, exc, tb) -> None:
        if exc is None:
            return
        local = self.world.local
        if isinstance(exc, ServerError) and local is not None:
            local.wait_exit(1.0)  # a dying server closes its sockets a moment before it exits
        died = local is not None and not local.alive()
        story = local.describe_death() if died and local is not None else None
        if isinstance(exc, ServerError) and story:
            self.world.close()
            raise ServerError(f"{exc}; {story}") from None
