"""A log's robot and ball as a Rollout, for the viewer to replay beside any kick source.

The robot's longest run of frames is resampled to 50 Hz (joint angles and positions linearly,
the torso orientation along the shortest arc) and moved into the kick world's frame: the torso
starts above the origin, facing +x, and the ball moves with it. Nothing is simulated.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from ..errors import ConfigError
from ..joints import CYCLE_S
from ..rollout import Rollout
from .tracks import LogContent, RobotTrack, resample


def log_rollout(content: LogContent, robot: RobotTrack) -> Rollout:
    """``robot``'s longest run in ``content`` as a Rollout in the kick world's frame."""
    rows = max(robot.runs(), key=len)
    if len(rows) < 2:
        raise ConfigError(f"{robot.label} is in fewer than 2 consecutive frames of {content.path}")
    t = robot.time_s[rows]
    grid, q = resample(t, robot.q_rad[rows])
    _, pos = resample(t, robot.root_pos_world[rows])
    rot = Slerp(t, Rotation.from_quat(np.roll(robot.root_quat_wxyz[rows], -1, axis=1)))(grid)
    forward = rot[0].apply([1.0, 0.0, 0.0])
    turn = Rotation.from_euler("z", -np.arctan2(forward[1], forward[0]))
    origin = np.array([pos[0, 0], pos[0, 1], 0.0])
    pos = turn.apply(pos - origin)
    quat = np.roll((turn * rot).as_quat(), 1, axis=1)
    ball_t, ball_p = content.ball.time_s, content.ball.pos_world
    if len(ball_t) >= 2:
        ball = turn.apply(resample(ball_t, ball_p, grid[0], grid[-1])[1] - origin)
    else:
        ball = np.tile([0.0, -5.0, 0.042], (len(grid), 1))
    qpos = np.hstack([pos, quat, q, ball, np.tile([1.0, 0.0, 0.0, 0.0], (len(grid), 1))])
    qd = np.gradient(q, grid, axis=0) if len(grid) > 1 else np.zeros_like(q)
    return Rollout(
        time_s=grid - grid[0],
        qpos=qpos,
        q_rad=q,
        q_target_rad=q,
        joint_velocity_cmd_rad_s=qd,
        torso_pos_world=pos,
        torso_quat_wxyz=quat,
        ball_pos_world=ball,
        ball_vel_world=np.gradient(ball, grid, axis=0),
        foot_contacts=np.zeros((len(grid), 2), dtype=bool),
        robot_type=robot.robot_type,
        joint_names=robot.joint_names,
        dt_s=CYCLE_S,
        source=f"{content.path} {robot.label}",
        extra={"log_frames": [int(robot.frame[rows[0]]), int(robot.frame[rows[-1]])]},
    )


def is_log_path(path) -> bool:
    name = str(path).lower()
    return name.endswith((".log", ".log.gz", ".log.bz2"))
