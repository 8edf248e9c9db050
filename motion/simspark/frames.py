"""From the server's frames to ours.

The server's field frame is ours when the robot faces field +x (x forward, y left, z up); k2p
shifts its origin to the robot's start spot so that the torso starts at x = y = 0 in either
simulator. A body's own frame in the server is X right, Y forward, Z up; ours is x forward,
y left, z up, so our axes are the server's (Y, −X, Z): R_ours = R_ss · C.
"""

from __future__ import annotations

import math

import numpy as np

SS_TO_OURS_BODY: np.ndarray = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
"""C: columns are our body axes written in the server's body frame."""


def body_rotation_ours(transform_ss: np.ndarray) -> np.ndarray:
    """The 3×3 rotation of a body in our body-frame convention, from its 4×4 server transform."""
    return transform_ss[:3, :3] @ SS_TO_OURS_BODY


def quat_wxyz(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a 3×3 rotation matrix (w >= 0)."""
    m = rotation
    t = m[0, 0] + m[1, 1] + m[2, 2]
    if t > 0:
        s = 2.0 * math.sqrt(1.0 + t)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    out = np.array(q)
    out /= np.linalg.norm(out)
    return -out if out[0] < 0 else out


def box_corners_world(transform_ss: np.ndarray, size_ss: tuple[float, ...]) -> np.ndarray:
    """The 8 corners (8, 3) of a box body of full sizes ``size_ss`` (its own server frame)."""
    half = np.asarray(size_ss, dtype=float) / 2.0
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    return (signs * half) @ transform_ss[:3, :3].T + transform_ss[:3, 3]
