"""The shared external keyframe files the format tests read (never copied into the repo).

A missing file fails the test (it does not skip): CI must have ../shared/external-keyframes.
"""

from __future__ import annotations

from pathlib import Path

from _shared import EXTERNAL

PARAMS = EXTERNAL / "utaustinvilla" / "paramfiles"


def external(rel: str) -> Path:
    path = EXTERNAL / rel
    assert path.is_file(), (
        f"shared keyframe file missing: {path} (the format tests read ../shared beside the repository, or $K2P_SHARED)"
    )
    return path


def ut_params(robot_type: int) -> list[Path]:
    return [
        external("utaustinvilla/paramfiles/defaultParams.txt"),
        external(f"utaustinvilla/paramfiles/defaultParams_t{robot_type}.txt"),
    ]


# Every shared motion file a reader handles: (relative path, load_motion keyword arguments).
READABLE: list[tuple[str, dict]] = [
    ("utaustinvilla/skills/kick.skl", {"params": "t0"}),
    ("utaustinvilla/skills/stand.skl", {}),
    ("miracle3d/skills/dajiao_master.skl", {}),
    ("miracle3d/skills/slowpass.skl", {}),
    ("miracle3d/skills/left_block.skl", {}),
    ("fcportugal/slot/r0/Kick_Motion.xml", {}),
    ("fcportugal/slot/r4/Kick_Motion.xml", {}),
    ("fcportugal/slot/r0/Get_Up_Front.xml", {}),
    ("fcportugal/slot/common/Squat.xml", {}),
    ("robonewbie/kick_Rijeka2013.txt", {}),
    ("robonewbie/stand_up_from_back.txt", {}),
    ("robonewbie/min max.txt", {}),
    ("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Right.txt", {}),
    ("dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Left.txt", {}),
    ("magma/Celebrate.mfb", {}),
    ("magma/TurnHead.mfb", {}),
    ("spl-bhuman/Config/mof/sitDown.mof", {}),
    ("spl-runswift/pos/getupFront.pos", {}),
]


def load_kwargs(kw: dict) -> dict:
    kw = dict(kw)
    if kw.get("params") == "t0":
        kw["params"] = ut_params(0)
    return kw
