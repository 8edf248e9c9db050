"""Retargeting between robot models with Pinocchio (docs/retarget.md).

`retarget(trajectory, source, target, config)` keeps the support sole flat and still, the
kicking sole's path relative to it (scaled by leg length) and the torso orientation, inside the
joint ranges and the per-cycle speed limit, and reports how well it did (`RetargetReport`).
Robots are `RobotModelAdapter`s: `nao_adapter(type)` for the simulated Nao, or any MJCF / URDF
with `RobotModelAdapter.from_file` and a `JointCorrespondence`.

The names are imported lazily (``motion/_lazy.py``): importing ``motion.retarget.correspondence``
does not load Pinocchio.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

if TYPE_CHECKING:
    from .correspondence import JointCorrespondence, JointLink
    from .model import Features, FramePoint, RobotModelAdapter
    from .nao import nao_adapter
    from .pipeline import RetargetConfig, SupportWorld, retarget, support_world
    from .report import GOALS, RetargetReport, RetargetResult

__all__ = [
    "GOALS",
    "Features",
    "FramePoint",
    "JointCorrespondence",
    "JointLink",
    "RetargetConfig",
    "RetargetReport",
    "RetargetResult",
    "RobotModelAdapter",
    "SupportWorld",
    "nao_adapter",
    "retarget",
    "support_world",
]

_EXPORTS = {
    "GOALS": ".report",
    "Features": ".model",
    "FramePoint": ".model",
    "JointCorrespondence": ".correspondence",
    "JointLink": ".correspondence",
    "RetargetConfig": ".pipeline",
    "RetargetReport": ".report",
    "RetargetResult": ".report",
    "RobotModelAdapter": ".model",
    "SupportWorld": ".pipeline",
    "nao_adapter": ".nao",
    "retarget": ".pipeline",
    "support_world": ".pipeline",
}

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
