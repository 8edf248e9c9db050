"""Joint angles and root pose of a robot from its part transforms (reference/simspark-logs.md §6).

At the zero pose every part frame of the server's Nao has the torso's orientation, and each
hinge turns a child part against its parent about a fixed axis. So a joint angle is the
rotation of ``R_parent⁻¹ R_child`` about that axis: its twist, ``2 atan2(v·a, w)`` for the
quaternion (w, v) of the relative rotation. No numerical IK is needed. What the hinge cannot
explain (the swing) is returned as ``residual_rad``: zero up to the log's 6 digits for the
server's own model, larger for another robot model or a stale transform.

Frames: the server's part frames have X right, Y forward (SimSpark robot frame); ours have
x forward, y left (`ss_to_ours`). ``R_ours = R_ss A^T`` with ``A`` the SimSpark -> ours map;
the world frame is the field's (x towards the right goal, z up) in both.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.spatial.transform import Rotation

from ..joints import joint_names
from ..robot.spec import robot_spec
from .bodies import ss_part_order

SS_TO_OURS = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
"""A: v_ours = A v_ss (x = Y_ss, y = -X_ss, z = Z_ss)."""


@dataclass(frozen=True)
class JointMap:
    """Per canonical joint: index of its parent and child part, axis and anchors (our frame)."""

    robot_type: int
    names: tuple[str, ...]
    parent: np.ndarray
    child: np.ndarray
    axis: np.ndarray
    anchor_in_parent_m: np.ndarray
    anchor_in_child_m: np.ndarray
    torso: int
    feet: tuple[int, ...]
    """Parts that can kick: left foot (and toe), right foot (and toe)."""
    foot_side: tuple[str, ...]


@lru_cache(maxsize=None)
def joint_map(robot_type: int) -> JointMap:
    spec = robot_spec(robot_type)
    order = ss_part_order(robot_type)
    index = {b: i for i, b in enumerate(order)}
    names = joint_names(robot_type)
    parent, child, axis, a_p, a_c = [], [], [], [], []
    for name in names:
        j = spec.joint(name)
        parent.append(index[j.parent])
        child.append(index[j.child])
        axis.append(j.axis)
        c = spec.body(j.child)
        a_c.append(j.anchor_in_child_m)
        a_p.append(np.add(c.pos_in_parent_m, j.anchor_in_child_m))
    feet = tuple(index[b] for b in order if b[1:] in ("foot", "toe"))
    return JointMap(robot_type, names, np.array(parent), np.array(child), np.array(axis), np.array(a_p),
                    np.array(a_c), index["torso"], feet, tuple("left" if order[i][0] == "l" else "right" for i in feet))


@dataclass(frozen=True)
class RecoveredFrame:
    """One robot in one frame, our conventions (radians, our body frames, world metres)."""

    root_pos_world: np.ndarray
    root_quat_wxyz: np.ndarray
    q_rad: np.ndarray
    residual_rad: np.ndarray
    """Per joint: the relative rotation's angle off the hinge axis."""
    anchor_gap_m: np.ndarray
    """Per joint: distance between the joint anchor as placed by the parent and by the child."""
    feet_pos_world: np.ndarray
    """(F, 3) centres of the feet (and toes), as `JointMap.feet`."""


def ours_from_ss(part_world_ss: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(P, 4, 4) SimSpark part transforms -> (rotations in our body frames (P, 3, 3), positions (P, 3))."""
    return part_world_ss[:, :3, :3] @ SS_TO_OURS.T, part_world_ss[:, :3, 3]


def recover_frame(robot_type: int, part_world_ss: np.ndarray) -> RecoveredFrame:
    """Root pose, joint angles and fit figures of one frame of (P, 4, 4) world part transforms."""
    jm = joint_map(robot_type)
    rot, pos = ours_from_ss(part_world_ss)
    r_rel = np.einsum("jki,jkl->jil", rot[jm.parent], rot[jm.child])
    quat = Rotation.from_matrix(r_rel).as_quat()  # x y z w
    along = np.einsum("ji,ji->j", quat[:, :3], jm.axis)
    q = 2.0 * np.arctan2(along, quat[:, 3])
    q = (q + np.pi) % (2 * np.pi) - np.pi
    twist = Rotation.from_rotvec(jm.axis * q[:, None])
    residual = (Rotation.from_quat(quat) * twist.inv()).magnitude()
    from_parent = np.einsum("jik,jk->ji", rot[jm.parent], jm.anchor_in_parent_m) + pos[jm.parent]
    from_child = np.einsum("jik,jk->ji", rot[jm.child], jm.anchor_in_child_m) + pos[jm.child]
    root_quat = Rotation.from_matrix(rot[jm.torso]).as_quat()
    return RecoveredFrame(
        root_pos_world=pos[jm.torso].copy(),
        root_quat_wxyz=np.roll(root_quat, 1),
        q_rad=q,
        residual_rad=residual,
        anchor_gap_m=np.linalg.norm(from_parent - from_child, axis=1),
        feet_pos_world=pos[list(jm.feet)].copy(),
    )
