"""Left/right mirroring of a motion in the raw SimSpark convention (nao-model-facts §6.2).

Swap every l*/r* joint and negate the joints whose raw angle changes sign under a physical
mirror (``joints.MIRROR_NEGATED``: arm roll/yaw joints, hip and ankle roll, and the neck yaw).
UT's REFLECTSKILL keeps the head as it is (``keep_head=True``). In FCP's symmetrised convention
the same mirror is a pure index swap, which is why the DreamWing left/right pair are column swaps
of each other. Mirroring twice is the identity.
"""

from __future__ import annotations

from ..joints import MIRROR_NEGATED, mirror_name
from ..keyframe import Keyframe, KeyframeMotion


def mirror_value(name: str, value: float, keep_head: bool = False) -> tuple[str, float]:
    """The mirrored joint and angle for one target."""
    negate = name in MIRROR_NEGATED and not (keep_head and name.startswith("h"))
    return mirror_name(name), -value if negate else value


def mirror_motion(motion: KeyframeMotion, *, keep_head: bool = False, name: str | None = None) -> KeyframeMotion:
    """The mirrored motion (scales swap sides, never change sign)."""
    frames = []
    for f in motion.frames:
        targets = dict(mirror_value(n, v, keep_head) for n, v in f.targets_rad.items())
        scales = {mirror_name(n): v for n, v in f.scales.items()}
        frames.append(Keyframe(f.duration_s, targets, scales, source_line=f.source_line))
    return KeyframeMotion(
        tuple(frames),
        motion.robot_type,
        motion.execution,
        motion.name if name is None else name,
        source=f"{motion.source} (mirrored)" if motion.source else "mirrored",
    )
