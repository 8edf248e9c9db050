"""Which foot kicks: found from the motion, not assumed.

A kick source is played kinematically from the start pose (``player.execute_policy_kinematic``:
the player's commands integrated without physics, with the world's lag, clamp and stop rule),
and each foot's sole centre is followed in the torso frame. The kicking foot is the one that
gets furthest *in front of the other foot* plus furthest *above it*, each measured from the
start: ``score(side) = max_t Δx_side(t) + max_t Δz_side(t)``, with Δ the side's sole minus
the other sole, minus the same at t = 0. Both terms are relative to the other foot, so a lean
or a crouch of the whole body (which moves both soles in the torso frame) does not count, and a
mirrored motion gets the mirrored answer exactly (the model is left/right symmetric).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import mujoco
import numpy as np

from .errors import ConfigError
from .joints import RobotId, is_nao, joint_names, nao_type

FEET: tuple[str, ...] = ("left", "right")
FOOT_CHOICES: tuple[str, ...] = ("auto", *FEET)
_SOLE_BODY = {"left": "lfoot", "right": "rfoot"}
CLEAR_MARGIN_M: float = 0.02
"""Below this score difference no foot stands out (a stand, a get-up): the right foot is taken.
Every shared team kick and its mirror wins by 10 cm or more (tests/test_kick_foot.py)."""


def check_foot(foot: str, *, allow_auto: bool = True) -> str:
    valid = FOOT_CHOICES if allow_auto else FEET
    if foot not in valid:
        raise ConfigError(f"foot {foot!r}; valid: {', '.join(valid)}")
    return foot


def other_foot(foot: str) -> str:
    return "left" if check_foot(foot, allow_auto=False) == "right" else "right"


@dataclass(frozen=True)
class FootEstimate:
    """The kicking foot and the evidence: per side, forward reach and lift relative to the
    other foot [m] (see the module docstring)."""

    foot: str
    reach_m: dict[str, float]
    lift_m: dict[str, float]

    def score(self, side: str) -> float:
        return self.reach_m[side] + self.lift_m[side]

    @property
    def margin_m(self) -> float:
        """How clearly the chosen foot wins (score difference) [m]."""
        return self.score(self.foot) - self.score(other_foot(self.foot))

    @property
    def clear(self) -> bool:
        return self.margin_m >= CLEAR_MARGIN_M


@cache
def _robot_model(robot_type: int) -> mujoco.MjModel:
    from .robot.mjcf import robot_mjcf

    return mujoco.MjModel.from_xml_string(robot_mjcf(robot_type))


def soles_in_torso(robot_type: RobotId, q_rad: np.ndarray) -> dict[str, np.ndarray]:
    """Sole body positions in the torso frame, (T, 3) per side, for joint paths (T, n_joints)."""
    names = joint_names(robot_type)
    if is_nao(robot_type):
        model = _robot_model(nao_type(robot_type))
        adr = np.array([model.joint(n).qposadr[0] for n in names])
        soles = _SOLE_BODY
    else:
        from .t1.model import FOOT_BODIES, model_qpos_address, mujoco_robot_shared

        model = mujoco_robot_shared()
        adr, soles = model_qpos_address(model), FOOT_BODIES
    q = np.atleast_2d(np.asarray(q_rad, dtype=float))
    if q.shape[1] != len(names):
        raise ConfigError(f"joint path has {q.shape[1]} joints; robot {robot_type} has {len(names)}")
    data = mujoco.MjData(model)
    bodies = {side: model.body(name).id for side, name in soles.items()}
    torso = model.body("torso").id
    out = {side: np.empty((len(q), 3)) for side in FEET}
    for t, row in enumerate(q):
        data.qpos[:] = model.qpos0
        data.qpos[adr] = row
        mujoco.mj_kinematics(model, data)
        rot, origin = data.xmat[torso].reshape(3, 3), data.xpos[torso]
        for side, b in bodies.items():
            out[side][t] = rot.T @ (data.xpos[b] - origin)
    return out


def kicking_foot(robot_type: RobotId, q_rad: np.ndarray) -> FootEstimate:
    """The kicking foot of a joint path (T, n_joints) from the start pose (row 0) on."""
    soles = soles_in_torso(robot_type, q_rad)
    reach, lift = {}, {}
    for side in FEET:
        rel = soles[side] - soles[other_foot(side)]
        rel = rel - rel[0]
        reach[side] = float(max(0.0, rel[:, 0].max()))
        lift[side] = float(max(0.0, rel[:, 2].max()))
    foot = "right" if reach["right"] + lift["right"] >= reach["left"] + lift["left"] else "left"
    return FootEstimate(foot, reach, lift)
