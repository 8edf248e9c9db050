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
from functools import cache

import numpy as np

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


@cache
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
    return JointMap(
        robot_type,
        names,
        np.array(parent),
        np.array(child),
        np.array(axis),
        np.array(a_p),
        np.array(a_c),
        index["torso"],
        feet,
        tuple("left" if order[i][0] == "l" else "right" for i in feet),
    )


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


def quat_wxyz(rot: np.ndarray) -> np.ndarray:
    """Unit quaternions (N, 4) wxyz, w >= 0, of rotation matrices (N, 3, 3) (Shepperd's method:
    from the largest of w, x, y, z, so it is well conditioned for every rotation)."""
    m = rot
    tr = m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2]
    cands = np.stack([tr, m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]], axis=1)
    k = np.argmax(cands, axis=1)
    out = np.empty((len(m), 4))
    d21, d02, d10 = m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]
    s01, s02, s12 = m[:, 0, 1] + m[:, 1, 0], m[:, 0, 2] + m[:, 2, 0], m[:, 1, 2] + m[:, 2, 1]
    rows = (
        (1 + tr, d21, d02, d10),
        (d21, 1 + 2 * m[:, 0, 0] - tr, s01, s02),
        (d02, s01, 1 + 2 * m[:, 1, 1] - tr, s12),
        (d10, s02, s12, 1 + 2 * m[:, 2, 2] - tr),
    )
    for i, row in enumerate(rows):
        sel = k == i
        out[sel] = np.stack([r[sel] for r in row], axis=1)
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    return out * np.where(out[:, :1] < 0, -1.0, 1.0)


def recover_frame(robot_type: int, part_world_ss: np.ndarray) -> RecoveredFrame:
    """Root pose, joint angles and fit figures of one frame of (P, 4, 4) world part transforms."""
    jm = joint_map(robot_type)
    rot, pos = ours_from_ss(part_world_ss)
    r_rel = np.einsum("jki,jkl->jil", rot[jm.parent], rot[jm.child])
    quat = quat_wxyz(r_rel)
    w, v = quat[:, 0], quat[:, 1:]
    along = np.einsum("ji,ji->j", v, jm.axis)
    q = 2.0 * np.arctan2(along, w)
    q = (q + np.pi) % (2 * np.pi) - np.pi
    # The swing: what is left of the relative rotation once the twist about the axis is taken out.
    c, s = np.cos(q / 2), np.sin(q / 2)
    swing_w = w * c + along * s
    swing_v = v * c[:, None] - w[:, None] * s[:, None] * jm.axis - s[:, None] * np.cross(v, jm.axis)
    residual = 2.0 * np.arctan2(np.linalg.norm(swing_v, axis=1), np.abs(swing_w))
    from_parent = np.einsum("jik,jk->ji", rot[jm.parent], jm.anchor_in_parent_m) + pos[jm.parent]
    from_child = np.einsum("jik,jk->ji", rot[jm.child], jm.anchor_in_child_m) + pos[jm.child]
    return RecoveredFrame(
        root_pos_world=pos[jm.torso].copy(),
        root_quat_wxyz=quat_wxyz(rot[jm.torso][None])[0],
        q_rad=q,
        residual_rad=residual,
        anchor_gap_m=np.linalg.norm(from_parent - from_child, axis=1),
        feet_pos_world=pos[list(jm.feet)].copy(),
    )
