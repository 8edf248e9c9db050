"""The robot of one body type in our frame (x forward, y left, z up): bodies, joints, derived figures.

`robot_spec(robot_type)` turns the SimSpark-frame rows of `nao_tables` into this, once: the
left side is the right side mirrored in X_ss, and every vector goes through `ss_to_ours`
(x = Y_ss, y = -X_ss, z = Z_ss). Every body is a uniform solid with its CoM at its centre;
its inertia is derived from mass and geometry (ODE's setBoxTotal / setSphereTotal /
setCapsuleTotal formulas).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

from ..errors import ConfigError
from ..joints import joint_info, joint_names
from .nao_tables import SHAPES, BodyRow, JointRow, Vec3, nao_table

SIDES: tuple[str, ...] = ("l", "r")  # left first, as in the canonical joint order


def ss_to_ours(v_ss: Vec3) -> Vec3:
    """A vector from the SimSpark frame (X right, Y forward, Z up) to ours (x fwd, y left, z up)."""
    x, y, z = v_ss
    return (float(y), float(-x) + 0.0, float(z))


def _mirror_ss(v_ss: Vec3) -> Vec3:
    return (-v_ss[0], v_ss[1], v_ss[2])


@dataclass(frozen=True)
class BodySpec:
    """One rigid body; positions and sizes in our frame [m], mass [kg], inertia [kg m^2].

    ``size`` is (full x, full y, full z) for a box, (radius,) for a sphere, (radius, cylinder
    length) along z for a capsule. The body frame sits at the body centre, axis-aligned with
    the torso at the zero pose; the CoM is the body centre.
    """

    name: str
    parent: str | None
    pos_in_parent_m: Vec3
    pos_in_torso_m: Vec3
    shape: str
    size_m: tuple[float, ...]
    mass_kg: float
    inertia_diag_kg_m2: Vec3
    collider: bool

    def __post_init__(self) -> None:
        if self.shape not in SHAPES:
            raise ConfigError(f"body {self.name}: shape {self.shape!r}; valid: {', '.join(SHAPES)}")
        n = {"box": 3, "sphere": 1, "capsule": 2}[self.shape]
        if len(self.size_m) != n or min(self.size_m) <= 0:
            raise ConfigError(f"body {self.name}: a {self.shape} needs {n} positive sizes, got {self.size_m}")
        if not self.mass_kg > 0:
            raise ConfigError(f"body {self.name}: mass must be > 0, got {self.mass_kg}")

    @property
    def half_height_m(self) -> float:
        """Half of the body's extent along z (for the lowest point of a collider)."""
        if self.shape == "box":
            return self.size_m[2] / 2
        if self.shape == "sphere":
            return self.size_m[0]
        return self.size_m[0] + self.size_m[1] / 2


@dataclass(frozen=True)
class JointSpec:
    """One hinge (child relative to parent); axis and anchor in our frame, range [rad]."""

    name: str
    parent: str
    child: str
    axis: Vec3
    anchor_in_child_m: Vec3
    anchor_in_torso_m: Vec3
    min_rad: float
    max_rad: float
    max_speed_rad_s: float

    def __post_init__(self) -> None:
        if abs(math.hypot(*self.axis) - 1.0) > 1e-12:
            raise ConfigError(f"joint {self.name}: axis {self.axis} is not a unit vector")
        if not self.min_rad < self.max_rad:
            raise ConfigError(f"joint {self.name}: range {self.min_rad}..{self.max_rad} is empty")


@dataclass(frozen=True)
class RobotSpec:
    """The whole robot of one body type, parents listed before children."""

    robot_type: int
    bodies: tuple[BodySpec, ...]
    joints: tuple[JointSpec, ...]
    torso_height_m: float
    """Torso centre above the lowest collider point (the soles) at the zero pose."""

    @property
    def total_mass_kg(self) -> float:
        return float(sum(b.mass_kg for b in self.bodies))

    def body(self, name: str) -> BodySpec:
        for b in self.bodies:
            if b.name == name:
                return b
        raise ConfigError(f"no body {name!r}; valid: {' '.join(b.name for b in self.bodies)}")

    def joint(self, name: str) -> JointSpec:
        for j in self.joints:
            if j.name == name:
                return j
        raise ConfigError(f"no joint {name!r}; valid: {' '.join(j.name for j in self.joints)}")

    @property
    def body_names(self) -> tuple[str, ...]:
        return tuple(b.name for b in self.bodies)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)


def uniform_inertia(shape: str, size_m: tuple[float, ...], mass_kg: float) -> Vec3:
    """Principal inertia about the CoM of a uniform solid, our frame (capsule along z)."""
    m = mass_kg
    if shape == "box":
        a, b, c = size_m
        return (m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)
    if shape == "sphere":
        i = 0.4 * m * size_m[0] ** 2
        return (i, i, i)
    if shape == "capsule":  # ODE dMassSetCapsuleTotal: a cylinder plus two hemispheres
        r, length = size_m
        v_cyl = math.pi * r * r * length
        v_sph = 4.0 / 3.0 * math.pi * r**3
        m_cyl = m * v_cyl / (v_cyl + v_sph)
        m_sph = m - m_cyl
        i_axial = m_cyl * 0.5 * r * r + m_sph * 0.4 * r * r
        i_trans = m_cyl * (0.25 * r * r + length * length / 12) + m_sph * (
            0.4 * r * r + 0.375 * r * length + 0.25 * length * length
        )
        return (i_trans, i_trans, i_axial)
    raise ConfigError(f"shape {shape!r}; valid: {', '.join(SHAPES)}")


def _size_ours(row: BodyRow) -> tuple[float, ...]:
    if row.shape == "box":
        sx, sy, sz = row.size_ss
        return (sy, sx, sz)
    return tuple(row.size_ss)  # sphere radius; capsule (radius, length) along Z = z


def _expand(rows_b: tuple[BodyRow, ...], rows_j: tuple[JointRow, ...]):
    """Sided rows -> (name, parent, pos_ss, row) and (name, parent, child, axis_ss, anchor_ss)."""
    bodies = []
    for row in rows_b:
        for side in SIDES if row.sided else ("",):
            name = side + row.base
            parent = (
                None
                if row.parent is None
                else (side + row.parent if any(r.base == row.parent and r.sided for r in rows_b) else row.parent)
            )
            pos = _mirror_ss(row.pos_ss) if side == "l" else row.pos_ss
            bodies.append((name, parent, pos, row))
    sided = {r.base for r in rows_b if r.sided}
    joints = []
    for jrow in rows_j:
        for side in SIDES if jrow.sided else ("",):
            name = (side + jrow.base) if jrow.sided else jrow.base
            parent = side + jrow.parent if jrow.parent in sided else jrow.parent
            child = side + jrow.child if jrow.child in sided else jrow.child
            if side == "l":
                axis = jrow.axis_left_ss if jrow.axis_left_ss is not None else jrow.axis_ss
                anchor = _mirror_ss(jrow.anchor_ss)
            else:
                axis, anchor = jrow.axis_ss, jrow.anchor_ss
            joints.append((name, parent, child, axis, anchor))
    return bodies, joints


def _unit(v: Vec3) -> Vec3:
    n = math.hypot(*v)
    return (v[0] / n + 0.0, v[1] / n + 0.0, v[2] / n + 0.0)


def _body_order(bodies: list[BodySpec]) -> list[BodySpec]:
    """Depth-first from the torso, children in table order (the order MuJoCo and the MJCF use)."""
    children: dict[str | None, list[BodySpec]] = {}
    for b in bodies:
        children.setdefault(b.parent, []).append(b)
    out: list[BodySpec] = []

    def visit(b: BodySpec) -> None:
        out.append(b)
        for c in children.get(b.name, []):
            visit(c)

    for root in children[None]:
        visit(root)
    return out


@cache
def robot_spec(robot_type: int) -> RobotSpec:
    """The robot of body type 0-4 in our frame (immutable; cached)."""
    table = nao_table(robot_type)
    raw_b, raw_j = _expand(table.bodies, table.joints)
    pos_torso: dict[str, Vec3] = {}
    bodies = []
    for name, parent, pos_ss, row in raw_b:
        p = ss_to_ours(pos_ss)
        base = (0.0, 0.0, 0.0) if parent is None else pos_torso[parent]
        pos_torso[name] = (base[0] + p[0], base[1] + p[1], base[2] + p[2])
        size = _size_ours(row)
        bodies.append(
            BodySpec(
                name,
                parent,
                p,
                pos_torso[name],
                row.shape,
                size,
                row.mass_kg,
                uniform_inertia(row.shape, size, row.mass_kg),
                row.collider,
            )
        )
    expected = joint_names(table.robot_type)
    names = [j[0] for j in raw_j]
    if sorted(names) != sorted(expected):
        raise ConfigError(f"type {robot_type}: table joints {names} != canonical {list(expected)}")
    joints = []
    for name in expected:  # canonical order
        _, parent, child, axis_ss, anchor_ss = raw_j[names.index(name)]
        anchor = ss_to_ours(anchor_ss)
        c = pos_torso[child]
        info = joint_info(table.robot_type, name)
        joints.append(
            JointSpec(
                name,
                parent,
                child,
                _unit(ss_to_ours(axis_ss)),
                anchor,
                (c[0] + anchor[0], c[1] + anchor[1], c[2] + anchor[2]),
                info.min_rad,
                info.max_rad,
                info.max_speed_rad_s,
            )
        )
    ordered = _body_order(bodies)
    lowest = min(b.pos_in_torso_m[2] - b.half_height_m for b in ordered if b.collider)
    return RobotSpec(table.robot_type, tuple(ordered), tuple(joints), -lowest)
