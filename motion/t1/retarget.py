"""A Nao kick carried over to the T1: retargeted with ``motion.retarget`` and sampled as keyframes.

``retarget_to_t1(motion)`` interpolates the Nao motion (its own runtime's timing), retargets it
from its Nao type onto the T1 (``t1_adapter``, the alias table ``nao_to_t1`` for the posture),
with the kicking sole's path scaled by the leg-length ratio (0.558 / 0.272 = 2.05 from type 0),
the support sole flat and still, the CoM over the support foot at the same fraction of the
stance (``RetargetConfig.com_scale = None``: the CoM offset scaled like the path, the T1's feet
standing twice as far apart), inside the T1's ranges and speed bound, and samples the result as a
``reach`` keyframe motion of 20 ms frames led in from the T1's standing pose (played by the
``PDKeyframePlayer``).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..interpolate import default_start_pose, interpolate
from ..keyframe import KeyframeMotion
from ..retarget import RetargetConfig, RetargetReport, nao_adapter, retarget
from ..sampled import keyframes_from_trajectory
from .aliases import nao_to_t1
from .model import t1_adapter
from .table import ROBOT

T1_RETARGET = RetargetConfig(com_scale=None)


@dataclass(frozen=True)
class T1Kick:
    motion: KeyframeMotion
    report: RetargetReport


def retarget_to_t1(motion: KeyframeMotion, config: RetargetConfig = T1_RETARGET) -> T1Kick:
    """The T1 version of a Nao keyframe motion and the retarget's report (see the module)."""
    from ..joints import nao_type

    source = nao_adapter(nao_type(motion.robot_type, "retargeting to the T1"))
    result = retarget(interpolate(motion), source, t1_adapter(), config, correspondence=nao_to_t1())
    name = f"{motion.name or 'kick'}_t1"
    kf = keyframes_from_trajectory(result.trajectory, start_q_rad=default_start_pose(ROBOT), name=name)
    return T1Kick(kf, result.report)
