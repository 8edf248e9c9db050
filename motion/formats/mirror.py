"""Left/right mirroring of a motion in the raw SimSpark convention (nao-model-facts §6.2).

Swap every l*/r* joint and negate the joints whose raw angle changes sign under a physical
mirror (``joints.MIRROR_NEGATED``: arm roll/yaw joints, hip and ankle roll, and the neck yaw).
UT's REFLECTSKILL keeps the head as it is (``keep_head=True``). In FCP's symmetrised convention
the same mirror is a pure index swap, which is why the DreamWing left/right pair are column swaps
of each other. Mirroring twice is the identity.
"""

from __future__ import annotations

import re

from ..joints import MIRROR_NEGATED, mirror_name
from ..keyframe import Keyframe, KeyframeMotion


def mirror_value(name: str, value: float, keep_head: bool = False) -> tuple[str, float]:
    """The mirrored joint and angle for one target."""
    negate = name in MIRROR_NEGATED and not (keep_head and name.startswith("h"))
    return mirror_name(name), -value if negate else value


_SIDE = re.compile(r"left|right", re.I)


def mirror_side_words(text: str) -> str:
    """``Kick_Right`` -> ``Kick_Left``, ``SKILL_KICK_LEFT_LEG`` -> ``SKILL_KICK_RIGHT_LEG``: the
    words left/right swapped, their case kept (all caps, capitalised, lower)."""

    def swap(m: re.Match) -> str:
        word = m.group(0)
        new = "right" if word.lower() == "left" else "left"
        if word.isupper():
            return new.upper()
        return new.capitalize() if word[0].isupper() else new

    return _SIDE.sub(swap, text)


def mirror_motion(motion: KeyframeMotion, *, keep_head: bool = False, name: str | None = None) -> KeyframeMotion:
    """The mirrored motion (scales swap sides, never change sign); its name has left and right
    swapped (``mirror_side_words``) unless ``name`` is given."""
    frames = []
    for f in motion.frames:
        targets = dict(mirror_value(n, v, keep_head) for n, v in f.targets_rad.items())
        scales = {mirror_name(n): v for n, v in f.scales.items()}
        frames.append(Keyframe(f.duration_s, targets, scales, source_line=f.source_line))
    return KeyframeMotion(
        tuple(frames),
        motion.robot_type,
        motion.execution,
        mirror_side_words(motion.name) if name is None else name,
        source=f"{motion.source} (mirrored)" if motion.source else "mirrored",
    )
