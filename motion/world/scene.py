"""The kick world's MuJoCo model: the field plane, the ball and the robot with velocity servos.

The robot MJCF comes from ``k2p.motion.robot.robot_mjcf`` (robot only); this module adds the
rest with ``mujoco.MjSpec``. The robot is added first, so MuJoCo's qpos is: torso free joint
(position, wxyz quaternion), the hinges in canonical order, then the ball's free joint (what
Rollout.qpos and the viewer expect).
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..joints import joint_names
from ..robot.mjcf import robot_mjcf
from .ball import ANGULAR_DRAG_N_M_S, BALL_MASS_KG, BALL_RADIUS_M, LINEAR_DRAG_N_S_M
from .config import WorldConfig
from .foot_ground import add_ground_twins
from .server_pose import userdata_size

FIELD_LENGTH_M: float = 30.0
FIELD_WIDTH_M: float = 20.0
BALL_BODY = "ball"
BALL_GEOM = "ball_geom"
FLOOR_GEOM = "field"
BALL_FLOOR_PAIR = f"ball_{FLOOR_GEOM}"
TORSO_BODY = "torso"
ROOT_JOINT = "root"

_INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}


def build_spec(config: WorldConfig) -> mujoco.MjSpec:
    """The scene as an editable MjSpec (the viewer or a test may add to it before compiling)."""
    spec = mujoco.MjSpec.from_string(robot_mjcf(config.robot_type))
    spec.modelname = f"k2p_kick_world_type{config.robot_type}"
    opt = spec.option
    opt.timestep = config.timestep_s
    opt.integrator = _INTEGRATORS[config.integrator]
    opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    opt.iterations = config.solver_iterations
    opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC if config.cone == "elliptic" else mujoco.mjtCone.mjCONE_PYRAMIDAL
    opt.impratio = config.impratio
    opt.gravity = [0.0, 0.0, -9.81]

    friction = [config.robot_friction, 0.005, 0.0001]
    for geom in spec.geoms:
        if geom.contype or geom.conaffinity:
            geom.friction = friction
            geom.solref = list(config.robot_solref)
            geom.condim = 3
    for name in joint_names(config.robot_type):
        joint = spec.joint(name)
        joint.armature = config.joint_armature
        act = spec.add_actuator()
        act.name = name
        act.target = name
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.set_to_velocity(kv=config.actuator_kv)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-config.torque_limit_nm, config.torque_limit_nm]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE

    if config.foot_ground == "server":
        add_ground_twins(spec)  # after the robot colliders' surface settings: the twins copy them

    world = spec.worldbody
    floor = world.add_geom()  # added before the ball's pairs look for it
    floor.name = FLOOR_GEOM
    floor.type = mujoco.mjtGeom.mjGEOM_PLANE
    floor.size = [FIELD_LENGTH_M / 2 + 2, FIELD_WIDTH_M / 2 + 2, 0.1]
    floor.friction = friction
    floor.solref = list(config.robot_solref)
    floor.condim = 3
    floor.rgba = [0.2, 0.55, 0.2, 1.0]
    if config.field_lines:
        _add_field_lines(world)

    ball = world.add_body()
    ball.name = BALL_BODY
    ball.pos = [0.2, 0.0, BALL_RADIUS_M]
    ball.mass = BALL_MASS_KG
    ball.inertia = [0.4 * BALL_MASS_KG * BALL_RADIUS_M**2] * 3
    ball.ipos = [0.0, 0.0, 0.0]
    ball.iquat = [1.0, 0.0, 0.0, 0.0]
    ball.explicitinertial = True
    joint = ball.add_freejoint()
    joint.name = BALL_BODY
    geom = ball.add_geom()
    geom.name = BALL_GEOM
    geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
    geom.size = [BALL_RADIUS_M, 0, 0]
    geom.contype = geom.conaffinity = 0  # the ball collides through the explicit pairs below
    geom.rgba = [1.0, 1.0, 1.0, 1.0]
    robot_colliders = [g.name for g in spec.geoms if g.name.endswith("_geom") and g.name != BALL_GEOM]
    # With the server's ball contact (ball_contact.py) the ball meets the robot once per cycle
    # outside MuJoCo; MuJoCo then keeps only its contact with the field.
    pair_colliders = robot_colliders if config.ball_contact == "mujoco" else []
    for other in [FLOOR_GEOM, *pair_colliders]:
        pair = spec.add_pair()
        pair.name = f"ball_{other}"
        pair.geomname1 = BALL_GEOM
        pair.geomname2 = other
        pair.condim = 3
        mu = config.ball_friction if other == FLOOR_GEOM else config.ball_robot_friction
        pair.friction = [mu, mu, 0.005, 0.0001, 0.0001]
        pair.solref = list(config.ball_solref if other == FLOOR_GEOM else config.ball_robot_solref)
    # Where the server's bodies are (server_pose.py) is kept beside the state, in userdata.
    spec.nuserdata = userdata_size(sum(1 for j in spec.joints if j.type == mujoco.mjtJoint.mjJNT_HINGE))
    return spec


def _add_field_lines(world: mujoco.MjsBody) -> None:
    """White lines (visual only): touch lines, goal lines, halfway line, centre circle."""
    half_l, half_w, w = FIELD_LENGTH_M / 2, FIELD_WIDTH_M / 2, 0.025
    boxes: list[tuple[tuple[float, float], tuple[float, ...]]] = [
        ((0.0, half_w), (half_l, w)),
        ((0.0, -half_w), (half_l, w)),
        ((half_l, 0.0), (w, half_w)),
        ((-half_l, 0.0), (w, half_w)),
        ((0.0, 0.0), (w, half_w)),
    ]
    for i in range(24):  # centre circle, radius 2 m, as 24 segments
        a = 2 * np.pi * (i + 0.5) / 24
        boxes.append(((2.0 * np.cos(a), 2.0 * np.sin(a)), (w, 2.0 * np.pi * 2.0 / 48, a)))
    for i, (pos, size) in enumerate(boxes):
        g = world.add_geom()
        g.name = f"field_line_{i}"
        g.type = mujoco.mjtGeom.mjGEOM_BOX
        g.contype = g.conaffinity = 0
        g.group = 2
        g.pos = [pos[0], pos[1], 0.0005]
        g.size = [size[0], size[1], 0.0005]
        if len(size) == 3:
            g.quat = [np.cos(size[2] / 2), 0.0, 0.0, np.sin(size[2] / 2)]
        g.rgba = [1.0, 1.0, 1.0, 1.0]


def build_model(config: WorldConfig, spec: mujoco.MjSpec | None = None) -> mujoco.MjModel:
    """Compile the kick world for ``config`` (``spec``: an edited ``build_spec(config)``).

    The ball's drag is its free joint's damping: −0.01·v on the three translational and
    −5e-5·ω on the three rotational degrees of freedom (ball.rsg), integrated implicitly."""
    model = (spec if spec is not None else build_spec(config)).compile()
    if config.ball_drag:
        adr = int(model.joint(BALL_BODY).dofadr[0])
        model.dof_damping[adr : adr + 3] = LINEAR_DRAG_N_S_M
        model.dof_damping[adr + 3 : adr + 6] = ANGULAR_DRAG_N_M_S
    return model
