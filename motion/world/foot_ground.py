"""The feet meet the field where the server's feet are (``WorldConfig.foot_ground="server"``).

The server's bodies sit off our joint kinematics by the joint lead and the leg drift
(server_pose.py): a swinging foot 1–2 cm behind and below. The ball contact already meets the
robot there; with this option the field does too. At the bottom of k2p's downswing the lowest
corner of the server's kicking foot is at the ground (+1 mm) where ours is 8 mm above it
(docs/fidelity.md, "Kicking-toe clearance"): a kick that lowers that path digs its toe in there
and not here.

Each foot collider gets a twin on the same body, a *ground twin*: the only one of the two that
meets the field (the original keeps meeting the ball through the server's ball contact). Once
per cycle, after the ball contact has put the robot where the server has it, the twin is moved
in its body's frame to where the server's collider is; MuJoCo's field contact then acts on it
over the cycle's substeps, its force on our body. A robot at rest has no lead and no drift, so
its twins sit on their originals: standing is unchanged.
"""

from __future__ import annotations

import mujoco
import numpy as np

FOOT_BODIES: tuple[str, ...] = ("lfoot", "ltoe", "rfoot", "rtoe")
"""The bodies whose colliders get a ground twin (type 4's toes included where present)."""
TWIN_SUFFIX = "_ground"
FIELD_ONLY_CONTYPE = 2
"""The originals' contype: a bit the field's conaffinity (1) lacks, so they no longer meet it;
they stay in the ball contact's collider list (which takes every geom with a contype)."""


def twin_name(geom_name: str) -> str:
    return geom_name.removesuffix("_geom") + TWIN_SUFFIX


def add_ground_twins(spec: mujoco.MjSpec) -> list[str]:
    """Give each foot collider of ``spec`` a ground twin; returns the originals' names."""
    originals = []
    for body_name in FOOT_BODIES:
        geom = next((g for g in spec.geoms if g.name == f"{body_name}_geom"), None)
        if geom is None:
            continue
        body = spec.body(body_name)
        twin = body.add_geom()
        twin.name = twin_name(geom.name)
        twin.type = geom.type
        twin.size = geom.size
        twin.pos = geom.pos
        twin.quat = geom.quat
        twin.friction = geom.friction
        twin.solref = geom.solref
        twin.condim = geom.condim
        twin.contype, twin.conaffinity = geom.contype, geom.conaffinity
        twin.group = 3  # hidden in the viewers
        twin.rgba = [0.0, 0.0, 0.0, 0.0]
        geom.contype = FIELD_ONLY_CONTYPE
        originals.append(geom.name)
    return originals


def foot_colliders(model: mujoco.MjModel) -> np.ndarray:
    """The ids of the foot colliders (``FOOT_BODIES`` order, those the model has)."""
    names = [f"{b}_geom" for b in FOOT_BODIES]
    return np.array(
        [i for i in (mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, n) for n in names) if i >= 0], dtype=int
    )


class GroundTwins:
    """The ground twins of one kick world's model, placed once per cycle."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.model = model
        self.originals = foot_colliders(model)
        self.twins = np.array([model.geom(twin_name(model.geom(g).name)).id for g in self.originals], dtype=int)
        self.bodies = model.geom_bodyid[self.originals]
        # A geom compiled at its body's frame is placed with the body's pose, its geom_pos unread
        # (MuJoCo's geom_sameframe): the twins move off it, so they are placed in full.
        model.geom_sameframe[self.twins] = 0
        # The midphase prunes a body's geoms by bounding boxes compiled where the geoms were: a
        # twin moved below its original would miss the field. The robot's bodies carry a geom or
        # two each, so the midphase saves nothing here.
        model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_MIDPHASE
        self._pos0 = model.geom_pos[self.originals].copy()
        self._quat0 = model.geom_quat[self.originals].copy()
        self._quat = np.empty(4)

    def reset(self) -> None:
        """Each twin on its original (a robot at rest)."""
        self.model.geom_pos[self.twins] = self._pos0
        self.model.geom_quat[self.twins] = self._quat0

    def place(self, data: mujoco.MjData, server_xpos: np.ndarray, server_xmat: np.ndarray) -> None:
        """Put each twin where the server has its original: ``server_xpos`` (k, 3) and
        ``server_xmat`` (k, 9) in the world frame, our bodies' kinematics in ``data``."""
        m = self.model
        rot = data.xmat[self.bodies].reshape(-1, 3, 3)
        # local = Rᵀ (p − x), R_local = Rᵀ R_server
        m.geom_pos[self.twins] = np.einsum("kji,kj->ki", rot, server_xpos - data.xpos[self.bodies])
        local = np.einsum("kji,kjl->kil", rot, server_xmat.reshape(-1, 3, 3))
        for i, g in enumerate(self.twins):
            mujoco.mju_mat2Quat(self._quat, local[i].ravel())
            m.geom_quat[g] = self._quat
