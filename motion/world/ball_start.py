"""Trial starts that put the ball inside the robot.

The protocol's ball lies ``ball_gap_m`` (3 cm) in front of the kicking foot's toe, plus the
trial's offset. An offset range wider than the gap (``--ball-offset 0.06``) brings some balls
within the toe: they start inside the foot, the contact pushes them out and they roll away
before the kick begins, which no kick is then asked to reach. This finds those trials, so a
report can say how many of its misses the start decided."""

from __future__ import annotations

from ..simulator import trial_ball_offset
from .config import WorldConfig
from .kick_world import KickWorld


def balls_inside_robot(
    config: WorldConfig, trials: int, seed: int, foot: str = "right", start_pose_rad=None
) -> list[int]:
    """The trials (of ``trials`` under ``seed``, the protocol's offsets) whose ball starts inside
    one of the robot's bodies. Nothing when the offset range is within the gap."""
    if config.ball_offset_range_m <= config.ball_gap_m:
        return []
    world = KickWorld(config)
    try:
        inside = []
        for i in range(trials):
            offset = trial_ball_offset(seed, i, config.ball_offset_range_m)
            world.reset(ball_offset_m=offset, foot=foot, start_pose_rad=start_pose_rad)
            if world.ball_inside_robot_m() > 0.0:
                inside.append(i)
        return inside
    finally:
        world.close()
