"""T1 joint -> Nao joint by function (not by name: T1 ``lle1`` is the hip pitch, the Nao's ``llj1``
the hip yaw-pitch; the T1's perceptors even call its hip pitch ``llj1``).

``q_t1 = sign * q_nao + offset``. Signs follow the joint axes at the zero pose (both robots x
forward, y left, z up): the T1's pitch joints turn about +y, the Nao's about -y, so hip, knee and
ankle pitch and the head pitch change sign; the rolls and the neck yaw keep it. Offsets come from
the zero poses: the Nao's arms point forward there, the T1's sideways (a T pose), so shoulder
pitch and roll are offset by a quarter turn (arm down: Nao laj1 = -90°, laj2 = 0; T1 lae1 = 0,
lae2 = -90°). Not aliased: the T1's waist ``te1`` (the Nao has none). The Nao's hip yaw-pitch
(axis 45° between yaw and pitch) drives the T1's hip yaw with the sign of its yaw component: the
one alias that is only partly the same function. tests/test_t1.py checks every alias by forward
kinematics on both robots.
"""

from __future__ import annotations

import math
from types import MappingProxyType

from ..retarget.correspondence import JointLink

_Q = math.pi / 2

T1_FROM_NAO = MappingProxyType(
    {
        "he1": JointLink("hj1", 1.0),
        "he2": JointLink("hj2", -1.0),
        "lae1": JointLink("laj1", -1.0, -_Q),
        "lae2": JointLink("laj2", 1.0, -_Q),
        "lae3": JointLink("laj3", 1.0),
        "lae4": JointLink("laj4", 1.0),
        "rae1": JointLink("raj1", -1.0, -_Q),
        "rae2": JointLink("raj2", 1.0, _Q),
        "rae3": JointLink("raj3", 1.0),
        "rae4": JointLink("raj4", 1.0),
        "lle1": JointLink("llj3", -1.0),
        "lle2": JointLink("llj2", 1.0),
        "lle3": JointLink("llj1", -1.0),
        "lle4": JointLink("llj4", -1.0),
        "lle5": JointLink("llj5", -1.0),
        "lle6": JointLink("llj6", 1.0),
        "rle1": JointLink("rlj3", -1.0),
        "rle2": JointLink("rlj2", 1.0),
        "rle3": JointLink("rlj1", 1.0),
        "rle4": JointLink("rlj4", -1.0),
        "rle5": JointLink("rlj5", -1.0),
        "rle6": JointLink("rlj6", 1.0),
    }
)
"""T1 effector id -> the Nao joint of the same function (sign, offset [rad])."""

PARTIAL: frozenset[str] = frozenset({"lle3", "rle3"})
"""Aliases whose Nao joint turns about a different axis (hip yaw-pitch: 45° off the T1's hip yaw)."""


def nao_to_t1():
    """The ``JointCorrespondence`` retargeting uses from any Nao type to the T1."""
    from ..retarget.correspondence import JointCorrespondence

    return JointCorrespondence(T1_FROM_NAO)
