"""The simulated Nao (types 0-4) as a RobotModelAdapter, from `motion.robot`'s Pinocchio model.

Sole frame: on the foot body, at the middle of the whole sole (heel of the foot box to the tip
of the toe box on type 4, which is where type 0's sole centre is), on its bottom face. Contact
points: the four bottom corners of each foot box, and of each toe box on type 4. Leg length:
hip centre (the llj1 / rlj1 anchor) to sole centre at the zero pose (0.27 m on types 0/2/4).
"""

from __future__ import annotations

from functools import cache

from ..joints import check_robot_type, joint_names, limits_rad, max_speed_rad_s
from ..robot import pinocchio_model, robot_spec
from .model import SIDES, FramePoint, RobotModelAdapter

_SIDE_LETTER = {"left": "l", "right": "r"}


def _bottom_corners(body) -> tuple[tuple[float, float, float], ...]:
    sx, sy, sz = body.size_m
    return tuple((x * sx / 2, y * sy / 2, -sz / 2) for x in (-1, 1) for y in (-1, 1))


@cache
def _nao_adapter_cached(robot_type: int) -> RobotModelAdapter:
    spec = robot_spec(robot_type)
    sole, contacts, hips = {}, {}, {}
    for side in SIDES:
        s = _SIDE_LETTER[side]
        foot = spec.body(f"{s}foot")
        fx, fy, fz = foot.pos_in_torso_m
        heel = fx - foot.size_m[0] / 2
        tip = fx + foot.size_m[0] / 2
        points = [FramePoint(foot.name, c) for c in _bottom_corners(foot)]
        if robot_type == 4:
            toe = spec.body(f"{s}toe")
            tip = toe.pos_in_torso_m[0] + toe.size_m[0] / 2
            points += [FramePoint(toe.name, c) for c in _bottom_corners(toe)]
        sole[side] = FramePoint(foot.name, ((heel + tip) / 2 - fx, 0.0, -foot.size_m[2] / 2))
        contacts[side] = tuple(points)
        hips[side] = f"{s}lj1"
    lo, hi = limits_rad(robot_type)
    return RobotModelAdapter.create(
        pinocchio_model(robot_type),
        name=f"nao{robot_type}",
        joint_names=joint_names(robot_type),
        sole=sole,
        torso_frame="torso",
        contact_points=contacts,
        hip_frame=hips,
        robot_type=robot_type,
        lower_rad=lo,
        upper_rad=hi,
        max_speed_rad_s=max_speed_rad_s(robot_type),
    )


def nao_adapter(robot_type: int) -> RobotModelAdapter:
    """The adapter of Nao body type 0-4 (cached; the adapter is immutable)."""
    return _nao_adapter_cached(check_robot_type(robot_type))
