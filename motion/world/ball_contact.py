"""The server's ball–robot contact: ODE's rule, applied once per 20 ms cycle.

The server takes one 20 ms ODE step per cycle (``dWorldStep``): it finds the contacts in the
state at the start of the step and solves them within it. A kicking foot moves 5–8 cm in a
cycle, more than the ball's radius (4.2 cm), so the first contact the server finds often has
the ball's centre already inside the foot's box, and ODE's sphere–box test then pushes the ball
out through the face nearest to its centre. A toe that meets the ball pitched down sends it out
through the foot's top face: that is why the server's kicks loft (UT's t0 leaves at ≈45°).
MuJoCo's own contacts, every 2.5 ms substep, meet the toe's end face instead and the ball leaves flat.

With ``WorldConfig.ball_contact = "server"`` the kick world has no MuJoCo ball–robot contacts;
at the start of every cycle this module finds the ball's contacts with the robot's colliders as
ODE does (``dCollideSphereBox``, ``dCollideCapsuleSphere``, ``dCollideSphereSphere``: one
contact each) and solves each as ODE's contact joint over one 20 ms step with the mixed surface
parameters of the two colliders' handlers (``odecontactjointhandler.cpp``: μ = ∞, the average
of ERP, CFM and slip where both set them, the ball's bounce): an impulse on the ball and the
opposite one on the robot, through MuJoCo's joint-space inertia (so momentum is conserved).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from ..joints import CYCLE_S
from .server_pose import ServerPose

# Contact handlers (rcssserver3d 0.7.3): ball.rsg's and the Nao's (contactjointhandler.rsg,
# touchperceptorhandler.rsg on the feet carry the same numbers).
BALL_ERP, BALL_CFM, BALL_SLIP = 0.5, 0.05, 0.6
BALL_BOUNCE, BALL_BOUNCE_MIN_M_S = 0.8, 0.8
ROBOT_ERP, ROBOT_CFM, ROBOT_SLIP = 0.6, 1e-4, 5e-3
# The field's handler (soccer.rsg's PlaneCollider): soft ERP 0.2; its CFM value is set but its CFM
# mode never switched on, and its slip mode is on with the handler's default 5e-3 (setContactSlip
# takes one value; the two given leave the default).
FIELD_ERP, FIELD_SLIP = 0.2, 5e-3


@dataclass(frozen=True)
class Surface:
    """One contact's surface parameters as ODE's contact joint uses them."""

    erp: float = (BALL_ERP + ROBOT_ERP) / 2
    cfm: float = (BALL_CFM + ROBOT_CFM) / 2
    slip: float = (BALL_SLIP + ROBOT_SLIP) / 2
    """Force-dependent slip: the CFM of both friction rows [m/(s·N)]."""
    bounce: float = BALL_BOUNCE
    bounce_min_m_s: float = BALL_BOUNCE_MIN_M_S


SERVER_SURFACE = Surface()
FIELD_SURFACE = Surface(erp=(BALL_ERP + FIELD_ERP) / 2, cfm=BALL_CFM, slip=(BALL_SLIP + FIELD_SLIP) / 2)
"""The ball–field contact's mixed parameters (ERP 0.35, the ball's CFM 0.05, slip 0.3025)."""
UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class Contact:
    point_world: np.ndarray
    normal_world: np.ndarray
    """Unit vector from the robot into the ball (the way the ball is pushed)."""
    depth_m: float
    geom: int


def sphere_box(
    centre: np.ndarray, radius: float, box_pos: np.ndarray, box_rot: np.ndarray, half: np.ndarray
) -> tuple[np.ndarray, np.ndarray, float] | None:
    """ODE's ``dCollideSphereBox``: (point, normal into the sphere, depth) or None."""
    local = box_rot.T @ (centre - box_pos)
    clipped = np.clip(local, -half, half)
    if np.array_equal(clipped, local):  # the centre is inside: out through the nearest face
        face = half - np.abs(local)
        axis = int(np.argmin(face))
        n_local = np.zeros(3)
        n_local[axis] = 1.0 if local[axis] > 0 else -1.0
        return centre.copy(), box_rot @ n_local, float(face[axis] + radius)
    q = box_pos + box_rot @ clipped
    r = centre - q
    dist = float(math.sqrt(float(r @ r)))
    if dist >= radius:
        return None
    return q, r / dist, radius - dist


def sphere_segment(
    centre: np.ndarray, radius: float, a: np.ndarray, b: np.ndarray, seg_radius: float
) -> tuple[np.ndarray, np.ndarray, float] | None:
    """ODE's capsule–sphere (and, for a == b, sphere–sphere) test."""
    ab = b - a
    denom = float(ab @ ab)
    t = 0.0 if denom == 0.0 else min(1.0, max(0.0, float((centre - a) @ ab) / denom))
    p = a + t * ab
    r = centre - p
    dist = float(math.sqrt(float(r @ r)))
    depth = radius + seg_radius - dist
    if depth <= 0.0:
        return None
    n = r / dist if dist > 0 else np.array([0.0, 0.0, 1.0])
    return centre - n * (radius - 0.5 * depth), n, depth


def find_contacts(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    ball_geom: int,
    geoms: np.ndarray,
    body_offsets: np.ndarray | None = None,
) -> list[Contact]:
    """The ball's contacts with ``geoms`` in the current kinematics (``mj_kinematics`` done),
    each geom moved by its body's row of ``body_offsets`` [m, world] if given (server_pose.py)."""
    centre = data.geom_xpos[ball_geom]
    radius = float(model.geom_size[ball_geom, 0])
    where = data.geom_xpos[geoms]
    if body_offsets is not None:
        where = where + body_offsets[model.geom_bodyid[geoms]]
    near_mask = np.linalg.norm(where - centre, axis=1) < model.geom_rbound[geoms] + radius
    out: list[Contact] = []
    for g, pos in zip(geoms[near_mask], where[near_mask], strict=True):
        kind, size = model.geom_type[g], model.geom_size[g]
        rot = data.geom_xmat[g].reshape(3, 3)
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            hit = sphere_box(centre, radius, pos, rot, size)
        elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
            half = rot[:, 2] * size[1]
            hit = sphere_segment(centre, radius, pos - half, pos + half, float(size[0]))
        elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            hit = sphere_segment(centre, radius, pos, pos, float(size[0]))
        else:
            raise ValueError(f"ball contact: geom {model.geom(g).name} has a shape the server's robot has not")
        if hit is not None:
            out.append(Contact(hit[0], hit[1], hit[2], int(g)))
    return out


def tangent_basis(normal: np.ndarray) -> np.ndarray:
    """(3, 3) rows: the normal and two unit tangents (ODE's dPlaneSpace; any pair would do, as
    both friction rows have the same bounds and CFM)."""
    n = normal
    if abs(n[2]) > 0.7071067811865476:
        k = 1.0 / math.sqrt(n[1] * n[1] + n[2] * n[2])
        t1 = np.array([0.0, -n[2] * k, n[1] * k])
    else:
        k = 1.0 / math.sqrt(n[0] * n[0] + n[1] * n[1])
        t1 = np.array([-n[1] * k, n[0] * k, 0.0])
    return np.stack([n, t1, np.cross(n, t1)])


FIELD_BASIS = tangent_basis(UP)
"""The rows (normal, tangent, tangent) of a ball–field contact."""


def contact_impulse(
    rows: np.ndarray, inv_mass: np.ndarray, rel_vel: np.ndarray, depth_m: float, surface: Surface, dt_s: float
) -> np.ndarray:
    """The impulses [N·s] along ``rows`` (normal, tangent, tangent) of one ODE contact joint
    over a step of ``dt_s`` (``inv_mass``: the 3×3 inverse effective mass of the relative motion
    at the contact point); ``joint_impulses`` for one contact."""
    return joint_impulses(rows @ inv_mass @ rows.T, rows @ rel_vel, [depth_m], [surface], dt_s)


def joint_impulses(
    w: np.ndarray, v: np.ndarray, depths_m: list[float], surfaces: list[Surface], dt_s: float
) -> np.ndarray:
    """The impulses [N·s] of K ODE contact joints solved together over a step of ``dt_s``, rows
    (normal, tangent, tangent) per contact: ``(W + CFM/dt) P = c − v`` with W the 3K×3K inverse
    effective mass of the rows and ``v`` their velocities; a normal's c is the ERP's push-out
    ``erp·depth/dt`` or the bounce, whichever is faster, the friction rows' c zero and their CFM
    the slip. μ = ∞, so only the normal impulses are bounded (≥ 0), as in ODE without
    ``dContactApprox1``: a normal that would pull is set free (at its bound 0) and the rest solved
    again; the friction rows still act."""
    k = len(depths_m)
    target, soft = np.zeros(3 * k), np.zeros(3 * k)
    for i, (depth, surface) in enumerate(zip(depths_m, surfaces, strict=True)):
        t = surface.erp * depth / dt_s
        approach = -v[3 * i]
        if approach > surface.bounce_min_m_s:
            t = max(t, surface.bounce * approach)
        target[3 * i] = t
        soft[3 * i : 3 * i + 3] = np.array([surface.cfm, surface.slip, surface.slip]) / dt_s
    a = w + np.diag(soft)
    b = target - v
    active = np.ones(3 * k, dtype=bool)
    while True:
        rows = np.flatnonzero(active)
        p = np.zeros(3 * k)
        p[rows] = np.linalg.solve(a[np.ix_(rows, rows)], b[rows])
        pulling = [i for i in range(k) if active[3 * i] and p[3 * i] < 0.0]
        if not pulling:
            return p
        active[3 * min(pulling, key=lambda i: p[3 * i])] = False  # separating: free the strongest pull


class ServerBallContact:
    """The rule above for one kick world: call ``apply`` at the start of every cycle."""

    def __init__(
        self,
        model: mujoco.MjModel,
        ball_body: int,
        ball_geom: int,
        robot_geoms: np.ndarray,
        held_dofs: np.ndarray | None = None,
        with_field: bool = False,
        pose: ServerPose | None = None,
        posed_geoms: np.ndarray | None = None,
    ) -> None:
        """``held_dofs``: the robot's joint dofs that its motors hold during the contact (ODE
        solves the contact together with the motors' velocity constraints: a motor below its cap
        keeps its joint's velocity, so the ball meets the whole robot, not a free chain); None:
        every dof moves freely under the impulse. ``with_field``: a ball on the field has its field
        contact solved in the same step (ODE's one LCP: a foot that presses the ball down meets
        the field's reaction in the same step); else only the robot contacts are solved.
        ``pose``: where the server's bodies are (server_pose.py), stepped every call; the ball
        meets each collider there (the joints moved by their lead, each body off its joints by
        its drift, moving with the constraints' pull back toward them); None: the colliders are
        where our joints put them. ``posed_geoms``: geoms whose server pose each call records
        (``record_poses``)."""
        self.model = model
        self.pose = pose
        self.with_field = with_field
        self.ball_body, self.ball_geom = ball_body, ball_geom
        self.geoms = np.asarray(robot_geoms, dtype=int)
        self.surface = SERVER_SURFACE
        nv = model.nv
        held = np.zeros(nv, dtype=bool)
        if held_dofs is not None:
            held[np.asarray(held_dofs, dtype=int)] = True
        self._free = np.flatnonzero(~held)
        self._held = bool(held.any())
        self._m_full = np.zeros((nv, nv))
        self._jb, self._jr = np.zeros((3, nv)), np.zeros((3, nv))
        self._jrot = np.zeros((3, nv))
        self.impulses: list[np.ndarray] = []
        """The ball impulses [N·s, world] of the robot contacts in the last call (tests, probes)."""
        self.field_impulse = np.zeros(3)
        """The ball's field impulse [N·s, world] of the last call (zero if it was not solved)."""
        self.record_poses(np.zeros(0, dtype=int) if posed_geoms is None else posed_geoms)

    def record_poses(self, geoms: np.ndarray) -> None:
        """From the next call on, record where the server has ``geoms`` (``pose``'s lead and
        drift) in ``posed_xpos`` and ``posed_xmat``: the ground twins place the feet there
        (foot_ground.py), probes compare it with the server's own. Empty: record nothing (the
        default: a 13 µs copy of a 1.3 ms cycle that only they read)."""
        self.posed_geoms = np.asarray(geoms, dtype=int)
        if len(self.posed_geoms) and self.pose is None:
            raise ValueError("server ball contact: posed geoms need a server pose")
        self.posed_xpos = np.zeros((len(self.posed_geoms), 3))
        """(k, 3): where the server has each posed geom's centre this cycle [m, world]."""
        self.posed_xmat = np.zeros((len(self.posed_geoms), 9))
        """(k, 9): each posed geom's orientation in the server this cycle (row-major, world)."""

    def apply(self, data: mujoco.MjData) -> list[Contact]:
        m = self.model
        pose = self.pose
        if pose is None:
            mujoco.mj_kinematics(m, data)
            return self._solve(data, None)
        pose.advance_lead(data)  # from qpos and qvel alone
        q = data.qpos[pose.qadr]
        if pose.lead:  # the robot as the server has it: its joints ahead by their lead
            data.qpos[pose.qadr] = q + pose.leads_rad(data)
        mujoco.mj_kinematics(m, data)
        mujoco.mj_comPos(m, data)
        if pose.drift:
            mujoco.mj_comVel(m, data)
            pose.advance_drift(data)
        try:
            offsets = pose.offsets_m(data) if pose.drift else None
            if len(self.posed_geoms):
                g = self.posed_geoms
                self.posed_xpos[:] = data.geom_xpos[g]
                if offsets is not None:
                    self.posed_xpos += offsets[self.model.geom_bodyid[g]]
                self.posed_xmat[:] = data.geom_xmat[g]
            return self._solve(data, offsets)
        finally:
            if pose.lead:
                data.qpos[pose.qadr] = q
                mujoco.mj_kinematics(m, data)

    def _solve(self, data: mujoco.MjData, offsets: np.ndarray | None) -> list[Contact]:
        """The contacts in the present kinematics (each body moved by its row of ``offsets``)
        and their impulses, added to ``data.qvel``."""
        m = self.model
        contacts = find_contacts(m, data, self.ball_geom, self.geoms, offsets)
        self.impulses = []
        self.field_impulse = np.zeros(3)
        if not contacts:
            return contacts
        if self.pose is None:
            mujoco.mj_comPos(m, data)
        mujoco.mj_crb(m, data)
        # One row block (normal, tangent, tangent) per contact: the ball's contact point relative
        # to the robot's, and (a ball on the field) the ball's lowest point against the field.
        bases = [tangent_basis(c.normal_world) for c in contacts]
        blocks, depths, surfaces, pull = [], [], [], []
        for c, basis in zip(contacts, bases, strict=True):
            body = int(m.geom_bodyid[c.geom])
            mujoco.mj_jac(m, data, self._jb, self._jrot, c.point_world, self.ball_body)
            # the robot's point is the body's material point (where the joints put it)
            material = c.point_world if offsets is None else c.point_world - offsets[body]
            mujoco.mj_jac(m, data, self._jr, self._jrot, material, body)
            blocks.append(basis @ (self._jb - self._jr))
            depths.append(c.depth_m)
            surfaces.append(self.surface)
            if offsets is not None:  # the drifted body also moves back toward its joints
                pull.append(-basis @ self.pose.correction_velocity_m_s(offsets[body]))  # type: ignore[union-attr]
        centre = data.geom_xpos[self.ball_geom]
        radius = float(m.geom_size[self.ball_geom, 0])
        on_field = self.with_field and float(centre[2]) <= radius
        if on_field:
            mujoco.mj_jac(m, data, self._jb, self._jrot, centre - radius * UP, self.ball_body)
            blocks.append(FIELD_BASIS @ self._jb)
            depths.append(radius - float(centre[2]))
            surfaces.append(FIELD_SURFACE)
        rows = np.vstack(blocks)
        minv_rows = np.zeros_like(rows)  # M⁻¹ rowsᵀ, one row per constraint row
        if self._held:  # the held joints keep their velocities: only the free dofs respond
            mujoco.mj_fullM(m, self._m_full, data.qM)
            free = self._free
            minv_rows[:, free] = np.linalg.solve(self._m_full[np.ix_(free, free)], rows[:, free].T).T
        else:
            mujoco.mj_factorM(m, data)
            mujoco.mj_solveM(m, data, minv_rows, rows)
        v = rows @ data.qvel
        if pull:
            v[: 3 * len(pull)] += np.concatenate(pull)
        p = joint_impulses(rows @ minv_rows.T, v, depths, surfaces, CYCLE_S)
        data.qvel += minv_rows.T @ p
        self.impulses = [basis.T @ p[3 * i : 3 * i + 3] for i, basis in enumerate(bases)]
        self.field_impulse = FIELD_BASIS.T @ p[-3:] if on_field else np.zeros(3)
        return contacts
