"""The numbers of the simulated Nao, as the server's RSG files give them (SimSpark frame).

One table per body type: the type-0 rows below plus the heterogeneous-type parameter table,
combined by `nao_table(robot_type)`. All positions, sizes and axes here are in the **SimSpark
robot frame (X right, Y forward, Z up)** and are written for the **right** side (RSG
LRFactor = +1); `spec.py` mirrors the left side and converts everything once to our frame.
Source: reference/nao-model-facts.md §1.1, §1.2, §2.1, §2.3 (RSG of rcssserver3d 0.7.3).

Joint ranges are not repeated here: they come from `k2p.motion.joints`, the one table of
ranges and speed limits.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..joints import check_robot_type

Vec3 = tuple[float, float, float]

SHAPES: tuple[str, ...] = ("box", "sphere", "capsule")


@dataclass(frozen=True)
class BodyRow:
    """One body, SimSpark frame, right side.

    ``base`` is the SimSpark name without the side letter; ``sided`` bodies exist as l<base> and
    r<base>. ``pos_ss`` is the body centre relative to the parent's centre. ``size_ss`` holds the
    box full sizes (X, Y, Z), the sphere radius (r,) or the capsule (radius, cylinder length)
    along Z. ``collider`` is whether the server gives the body a collider.
    """

    base: str
    parent: str | None
    sided: bool
    pos_ss: Vec3
    shape: str
    size_ss: tuple[float, ...]
    mass_kg: float
    collider: bool


@dataclass(frozen=True)
class JointRow:
    """One hinge, SimSpark frame, right side (RSG ``attach <child> <parent>``).

    ``base`` is the perceptor id without the side letter (aj1, lj3; hj1 for the unsided head).
    ``anchor_ss`` is relative to the child's centre, as RSG writes it. ``axis_left_ss`` is set
    only when the left axis is not the right axis (hip yaw-pitch); otherwise the same axis
    vector is used on both sides, as in RSG.
    """

    base: str
    parent: str
    child: str
    sided: bool
    axis_ss: Vec3
    anchor_ss: Vec3
    axis_left_ss: Vec3 | None = None


@dataclass(frozen=True)
class HeteroParams:
    """The per-type values of the server's naorobottypes.rb (nao-model-facts.md §2.1)."""

    hip1_rel_torso_x: float
    hip1_rel_torso_z: float
    thigh_rel_hip2_z: float
    ankle_rel_shank_z: float
    elbow_rel_upperarm_y: float
    lj5_max_abs_speed_rad_s: float
    lj6_max_abs_speed_rad_s: float
    use_toe: bool
    toe_length: float | None


@dataclass(frozen=True)
class NaoTable:
    """All rows of one body type, SimSpark frame, right side, hetero values filled in."""

    robot_type: int
    bodies: tuple[BodyRow, ...]
    joints: tuple[JointRow, ...]
    hetero: HeteroParams


_S = 0.7071  # RSG writes the hip yaw-pitch axis with this rounded 1/sqrt(2); we normalise it.

# Type 0 (standard Nao). Parents are named by base; a sided body's parent is on its own side.
TYPE0_BODIES: tuple[BodyRow, ...] = (
    BodyRow("torso", None, False, (0.0, 0.0, 0.0), "box", (0.10, 0.10, 0.18), 1.2171, True),
    BodyRow("neck", "torso", False, (0.0, 0.0, 0.09), "capsule", (0.015, 0.08), 0.050, True),
    BodyRow("head", "neck", False, (0.0, 0.0, 0.065), "sphere", (0.065,), 0.350, True),
    BodyRow("shoulder", "torso", True, (0.098, 0.0, 0.075), "sphere", (0.01,), 0.070, False),
    BodyRow("upperarm", "shoulder", True, (0.01, 0.02, 0.0), "box", (0.07, 0.08, 0.06), 0.150, True),
    BodyRow("elbow", "upperarm", True, (-0.01, 0.07, 0.009), "sphere", (0.01,), 0.035, False),
    BodyRow("lowerarm", "elbow", True, (0.0, 0.05, 0.0), "box", (0.05, 0.11, 0.05), 0.200, True),
    BodyRow("hip1", "torso", True, (0.055, -0.01, -0.115), "sphere", (0.01,), 0.090, False),
    BodyRow("hip2", "hip1", True, (0.0, 0.0, 0.0), "sphere", (0.01,), 0.125, False),
    BodyRow("thigh", "hip2", True, (0.0, 0.01, -0.04), "box", (0.07, 0.07, 0.14), 0.275, True),
    BodyRow("shank", "thigh", True, (0.0, 0.005, -0.125), "box", (0.08, 0.07, 0.11), 0.225, True),
    BodyRow("ankle", "shank", True, (0.0, -0.01, -0.055), "sphere", (0.01,), 0.125, False),
    BodyRow("foot", "ankle", True, (0.0, 0.03, -0.04), "box", (0.08, 0.16, 0.02), 0.200, True),
)

TYPE0_JOINTS: tuple[JointRow, ...] = (
    JointRow("hj1", "torso", "neck", False, (0.0, 0.0, 1.0), (0.0, 0.0, 0.0)),
    JointRow("hj2", "neck", "head", False, (1.0, 0.0, 0.0), (0.0, 0.0, -0.005)),
    JointRow("aj1", "torso", "shoulder", True, (1.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
    JointRow("aj2", "shoulder", "upperarm", True, (0.0, 0.0, 1.0), (-0.01, -0.02, 0.0)),
    JointRow("aj3", "upperarm", "elbow", True, (0.0, 1.0, 0.0), (0.0, 0.0, 0.0)),
    JointRow("aj4", "elbow", "lowerarm", True, (0.0, 0.0, 1.0), (0.0, -0.05, 0.0)),
    JointRow("lj1", "torso", "hip1", True, (-_S, 0.0, _S), (0.0, 0.0, 0.0), (-_S, 0.0, -_S)),
    JointRow("lj2", "hip1", "hip2", True, (0.0, 1.0, 0.0), (0.0, 0.0, 0.0)),
    JointRow("lj3", "hip2", "thigh", True, (1.0, 0.0, 0.0), (0.0, -0.01, 0.04)),
    JointRow("lj4", "thigh", "shank", True, (1.0, 0.0, 0.0), (0.0, -0.01, 0.045)),
    JointRow("lj5", "shank", "ankle", True, (1.0, 0.0, 0.0), (0.0, 0.0, 0.0)),
    # RSG §7.5: the ankle-roll anchor is 0.035 above the foot centre, the ankle centre 0.04: the
    # roll axis runs 5 mm below the pitch axis. Kept as the server has it.
    JointRow("lj6", "ankle", "foot", True, (0.0, 1.0, 0.0), (0.0, -0.03, 0.035)),
)

HETERO: dict[int, HeteroParams] = {
    0: HeteroParams(0.055, -0.115, -0.04, -0.055, 0.07, 6.1395, 6.1395, False, None),
    1: HeteroParams(0.055, -0.115, -0.05832, -0.07332, 0.10664, 6.1395, 6.1395, False, None),
    2: HeteroParams(0.055, -0.115, -0.04, -0.055, 0.07, 8.80667, 3.47234, False, None),
    3: HeteroParams(0.072954143, -0.115, -0.067868424, -0.082868424, 0.125736848, 6.1395, 6.1395, False, None),
    4: HeteroParams(0.055, -0.115, -0.04, -0.055, 0.07, 6.1395, 6.1395, True, 0.035517656),
}

# Type-4 toe (RSG naolegtoe.rsg, nao-model-facts.md §2.3).
TOTAL_FOOT_LENGTH = 0.16
FOOT_HEEL_REL_ANKLE_Y = -0.05
TOE_HEIGHT = 0.01


def _with_hetero(row: BodyRow | JointRow, p: HeteroParams) -> BodyRow | JointRow:
    if isinstance(row, BodyRow):
        if row.base == "hip1":
            return replace(row, pos_ss=(p.hip1_rel_torso_x, -0.01, p.hip1_rel_torso_z))
        if row.base == "thigh":
            return replace(row, pos_ss=(0.0, 0.01, p.thigh_rel_hip2_z))
        if row.base == "ankle":
            return replace(row, pos_ss=(0.0, -0.01, p.ankle_rel_shank_z))
        if row.base == "elbow":
            return replace(row, pos_ss=(-0.01, p.elbow_rel_upperarm_y, 0.009))
        return row
    if row.base == "lj3":  # the hip-pitch anchor is -(ThighRelHip2), i.e. the hip2 centre
        return replace(row, anchor_ss=(0.0, -0.01, -p.thigh_rel_hip2_z))
    return row


def _toe_rows(p: HeteroParams, foot: BodyRow) -> tuple[BodyRow, BodyRow, JointRow]:
    toe_len = float(p.toe_length)  # type: ignore[arg-type]
    ratio = toe_len / TOTAL_FOOT_LENGTH * 0.5
    foot_len = TOTAL_FOOT_LENGTH - toe_len
    new_foot = replace(
        foot,
        pos_ss=(0.0, foot_len / 2 + FOOT_HEEL_REL_ANKLE_Y, -0.04),
        size_ss=(0.08, foot_len, 0.02),
        mass_kg=(1.0 - ratio) * foot.mass_kg,
    )
    toe = BodyRow(
        "toe",
        "foot",
        True,
        (0.0, foot_len / 2 + toe_len / 2, -0.005),
        "box",
        (0.08, toe_len, TOE_HEIGHT),
        ratio * foot.mass_kg,
        True,
    )
    lj7 = JointRow("lj7", "foot", "toe", True, (1.0, 0.0, 0.0), (0.0, -toe_len / 2, -0.005))
    return new_foot, toe, lj7


def nao_table(robot_type: int) -> NaoTable:
    """The rows of one body type 0-4 (SimSpark frame, right side)."""
    robot_type = check_robot_type(robot_type)
    p = HETERO[robot_type]
    bodies = [_with_hetero(b, p) for b in TYPE0_BODIES]
    joints = [_with_hetero(j, p) for j in TYPE0_JOINTS]
    if p.use_toe:
        i = next(k for k, b in enumerate(bodies) if b.base == "foot")
        foot, toe, lj7 = _toe_rows(p, bodies[i])  # type: ignore[arg-type]
        bodies[i] = foot
        bodies.append(toe)
        joints.append(lj7)
    return NaoTable(robot_type, tuple(bodies), tuple(joints), p)  # type: ignore[arg-type]
