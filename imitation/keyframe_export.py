"""A time (or phase) clone as a keyframe motion: the net sampled at 50 Hz, one ``reach`` frame
per cycle, so an agent without a network runtime can play it.

Frame k lasts one cycle and targets the net's pose at t_(k+2): the keyframe player's reach law
sends, at cycle k, the command that arrives there (the server applies it at cycle k+1), which is
what ``ClonePolicy`` commands at cycle k. The frames stop where the policy says ``done`` (the
net's flag), and the player then holds the last target as the policy does; played by the
keyframe player the file therefore makes the same commands as the network.
"""

from __future__ import annotations

import numpy as np

from k2p.motion.errors import ConfigError
from k2p.motion.joints import limits_rad
from k2p.motion.keyframe import Execution, Keyframe, KeyframeMotion

from .network import CloneNet
from .sampling import sample_on_grid


def clone_to_motion(net: CloneNet, name: str = "clone", source: str = "") -> KeyframeMotion:
    """The net as a ``reach`` KeyframeMotion of one-cycle frames (see the module docstring)."""
    config = net.config
    grid = sample_on_grid(net)
    if grid.end_index < 2:
        raise ConfigError(f"the clone ends after {grid.end_index} cycle(s); a keyframe export needs at least 2")
    lower, upper = limits_rad(config.robot_type)
    targets = np.clip(grid.q_rad[2:], lower, upper)  # poses at t_2 .. t_end
    frames = tuple(
        Keyframe(config.cycle_s, dict(zip(config.joint_names, (float(v) for v in row), strict=True))) for row in targets
    )
    return KeyframeMotion(frames, robot_type=config.robot_type, execution=Execution.REACH, name=name, source=source)
