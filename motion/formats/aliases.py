"""Every team's name for the canonical joints (keyframe-formats.md table 0.1, nao-model-facts §6.1).

All tables map to canonical ids in the raw SimSpark sign convention. Where a team stores an
angle with the opposite sign, the table says so (``FCP_FLIPPED``, ``REAL_NAO_NEGATED``).
"""

from __future__ import annotations

from types import MappingProxyType

# UT Austin Villa effector enum names.
UT_EFFECTORS: MappingProxyType[str, str] = MappingProxyType(
    {
        "EFF_H1": "hj1", "EFF_H2": "hj2",
        "EFF_LA1": "laj1", "EFF_LA2": "laj2", "EFF_LA3": "laj3", "EFF_LA4": "laj4",
        "EFF_RA1": "raj1", "EFF_RA2": "raj2", "EFF_RA3": "raj3", "EFF_RA4": "raj4",
        "EFF_LL1": "llj1", "EFF_LL2": "llj2", "EFF_LL3": "llj3", "EFF_LL4": "llj4",
        "EFF_LL5": "llj5", "EFF_LL6": "llj6", "EFF_LL7": "llj7",
        "EFF_RL1": "rlj1", "EFF_RL2": "rlj2", "EFF_RL3": "rlj3", "EFF_RL4": "rlj4",
        "EFF_RL5": "rlj5", "EFF_RL6": "rlj6", "EFF_RL7": "rlj7",
    }
)  # fmt: skip
UT_NAME_OF: MappingProxyType[str, str] = MappingProxyType({v: k for k, v in UT_EFFECTORS.items()})

# FC Portugal joint indices 0..23.
FCP_INDEX: tuple[str, ...] = (
    "hj1", "hj2",
    "llj1", "rlj1", "llj2", "rlj2", "llj3", "rlj3", "llj4", "rlj4", "llj5", "rlj5", "llj6", "rlj6",
    "laj1", "raj1", "laj2", "raj2", "laj3", "raj3", "laj4", "raj4",
    "llj7", "rlj7",
)  # fmt: skip
FCP_ID_OF: MappingProxyType[str, int] = MappingProxyType({n: i for i, n in enumerate(FCP_INDEX)})
FCP_FLIPPED: frozenset[str] = frozenset({"rlj2", "rlj6", "raj2", "laj3", "laj4"})
"""Joints whose FCP angle is minus the raw SimSpark angle (FCP Robot.py FIX_INDICES_LIST [5,13,17,18,20])."""

# RoboNewbie columns after the time column (RobotConsts order); AIUT adds the toes.
ROBONEWBIE_COLUMNS: tuple[str, ...] = (
    "hj1", "hj2", "laj1", "laj2", "laj3", "laj4",
    "llj1", "llj2", "llj3", "llj4", "llj5", "llj6",
    "rlj1", "rlj2", "rlj3", "rlj4", "rlj5", "rlj6",
    "raj1", "raj2", "raj3", "raj4",
)  # fmt: skip
AIUT_COLUMNS: tuple[str, ...] = ROBONEWBIE_COLUMNS + ("llj7", "rlj7")
DREAMWING_COLUMNS: tuple[str, ...] = FCP_INDEX[2:]
"""DreamWing/Apollo columns: FCP ids 2..23 (no head), FCP sign convention."""

# magmaOffenburg joint names.
MAGMA_NAMES: MappingProxyType[str, str] = MappingProxyType(
    {
        "NeckYaw": "hj1", "NeckPitch": "hj2",
        "LShoulderPitch": "laj1", "LShoulderYaw": "laj2", "LArmRoll": "laj3", "LArmYaw": "laj4",
        "RShoulderPitch": "raj1", "RShoulderYaw": "raj2", "RArmRoll": "raj3", "RArmYaw": "raj4",
        "LHipYawPitch": "llj1", "LHipRoll": "llj2", "LHipPitch": "llj3", "LKneePitch": "llj4",
        "LFootPitch": "llj5", "LFootRoll": "llj6", "LToePitch": "llj7",
        "RHipYawPitch": "rlj1", "RHipRoll": "rlj2", "RHipPitch": "rlj3", "RKneePitch": "rlj4",
        "RFootPitch": "rlj5", "RFootRoll": "rlj6", "RToePitch": "rlj7",
    }
)  # fmt: skip

# Aldebaran (real Nao) full names -> sim joint (R3N sim_to_nao.cpp). The real Nao has one
# HipYawPitch motor: files that give only LHipYawPitch drive both sim hips with it.
ALDEBARAN_NAMES: MappingProxyType[str, str] = MappingProxyType(
    {
        "HeadYaw": "hj1", "HeadPitch": "hj2",
        "LShoulderPitch": "laj1", "LShoulderRoll": "laj2", "LElbowYaw": "laj3", "LElbowRoll": "laj4",
        "RShoulderPitch": "raj1", "RShoulderRoll": "raj2", "RElbowYaw": "raj3", "RElbowRoll": "raj4",
        "LHipYawPitch": "llj1", "LHipRoll": "llj2", "LHipPitch": "llj3", "LKneePitch": "llj4",
        "LAnklePitch": "llj5", "LAnkleRoll": "llj6",
        "RHipYawPitch": "rlj1", "RHipRoll": "rlj2", "RHipPitch": "rlj3", "RKneePitch": "rlj4",
        "RAnklePitch": "rlj5", "RAnkleRoll": "rlj6",
    }
)  # fmt: skip
ALDEBARAN_WITHOUT_SIM_JOINT: frozenset[str] = frozenset({"LWristYaw", "RWristYaw", "LHand", "RHand"})
REAL_NAO_NEGATED: frozenset[str] = frozenset(
    {"HeadPitch", "LShoulderPitch", "RShoulderPitch", "LHipPitch", "RHipPitch",
     "LKneePitch", "RKneePitch", "LAnklePitch", "RAnklePitch"}
)  # fmt: skip
"""Real-Nao joints whose angle is minus the sim angle (R3N ``naoJointsToInvert``)."""

# Short names used by SPL files (B-Human .mof, rUNSWift .pos).
ALDEBARAN_SHORT: MappingProxyType[str, str] = MappingProxyType(
    {
        "HY": "HeadYaw", "HP": "HeadPitch",
        "LSP": "LShoulderPitch", "LSR": "LShoulderRoll", "LEY": "LElbowYaw", "LER": "LElbowRoll",
        "LWY": "LWristYaw", "LH": "LHand",
        "RSP": "RShoulderPitch", "RSR": "RShoulderRoll", "REY": "RElbowYaw", "RER": "RElbowRoll",
        "RWY": "RWristYaw", "RH": "RHand",
        "LHYP": "LHipYawPitch", "LHR": "LHipRoll", "LHP": "LHipPitch", "LKP": "LKneePitch",
        "LAP": "LAnklePitch", "LAR": "LAnkleRoll",
        "RHYP": "RHipYawPitch", "RHR": "RHipRoll", "RHP": "RHipPitch", "RKP": "RKneePitch",
        "RAP": "RAnklePitch", "RAR": "RAnkleRoll",
    }
)  # fmt: skip
