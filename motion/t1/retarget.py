"""A Nao kick carried over to the T1: retargeted with ``motion.retarget`` and sampled as keyframes.

``retarget_to_t1(motion)`` interpolates the Nao motion (its own runtime's timing), retargets it
from its Nao type onto the T1 (``t1_adapter``, the alias table ``nao_to_t1`` for the posture),
with the kicking sole's path scaled by the leg-length ratio (0.558 / 0.272 = 2.05 from type 0),
the support sole flat and still, the CoM over the support foot (``T1_RETARGET``), inside the
T1's ranges and speed bound; plays the result ``TIME_SCALE`` times slower and samples it as a
``reach`` keyframe motion of 20 ms frames led in from the T1's standing pose (played by the
``PDKeyframePlayer``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ..errors import ConfigError
from ..interpolate import default_start_pose, interpolate
from ..joints import CYCLE_S
from ..keyframe import KeyframeMotion
from ..retarget import RetargetConfig, RetargetReport, nao_adapter, retarget
from ..sampled import keyframes_from_trajectory
from ..trajectory import Trajectory
from .aliases import nao_to_t1
from .model import t1_adapter
from .table import ROBOT

T1_RETARGET = RetargetConfig(com_mode="stance", com_forward_offset_m=-0.025)
"""The CoM over the T1's support foot: sideways as the Nao's, scaled; forwards held 2.5 cm behind
where the T1's standing pose has it (2.6 cm ahead of the sole centre), which leaves room for the
forward pitch the back-swing of a 6 kg leg gives the robot (docs/t1.md: the choice, measured)."""
TIME_SCALE: float = 1.3
"""The retargeted path is played 1.3 times slower than the Nao's (a longer leg swings slower:
Froude scaling gives sqrt(2.05) = 1.43; 1.3 is where the T1 kicks without falling, docs/t1.md)."""


@dataclass(frozen=True)
class T1Kick:
    motion: KeyframeMotion
    report: RetargetReport


def retarget_to_t1(
    motion: KeyframeMotion, config: RetargetConfig = T1_RETARGET, *, time_scale: float = TIME_SCALE
) -> T1Kick:
    """The T1 version of a Nao keyframe motion and the retarget's report (see the module);
    ``time_scale`` stretches the retargeted path in time (resampled at 20 ms)."""
    trajectory, report = retarget_trajectory_to_t1(interpolate(motion), config, time_scale=time_scale)
    name = f"{motion.name or 'kick'}_t1"
    kf = keyframes_from_trajectory(trajectory, start_q_rad=default_start_pose(ROBOT), name=name)
    return T1Kick(kf, report)


def retarget_trajectory_to_t1(
    trajectory: Trajectory,
    config: RetargetConfig = T1_RETARGET,
    *,
    time_scale: float = TIME_SCALE,
    progress: Callable[[int], None] | None = None,
) -> tuple[Trajectory, RetargetReport]:
    """A Nao joint trajectory retargeted onto the T1 and stretched by ``time_scale``, and the
    retarget's report (``progress(1)`` after each sample)."""
    from ..joints import nao_type

    if not (math.isfinite(time_scale) and time_scale > 0):
        raise ConfigError(f"time_scale must be a positive number, got {time_scale!r}")
    source = nao_adapter(nao_type(trajectory.robot_type, "retargeting to the T1"))
    result = retarget(trajectory, source, t1_adapter(), config, correspondence=nao_to_t1(), progress=progress)
    return stretched(result.trajectory, time_scale), result.report


def stretched(trajectory: Trajectory, time_scale: float) -> Trajectory:
    """The path played ``time_scale`` times slower, sampled every 20 ms (linear between samples)."""
    if time_scale == 1.0:
        return trajectory
    t = np.asarray(trajectory.time_s) - trajectory.time_s[0]
    grid = np.arange(0.0, t[-1] * time_scale + 1e-9, CYCLE_S)
    q = np.stack([np.interp(grid, t * time_scale, col) for col in np.asarray(trajectory.q_rad).T], axis=1)
    return replace(trajectory, time_s=grid, q_rad=q, q_target_rad=None)
