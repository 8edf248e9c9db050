"""MJCF of the simulated Nao, generated from `robot_spec` (no meshes, no hand-edited copies).

`robot_mjcf(robot_type)` returns a complete standalone MJCF string with the robot only: no
floor, no actuators, no ball (the world adds those with mujoco.MjSpec). Naming, for the world
and the tests to find things:

* bodies: SimSpark names (torso, neck, head, lshoulder ... rfoot, ltoe/rtoe on type 4);
* joints: the free joint ``root`` on the torso, hinges named with the canonical ids;
* geoms: the server's colliders are ``<body>_geom`` (class ``nao_collision``); bodies without a
  collider carry a small non-colliding sphere ``<body>_visual`` (class ``nao_visual``).

Collision bits: robot colliders have contype 1, conaffinity 0, so they touch anything whose
conaffinity has bit 0 (MuJoCo's default floor and ball) but never each other, as in the
server (physics self-collision off, nao_hetero.rsg ``disableInnerCollision``).

Inertia is written explicitly (``<inertial>`` per body, uniform solid), so MuJoCo and
Pinocchio read the same numbers and no geom density is involved.
"""

from __future__ import annotations

from functools import cache
from xml.sax.saxutils import quoteattr

from .spec import BodySpec, JointSpec, RobotSpec, robot_spec

COLLISION_CLASS = "nao_collision"
VISUAL_CLASS = "nao_visual"
ROOT_JOINT = "root"


def _f(x: float) -> str:
    return repr(float(x) + 0.0)


def _v(v) -> str:
    return " ".join(_f(x) for x in v)


def collision_geom_name(body: str) -> str:
    return f"{body}_geom"


def _geom(b: BodySpec) -> str:
    if b.collider:
        name, cls = collision_geom_name(b.name), COLLISION_CLASS
    else:
        name, cls = f"{b.name}_visual", VISUAL_CLASS
    if b.shape == "box":
        shape = f'type="box" size="{_v(s / 2 for s in b.size_m)}"'
    elif b.shape == "sphere":
        shape = f'type="sphere" size="{_f(b.size_m[0])}"'
    else:
        shape = f'type="capsule" size="{_f(b.size_m[0])} {_f(b.size_m[1] / 2)}"'
    return f'<geom name="{name}" class="{cls}" {shape}/>'


def _joint(j: JointSpec) -> str:
    return (
        f'<joint name="{j.name}" type="hinge" pos="{_v(j.anchor_in_child_m)}" axis="{_v(j.axis)}" '
        f'limited="true" range="{_f(j.min_rad)} {_f(j.max_rad)}"/>'
    )


def _body(spec: RobotSpec, b: BodySpec, depth: int, out: list[str]) -> None:
    pad = "  " * depth
    if b.parent is None:
        pos = (0.0, 0.0, spec.torso_height_m)
    else:
        pos = b.pos_in_parent_m
    out.append(f'{pad}<body name="{b.name}" pos="{_v(pos)}">')
    if b.parent is None:
        out.append(f'{pad}  <freejoint name="{ROOT_JOINT}"/>')
    for j in spec.joints:
        if j.child == b.name:
            out.append(f"{pad}  {_joint(j)}")
    out.append(f'{pad}  <inertial pos="0 0 0" mass="{_f(b.mass_kg)}" diaginertia="{_v(b.inertia_diag_kg_m2)}"/>')
    out.append(f"{pad}  {_geom(b)}")
    for c in spec.bodies:
        if c.parent == b.name:
            _body(spec, c, depth + 1, out)
    out.append(f"{pad}</body>")


@cache
def robot_mjcf(robot_type: int) -> str:
    """Standalone MJCF (robot only) of body type 0-4; the soles touch z = 0 at the zero pose."""
    spec = robot_spec(robot_type)
    out = [
        f"<mujoco model={quoteattr(f'nao_type{spec.robot_type}')}>",
        '  <compiler angle="radian" autolimits="true"/>',
        "  <default>",
        f'    <default class="{COLLISION_CLASS}">',
        '      <geom contype="1" conaffinity="0" group="0" rgba="0.8 0.8 0.85 1"/>',
        "    </default>",
        f'    <default class="{VISUAL_CLASS}">',
        '      <geom contype="0" conaffinity="0" group="1" rgba="0.3 0.3 0.35 1"/>',
        "    </default>",
        "  </default>",
        "  <worldbody>",
    ]
    torso = spec.bodies[0]
    _body(spec, torso, 2, out)
    out += ["  </worldbody>", "</mujoco>", ""]
    return "\n".join(out)
