"""The numbers of RCSSServerMJ's Booster T1, as its model (``rcsssmj`` 0.2.1, T1/robot.xml) gives them.

One row per hinge, in the model's (and the server's perceptor) order. The joint id is the
server's effector name (``he1``, ``lae1``..., ``te1``, ``lle1``...): the name a joint command
uses. The perceptors call the same joints ``q_hj1``, ``q_laj1``..., ``q_tj1``, ``q_llj1``...:
Nao names, but by position, not by function (T1 ``llj1`` is the hip pitch, the Nao's ``llj1`` the
hip yaw-pitch), so k2p never uses them as ids. Ranges and torque limits are the model's
(``range``, ``actuatorfrcrange``; tests/test_t1.py reads them back from the installed model).

What the model does not give, and k2p chooses:

* a speed limit: the model has none (``velocityLimit`` is infinite); ``MAX_SPEED_RAD_S`` bounds
  interpolation and retargeting, as the Nao's 6.14 rad/s does;
* the PD gains a keyframe kick sends with every command (``kp`` [N·m/rad], ``kd`` [N·m·s/rad]):
  stiff legs and stiffer ankles (on one foot the robot is an inverted pendulum of m·g·h = 31.6 ·
  9.81 · 0.57 = 177 N·m/rad: an ankle kp below that cannot hold it; with legs 200/5 and ankles
  150/3 the retargeted kick's first pose falls over), softer arms and head.
"""

from __future__ import annotations

from dataclasses import dataclass

ROBOT: str = "t1"
"""The T1's robot id beside the Nao body types 0-4."""
MODEL_NAME: str = "T1"
"""The model's directory name in rcsssmj (``(init T1 ...)``)."""

MAX_SPEED_RAD_S: float = 12.0
"""Our speed bound for interpolation and retargeting [rad/s] (the model has none)."""


@dataclass(frozen=True)
class T1Joint:
    """One hinge: effector id, model joint name, perceptor name, range [rad], torque cap [N·m],
    the PD gains k2p's kicks send."""

    name: str
    model_joint: str
    perceptor: str
    min_rad: float
    max_rad: float
    torque_limit_nm: float
    kp: float
    kd: float


_LEG_KP, _LEG_KD = 400.0, 6.0
_ANKLE_KP, _ANKLE_KD = 500.0, 3.0
_ARM_KP, _ARM_KD = 40.0, 1.0
_HEAD_KP, _HEAD_KD = 20.0, 0.5

JOINTS: tuple[T1Joint, ...] = (
    T1Joint("he1", "AAHead_yaw", "hj1", -1.57, 1.57, 7.0, _HEAD_KP, _HEAD_KD),
    T1Joint("he2", "Head_pitch", "hj2", -0.35, 1.22, 7.0, _HEAD_KP, _HEAD_KD),
    T1Joint("lae1", "Left_Shoulder_Pitch", "laj1", -3.31, 1.22, 18.0, _ARM_KP, _ARM_KD),
    T1Joint("lae2", "Left_Shoulder_Roll", "laj2", -1.74, 1.57, 18.0, _ARM_KP, _ARM_KD),
    T1Joint("lae3", "Left_Elbow_Pitch", "laj3", -2.27, 2.27, 18.0, _ARM_KP, _ARM_KD),
    T1Joint("lae4", "Left_Elbow_Yaw", "laj4", -2.44, 0.0, 18.0, _ARM_KP, _ARM_KD),
    T1Joint("rae1", "Right_Shoulder_Pitch", "raj1", -3.31, 1.22, 18.0, _ARM_KP, _ARM_KD),
    T1Joint("rae2", "Right_Shoulder_Roll", "raj2", -1.57, 1.74, 18.0, _ARM_KP, _ARM_KD),
    T1Joint("rae3", "Right_Elbow_Pitch", "raj3", -2.27, 2.27, 18.0, _ARM_KP, _ARM_KD),
    T1Joint("rae4", "Right_Elbow_Yaw", "raj4", 0.0, 2.44, 18.0, _ARM_KP, _ARM_KD),
    T1Joint("te1", "Waist", "tj1", -1.57, 1.57, 30.0, _LEG_KP, _LEG_KD),
    T1Joint("lle1", "Left_Hip_Pitch", "llj1", -1.8, 1.57, 45.0, _LEG_KP, _LEG_KD),
    T1Joint("lle2", "Left_Hip_Roll", "llj2", -0.2, 1.57, 30.0, _LEG_KP, _LEG_KD),
    T1Joint("lle3", "Left_Hip_Yaw", "llj3", -1.0, 1.0, 30.0, _LEG_KP, _LEG_KD),
    T1Joint("lle4", "Left_Knee_Pitch", "llj4", 0.0, 2.34, 60.0, _LEG_KP, _LEG_KD),
    T1Joint("lle5", "Left_Ankle_Pitch", "llj5", -0.87, 0.35, 20.0, _ANKLE_KP, _ANKLE_KD),
    T1Joint("lle6", "Left_Ankle_Roll", "llj6", -0.44, 0.44, 15.0, _ANKLE_KP, _ANKLE_KD),
    T1Joint("rle1", "Right_Hip_Pitch", "rlj1", -1.8, 1.57, 45.0, _LEG_KP, _LEG_KD),
    T1Joint("rle2", "Right_Hip_Roll", "rlj2", -1.57, 0.2, 30.0, _LEG_KP, _LEG_KD),
    T1Joint("rle3", "Right_Hip_Yaw", "rlj3", -1.0, 1.0, 30.0, _LEG_KP, _LEG_KD),
    T1Joint("rle4", "Right_Knee_Pitch", "rlj4", 0.0, 2.34, 60.0, _LEG_KP, _LEG_KD),
    T1Joint("rle5", "Right_Ankle_Pitch", "rlj5", -0.87, 0.35, 20.0, _ANKLE_KP, _ANKLE_KD),
    T1Joint("rle6", "Right_Ankle_Roll", "rlj6", -0.44, 0.44, 15.0, _ANKLE_KP, _ANKLE_KD),
)

JOINT_NAMES: tuple[str, ...] = tuple(j.name for j in JOINTS)

STAND_DEG: dict[str, float] = {
    "lle1": -20.0,
    "lle4": 40.0,
    "lle5": -20.0,
    "rle1": -20.0,
    "rle4": 40.0,
    "rle5": -20.0,
    "lae2": -80.0,
    "rae2": 80.0,
    "lae4": -30.0,
    "rae4": 30.0,
}
"""The standing start: the Nao's crouch (hip pitch, knee, ankle 20/40/20 degrees, soles flat,
torso upright) in the T1's signs, arms down beside the body with the elbows a little bent."""


def joint(name: str) -> T1Joint:
    from ..errors import ConfigError

    for j in JOINTS:
        if j.name == name:
            return j
    raise ConfigError(f"joint {name!r} is not on the T1; valid: {' '.join(JOINT_NAMES)}")
