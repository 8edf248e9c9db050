"""Where the server's robot bodies are, given ours: the two integration errors of ODE's step.

The server moves the world in one 20 ms ``dWorldStep`` per cycle. ODE solves the velocities of
its free bodies under the joint and motor constraints, then moves every body on its own:
the centre of mass along its new velocity, the orientation by its new angular velocity
(semi-implicit Euler). Our world takes 8 MuJoCo substeps per cycle in joint coordinates. With
the same motor caps the two reach the same joint velocities each cycle, but the server's bodies
are elsewhere, in two ways that matter when a foot meets the ball:

* **Lead.** The server advances a joint by its end-of-step velocity for the whole step; ours by
  the velocity's mean over the substeps. A joint that speeds up is ahead in the server by
  ``Σ (v·dt − Δq)`` over the cycles since it started (≈ 1.6–1.7° for a hip and knee swinging at
  the speed clamp, against 1.6–2.1° measured).
* **Drift.** A point away from a body's centre of mass goes round a circle, but the centre only
  along its tangent, so after the step the anchor points of two bodies that turn at ω_c and ω_p
  have come apart by ``δ = ½ dt² (ω_c × (ω_c × A_c) − ω_p × (ω_p × A_p))`` (A: the vector from
  each body's centre of mass to the anchor). The next step pulls the separation back by the
  world's ERP (0.2: spark sets none, ODE's default): ``s ← (1 − ERP) s + δ``. A body sits off
  its joint-angle kinematics by the sum of the separations of the joints between it and the
  torso: 1–2 cm behind and below for a swinging foot.

``scripts/server_leg_drift.py`` measures both in the server; docs/fidelity.md gives the
comparison (the drift predicted to within about 2 mm). MuJoCo's joints stay exact: the world
keeps the lead and the separations beside the physics, in the MjData's ``userdata`` (copied with
the state, so settled and recorded states carry them), and the ball contact (ball_contact.py)
meets the robot's colliders where the server's bodies are.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..joints import CYCLE_S
from .rows import cross_rows

ODE_ERP = 0.2
"""The server world's error reduction parameter (spark.rb sets only the world's CFM)."""


REST_RAD_S = 0.5
"""Below this speed a joint comes to rest and its lead fades, by |v| / REST_RAD_S per cycle
(both simulators' closed loops hold it at the same target; without the fade the lead of an
uneven start and stop, up to 0.8° for UT t0's knee, would stay)."""


def robot_hinges(model: mujoco.MjModel, root_body: int) -> np.ndarray:
    """The hinge joints of the robot whose root body is ``root_body``."""
    return np.array(
        [
            j
            for j in range(model.njnt)
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE and model.body_rootid[model.jnt_bodyid[j]] == root_body
        ],
        dtype=int,
    )


def userdata_size(hinges: int) -> int:
    """The ``userdata`` entries ``ServerPose`` needs for a robot of ``hinges`` hinges: a started
    flag, and per hinge its lead, its angle at the last step and its separation (3)."""
    return 1 + 5 * hinges


class ServerPose:
    """The lead and drift of one robot's hinges, stepped once per 20 ms cycle."""

    def __init__(
        self,
        model: mujoco.MjModel,
        root_body: int,
        *,
        lead: bool = True,
        drift: bool = True,
        erp: float = ODE_ERP,
        dt_s: float = CYCLE_S,
    ) -> None:
        self.model = model
        self.lead, self.drift = lead, drift
        self.erp, self.dt_s = erp, dt_s
        self.joints = robot_hinges(model, root_body)
        n = len(self.joints)
        if model.nuserdata < userdata_size(n):
            raise ValueError(
                f"server pose: the model has {model.nuserdata} userdata entries, {userdata_size(n)} needed"
            )
        self._n = n
        self.qadr = model.jnt_qposadr[self.joints]
        self.vadr = model.jnt_dofadr[self.joints]
        self.child = model.jnt_bodyid[self.joints]
        self.parent = model.body_parentid[self.child]
        # path[b, k] = 1 if joint k lies between body b and the root: b's offset is path @ s
        self.path = np.zeros((model.nbody, n))
        for k, c in enumerate(self.child):
            for b in range(model.nbody):
                a = b
                while a > 0 and a != c:
                    a = int(model.body_parentid[a])
                if a == c:
                    self.path[b, k] = 1.0

    # ---- the state in userdata ----------------------------------------------------------------

    def leads_rad(self, data: mujoco.MjData) -> np.ndarray:
        """Each hinge's angle in the server minus ours [rad] (a view)."""
        return data.userdata[1 : 1 + self._n]

    def _q_last(self, data: mujoco.MjData) -> np.ndarray:
        return data.userdata[1 + self._n : 1 + 2 * self._n]

    def separations_m(self, data: mujoco.MjData) -> np.ndarray:
        """(hinges, 3): each hinge's child anchor minus its parent anchor in the server [m, world] (a view)."""
        return data.userdata[1 + 2 * self._n : 1 + 5 * self._n].reshape(-1, 3)

    def offsets_m(self, data: mujoco.MjData) -> np.ndarray:
        """(bodies, 3): where each body sits off the kinematics of the server's joint angles [m, world]."""
        return self.path @ self.separations_m(data)

    # ---- one step -------------------------------------------------------------------------------

    def advance_lead(self, data: mujoco.MjData) -> None:
        """The lead of the cycle that just ended: the server moved each joint by its end velocity."""
        q = data.qpos[self.qadr]
        last = self._q_last(data)
        if data.userdata[0] == 0.0:  # the first step after mj_resetData: nothing moved yet
            data.userdata[0] = 1.0
        elif self.lead:
            v = data.qvel[self.vadr]
            lead = self.leads_rad(data)
            lead += v * self.dt_s - (q - last)
            # A joint at rest is where the player's closed loop put it in either simulator: the
            # lead of a slow joint fades (continuously, so the world stays smooth in its state).
            lead *= np.minimum(1.0, np.abs(v) / REST_RAD_S)
        last[:] = q

    def advance_drift(self, data: mujoco.MjData) -> None:
        """The separations after one more server step, from the present kinematics and body
        velocities (``mj_kinematics``, ``mj_comPos`` and ``mj_comVel`` done)."""
        if not self.drift:
            return
        s = self.separations_m(data)
        w = data.cvel[:, :3]  # every body's angular velocity, world frame
        anchor = data.xanchor[self.joints]
        wc, wp = w[self.child], w[self.parent]
        a_c, a_p = anchor - data.xipos[self.child], anchor - data.xipos[self.parent]
        delta = 0.5 * self.dt_s**2 * (cross_rows(wc, cross_rows(wc, a_c)) - cross_rows(wp, cross_rows(wp, a_p)))
        s *= 1.0 - self.erp
        s += delta

    def correction_velocity_m_s(self, offsets_m: np.ndarray) -> np.ndarray:
        """The velocity ODE's constraints give a body toward its kinematics [m/s]."""
        return -self.erp / self.dt_s * offsets_m
