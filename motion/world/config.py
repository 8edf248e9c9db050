"""WorldConfig: every number of the kick world, frozen and validated once.

The physics substep and the contact parameters are ours to choose (DESIGN.md, "The
simulation"); docs/simulation.md gives each choice and its measured effect.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ConfigError
from ..joints import CYCLE_S, MAX_TORQUE_NM, check_robot_type

STOP_RULES: tuple[str, ...] = ("server", "off")
"""``server``: a joint at or beyond a stop keeps its previous motor velocity unless the new
command moves it back into range (see actuation.py); ``off``: every command is applied."""

INTEGRATORS: tuple[str, ...] = ("implicitfast", "implicit", "euler")
CONES: tuple[str, ...] = ("pyramidal", "elliptic")
BALL_CONTACTS: tuple[str, ...] = ("server", "mujoco")
"""``server``: the ball meets the robot as in the server's one 20 ms ODE step per cycle
(ball_contact.py); ``mujoco``: MuJoCo contact pairs every substep (``ball_robot_friction``,
``ball_robot_solref``)."""
TORQUE_CAP_RULES: tuple[str, ...] = ("cycle", "substep")
"""``cycle``: a motor's impulse over each 20 ms cycle is at most cap × 20 ms, spent as early in
the cycle as the joint needs it (ODE's motor in the server's one step: the velocity is reached at
the start of the cycle, the torque averaged over the cycle is ≤ cap); ``substep``: |torque| ≤ cap
in every substep."""
BALL_CONTACT_MOTORS: tuple[str, ...] = ("hold", "free")
"""``hold``: during a server ball contact the robot's motors hold its joints' velocities (ODE
solves the contact with the motors' constraints); ``free``: the impulse moves the joints too."""
FOOT_GROUNDS: tuple[str, ...] = ("joints", "server")
"""``joints``: the feet meet the field where our joints put them; ``server``: where the
server's feet are, off the joints by the lead and drift of the ball contact (foot_ground.py)."""
SERVOS: tuple[str, ...] = ("capped", "mujoco")
"""``capped``: the server's motor, per substep: the commanded velocity unless that needs more
than the torque cap, then exactly ± the cap (kick_world.py); ``mujoco``: the command goes to
MuJoCo's capped velocity actuator as it is, in one mj_step call per cycle (faster, but a
saturated servo on a light link chatters between ±cap and a shock can exceed the cap)."""


@dataclass(frozen=True)
class WorldConfig:
    """The kick world: robot body type, physics settings, the start (ball and standing pose)."""

    robot_type: int = 0
    substeps: int = 8
    """MuJoCo steps per 20 ms cycle (timestep = 0.02 / substeps). At 4 (5 ms) the standing
    robot's feet creep back 6 mm in the first 10 cycles of UT's kick and its support foot lands
    1.6 cm short; at 8 they stay as in the server (docs/fidelity.md)."""
    integrator: str = "implicitfast"
    solver_iterations: int = 50
    cone: str = "elliptic"
    impratio: float = 1.0
    """MuJoCo's frictional-to-normal impedance ratio (> 1 makes friction stiffer: less creep)."""
    actuator_kv: float = 20.0
    """Velocity-servo gain [N·m·s/rad]; the servo torque kv·(v_cmd − qd) is capped at
    ``torque_limit_nm`` (the server's ODE motor, dParamFMax = 10)."""
    torque_limit_nm: float = MAX_TORQUE_NM
    servo: str = "capped"
    torque_cap_rule: str = "substep"
    joint_armature: float = 0.01
    """Rotor inertia added to every hinge [kg·m²]. The server has none, but without it the
    servo on the model's near-massless links (hip1/hip2/ankle, 5e-6 kg·m²) chatters and the
    standing robot hops (docs/simulation.md)."""
    stop_rule: str = "server"
    robot_friction: float = 1.0
    """Sliding friction of robot parts and the field (the server has μ = ∞ with slip)."""
    robot_solref: tuple[float, float] = (0.01, 1.0)
    """MuJoCo solref (time constant [s], damping ratio) of robot–field contacts."""
    ball_friction: float = 10.0
    """Sliding friction of the ball against anything (ball geom priority wins)."""
    ball_solref: tuple[float, float] = (0.062, 0.12)
    """Ball–field bounce (MuJoCo solref): at 8 substeps damping ratio 0.12 puts the drop's
    first and second apexes within 4 % of the server's (0.391 and 0.162 m against 0.390 and
    0.156 m; the damping that matches depends on the substep)."""
    ball_contact: str = "server"
    ball_contact_motors: str = "hold"
    """``hold``: during a server ball contact the robot's motors hold its joints' velocities (ODE
    solves the contact with the motors' constraints), the ball meets the whole robot; ``free``:
    the impulse moves the joints too (the ball meets a free chain)."""
    ball_contact_lead: bool = True
    """The ball meets the robot with its joints where the server has them: ODE moves a joint by
    its end-of-step velocity for the whole 20 ms step, so a joint that speeds up is ahead of ours
    by Σ (v·dt − Δq) (server_pose.py). Off: at our joint angles (``ball_contact="server"`` only)."""
    ball_contact_drift: bool = True
    """The ball meets the robot's bodies where the server's sit off their joints: ODE's joints
    come apart by the second-order error of each step and are pulled back by ERP 0.2, a swinging
    foot 1–2 cm behind and below (server_pose.py). Off: on the joints."""
    ball_contact_field: bool = False
    """Solve a ball's field contact in the same step as its robot contacts (ODE's one LCP per
    step: a foot that presses the ball into the field meets the field's reaction at once). Off:
    the shared kicks agree one figure less with it (30 of 50) and UT t0/t1 go 13 % too far
    (docs/fidelity.md)."""
    foot_ground: str = "joints"
    """Where the feet meet the field: ``joints`` (our joint kinematics) or ``server`` (moved by
    the lead and drift, as the ball contact has them; needs ``ball_contact="server"`` with lead
    or drift). See foot_ground.py and docs/fidelity.md, "Kicking-toe clearance"."""
    ball_robot_friction: float = 0.3
    """Sliding friction of the ball against robot parts (``ball_contact="mujoco"``)."""
    ball_robot_solref: tuple[float, float] = (0.062, 0.1)
    """Ball–robot contacts (MuJoCo solref, ``ball_contact="mujoco"``)."""
    ball_rest_solref: tuple[float, float] = (0.01, 1.0)
    """Ball–field contact when the ball would reach the field slower than
    ``ball_bounce_min_speed_m_s``: critically damped, no bounce (the server's ball bounces only
    above its minimum bounce velocity 0.8 m/s; without this a resting ball chatters)."""
    ball_bounce_min_speed_m_s: float = 0.8
    ball_drag: bool = True
    """Apply the server's ball drag (linear and angular, as the ball joint's damping; ball.py)."""
    body_drag_coef: float = 0.01
    """Robot body drag: force −c·v and torque −c·ω on every body [N·s/m, N·m·s]."""
    ball_gap_m: float = 0.03
    """Nominal gap between the kicking foot's toe edge and the ball's surface [m]."""
    ball_lateral_m: float = 0.0
    """Nominal ball centre offset from the kicking foot's centre line, + to the left for the right
    foot, mirrored (+ to the right) for the left foot [m]."""
    ball_offset_range_m: float = 0.02
    """Per-trial uniform random offset of the ball, ± this in x and in y [m]."""
    settle_s: float = 0.5
    """Time the robot holds its start pose on the field before the kick source takes over."""
    field_lines: bool = False

    def __post_init__(self) -> None:
        check_robot_type(self.robot_type)
        if not (isinstance(self.substeps, int) and 1 <= self.substeps <= 100):
            raise ConfigError(f"substeps must be an integer 1..100, got {self.substeps!r}")
        if self.integrator not in INTEGRATORS:
            raise ConfigError(f"integrator {self.integrator!r}; valid: {', '.join(INTEGRATORS)}")
        if self.servo not in SERVOS:
            raise ConfigError(f"servo {self.servo!r}; valid: {', '.join(SERVOS)}")
        if self.torque_cap_rule not in TORQUE_CAP_RULES:
            raise ConfigError(f"torque_cap_rule {self.torque_cap_rule!r}; valid: {', '.join(TORQUE_CAP_RULES)}")
        if self.ball_contact_motors not in BALL_CONTACT_MOTORS:
            raise ConfigError(
                f"ball_contact_motors {self.ball_contact_motors!r}; valid: {', '.join(BALL_CONTACT_MOTORS)}"
            )
        if self.ball_contact not in BALL_CONTACTS:
            raise ConfigError(f"ball_contact {self.ball_contact!r}; valid: {', '.join(BALL_CONTACTS)}")
        if self.foot_ground not in FOOT_GROUNDS:
            raise ConfigError(f"foot_ground {self.foot_ground!r}; valid: {', '.join(FOOT_GROUNDS)}")
        if self.foot_ground == "server" and not (
            self.ball_contact == "server" and (self.ball_contact_lead or self.ball_contact_drift)
        ):
            raise ConfigError('foot_ground "server" needs ball_contact "server" with its lead or drift on')
        if self.cone not in CONES:
            raise ConfigError(f"cone {self.cone!r}; valid: {', '.join(CONES)}")
        if self.stop_rule not in STOP_RULES:
            raise ConfigError(f"stop rule {self.stop_rule!r}; valid: {', '.join(STOP_RULES)}")
        positive = {
            "solver_iterations": self.solver_iterations,
            "impratio": self.impratio,
            "actuator_kv": self.actuator_kv,
            "torque_limit_nm": self.torque_limit_nm,
            "robot_friction": self.robot_friction,
            "ball_friction": self.ball_friction,
            "ball_robot_friction": self.ball_robot_friction,
        }
        for name, value in positive.items():
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"{name} must be a positive number, got {value!r}")
        non_negative = {
            "joint_armature": self.joint_armature,
            "body_drag_coef": self.body_drag_coef,
            "ball_offset_range_m": self.ball_offset_range_m,
            "ball_bounce_min_speed_m_s": self.ball_bounce_min_speed_m_s,
            "settle_s": self.settle_s,
        }
        for name, value in non_negative.items():
            if not (math.isfinite(value) and value >= 0):
                raise ConfigError(f"{name} must be a number >= 0, got {value!r}")
        refs = (
            ("robot_solref", self.robot_solref),
            ("ball_solref", self.ball_solref),
            ("ball_robot_solref", self.ball_robot_solref),
            ("ball_rest_solref", self.ball_rest_solref),
        )
        for name, ref in refs:
            if len(ref) != 2 or not all(math.isfinite(x) and x > 0 for x in ref):
                raise ConfigError(f"{name} must be (time constant > 0, damping ratio > 0), got {ref!r}")
            if ref[0] < 2 * self.timestep_s:
                raise ConfigError(
                    f"{name} time constant {ref[0]} s is below 2 timesteps ({2 * self.timestep_s} s); "
                    "MuJoCo would silently stiffen it; use more substeps or a longer time constant"
                )

    @property
    def timestep_s(self) -> float:
        return CYCLE_S / self.substeps
