"""What the viewer draws, read from the kick world's compiled MuJoCo model: true size by construction.

`robot_shapes(model)` lists the robot's and the ball's geoms (MuJoCo type, size, group): those
MuJoCo's own viewer shows by default (groups 0-2; a model's collision-only copies sit in group 3);
`track_geoms(model, shapes, qpos)` replays a rollout's ``qpos`` through ``mj_kinematics`` and
returns every geom's world position and wxyz orientation per step. The meshes are unit shapes
(a 1 m cube, a unit sphere) scaled per instance by the model's sizes, one capsule mesh per
capsule geom, and a model's own mesh per mesh geom (the T1's); nothing here knows which policy
or which robot produced the motion.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import trimesh

from ..errors import ConfigError

BOX = int(mujoco.mjtGeom.mjGEOM_BOX)
SPHERE = int(mujoco.mjtGeom.mjGEOM_SPHERE)
CAPSULE = int(mujoco.mjtGeom.mjGEOM_CAPSULE)
PLANE = int(mujoco.mjtGeom.mjGEOM_PLANE)
MESH = int(mujoco.mjtGeom.mjGEOM_MESH)
DRAWN_TYPES: tuple[int, ...] = (BOX, SPHERE, CAPSULE, MESH)
DRAWN_GROUPS: tuple[int, ...] = (0, 1, 2)
"""The geom groups MuJoCo's viewer shows by default; the viewer draws these."""


@dataclass(frozen=True)
class Shapes:
    """Drawable geoms of the robot (``robot``) and the ball (``ball``), as model geom ids."""

    robot: np.ndarray
    ball: int
    types: np.ndarray
    """MuJoCo geom type of each robot geom."""
    sizes_m: np.ndarray
    """MuJoCo ``geom_size`` of each robot geom (box: half sizes; sphere: radius; capsule:
    radius, half length) (G, 3)."""
    visual: np.ndarray
    """True for the marker spheres of bodies the server gives no collider (group != 0)."""
    ball_radius_m: float

    def of_type(self, geom_type: int) -> np.ndarray:
        """Indices into ``robot`` of the geoms of one type."""
        return np.flatnonzero(self.types == geom_type)


def robot_shapes(model: mujoco.MjModel, ball_body: str = "ball", torso_body: str = "torso") -> Shapes:
    """The robot's shown geoms (everything under the torso, groups ``DRAWN_GROUPS``) and the ball
    geom of a kick-world model."""
    torso = model.body(torso_body).id
    ball = model.body(ball_body).id
    roots = model.body_rootid[model.geom_bodyid]
    robot = np.flatnonzero((roots == torso) & np.isin(model.geom_group, DRAWN_GROUPS))
    bad = [model.geom(g).name for g in robot if model.geom_type[g] not in DRAWN_TYPES]
    if bad:
        raise ConfigError(f"robot geoms of a type the viewer cannot draw: {bad}; valid: box, sphere, capsule, mesh")
    ball_geoms = np.flatnonzero(model.geom_bodyid == ball)
    if len(ball_geoms) != 1 or model.geom_type[ball_geoms[0]] != SPHERE:
        raise ConfigError(f"body {ball_body!r} must carry exactly one sphere geom")
    g = int(ball_geoms[0])
    return Shapes(
        robot=robot,
        ball=g,
        types=model.geom_type[robot].astype(int),
        sizes_m=model.geom_size[robot].copy(),
        visual=model.geom_group[robot] != 0,
        ball_radius_m=float(model.geom_size[g][0]),
    )


@dataclass(frozen=True)
class GeomTrack:
    """World poses of the robot geoms and the ball centre at every step of one rollout."""

    pos_world: np.ndarray
    """(T, G, 3) [m]"""
    wxyz: np.ndarray
    """(T, G, 4)"""
    ball_pos_world: np.ndarray
    """(T, 3) [m]"""

    @property
    def steps(self) -> int:
        return len(self.pos_world)


def track_geoms(model: mujoco.MjModel, shapes: Shapes, qpos: np.ndarray) -> GeomTrack:
    """Forward kinematics of every step of ``qpos`` (T, nq): geom poses for drawing."""
    qpos = np.asarray(qpos, dtype=float)
    if qpos.ndim != 2 or qpos.shape[1] != model.nq:
        raise ConfigError(f"qpos has shape {qpos.shape}, the model needs (steps, {model.nq})")
    data = mujoco.MjData(model)
    n, g = len(qpos), len(shapes.robot)
    pos = np.empty((n, g, 3))
    mats = np.empty((n, g, 9))
    ball = np.empty((n, 3))
    for t in range(n):
        data.qpos[:] = qpos[t]
        mujoco.mj_kinematics(model, data)
        pos[t] = data.geom_xpos[shapes.robot]
        mats[t] = data.geom_xmat[shapes.robot]
        ball[t] = data.geom_xpos[shapes.ball]
    return GeomTrack(pos_world=pos, wxyz=mat_to_wxyz(mats.reshape(n, g, 3, 3)), ball_pos_world=ball)


def mat_to_wxyz(mat: np.ndarray) -> np.ndarray:
    """Rotation matrices (..., 3, 3) to unit quaternions (..., 4), w >= 0 (Shepperd's method)."""
    m = np.asarray(mat, dtype=float)
    shape = m.shape[:-2]
    m = m.reshape(-1, 3, 3)
    tr = np.trace(m, axis1=1, axis2=2)
    diag = np.stack([tr, m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]], axis=1)
    pick = np.argmax(diag, axis=1)
    q = np.empty((len(m), 4))
    for k in range(4):
        i = pick == k
        if not i.any():
            continue
        r = m[i]
        if k == 0:
            s = 2.0 * np.sqrt(1.0 + tr[i])
            q[i] = np.stack(
                [0.25 * s, (r[:, 2, 1] - r[:, 1, 2]) / s, (r[:, 0, 2] - r[:, 2, 0]) / s, (r[:, 1, 0] - r[:, 0, 1]) / s],
                axis=1,
            )
        else:
            a, b, c = [(0, 1, 2), (1, 2, 0), (2, 0, 1)][k - 1]
            s = 2.0 * np.sqrt(1.0 + r[:, a, a] - r[:, b, b] - r[:, c, c])
            out = np.empty((len(r), 4))
            out[:, 0] = (r[:, c, b] - r[:, b, c]) / s
            out[:, 1 + a] = 0.25 * s
            out[:, 1 + b] = (r[:, b, a] + r[:, a, b]) / s
            out[:, 1 + c] = (r[:, c, a] + r[:, a, c]) / s
            q[i] = out
    q *= np.where(q[:, :1] < 0, -1.0, 1.0)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return q.reshape(*shape, 4)


def box_scales_m(shapes: Shapes) -> np.ndarray:
    """Full edge lengths (x, y, z) of the robot's boxes: the per-instance scale of the unit cube."""
    return 2.0 * shapes.sizes_m[shapes.of_type(BOX)]


def sphere_scales_m(shapes: Shapes) -> np.ndarray:
    """Radii of the robot's spheres: the per-instance scale of the unit sphere."""
    return shapes.sizes_m[shapes.of_type(SPHERE), 0].copy()


def unit_box_mesh() -> tuple[np.ndarray, np.ndarray]:
    """A 1 m cube centred on the origin: (vertices (8, 3), faces (12, 3))."""
    mesh = trimesh.creation.box(extents=(1.0, 1.0, 1.0))
    return np.asarray(mesh.vertices, dtype=np.float32), np.asarray(mesh.faces, dtype=np.uint32)


def unit_sphere_mesh(subdivisions: int = 2) -> tuple[np.ndarray, np.ndarray]:
    """A unit icosphere: (vertices, faces)."""
    mesh = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
    return np.asarray(mesh.vertices, dtype=np.float32), np.asarray(mesh.faces, dtype=np.uint32)


def capsule_mesh(radius_m: float, half_length_m: float) -> tuple[np.ndarray, np.ndarray]:
    """A MuJoCo capsule (axis z, cylinder of length 2·half_length, hemispherical caps)."""
    mesh = trimesh.creation.capsule(height=2.0 * half_length_m, radius=radius_m, count=[12, 12])
    v = np.asarray(mesh.vertices, dtype=float)
    v -= (v.max(axis=0) + v.min(axis=0)) / 2  # centred on the geom frame whatever trimesh's origin
    return v.astype(np.float32), np.asarray(mesh.faces, dtype=np.uint32)


def geom_mesh(model: mujoco.MjModel, geom: int) -> tuple[np.ndarray, np.ndarray]:
    """A mesh geom's own mesh in the geom's frame (the compiled model stores it there):
    (vertices [m], faces)."""
    mesh = int(model.geom_dataid[geom])
    if model.geom_type[geom] != MESH or mesh < 0:
        raise ConfigError(f"geom {model.geom(geom).name!r} is not a mesh geom")
    v0, nv = int(model.mesh_vertadr[mesh]), int(model.mesh_vertnum[mesh])
    f0, nf = int(model.mesh_faceadr[mesh]), int(model.mesh_facenum[mesh])
    return (
        np.asarray(model.mesh_vert[v0 : v0 + nv], dtype=np.float32),
        np.asarray(model.mesh_face[f0 : f0 + nf], dtype=np.uint32),
    )


def field_boxes(model: mujoco.MjModel) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """The world body's static geoms as boxes (centre, wxyz, full size, rgba): the field plane as
    a thin slab whose top is the plane, the field lines as they are (a textured plane's picture:
    ``field_textures``)."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    out = []
    for g in np.flatnonzero(model.geom_bodyid == 0):
        t = int(model.geom_type[g])
        pos = data.geom_xpos[g].copy()
        wxyz = mat_to_wxyz(data.geom_xmat[g].reshape(3, 3))
        if t == PLANE:
            thick = 0.01
            size = np.array([2 * model.geom_size[g][0], 2 * model.geom_size[g][1], thick])
            pos = pos - data.geom_xmat[g].reshape(3, 3)[:, 2] * thick / 2
        elif t == BOX:
            size = 2 * model.geom_size[g].copy()
        else:
            continue
        out.append((pos, wxyz, size, model.geom_rgba[g].copy()))
    return out


def field_textures(model: mujoco.MjModel) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """The world body's planes that carry a 2D texture (the T1 scene's pitch): (centre, wxyz,
    full size (x, y) [m], the texture as an (H, W, 3) uint8 image spread once over the plane)."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    out = []
    for g in np.flatnonzero((model.geom_bodyid == 0) & (model.geom_type == PLANE)):
        mat = int(model.geom_matid[g])
        tex = int(model.mat_texid[mat, int(mujoco.mjtTextureRole.mjTEXROLE_RGB)]) if mat >= 0 else -1
        if tex < 0 or model.tex_type[tex] != int(mujoco.mjtTexture.mjTEXTURE_2D) or model.tex_nchannel[tex] != 3:
            continue
        w, h, a = int(model.tex_width[tex]), int(model.tex_height[tex]), int(model.tex_adr[tex])
        image = np.asarray(model.tex_data[a : a + w * h * 3], dtype=np.uint8).reshape(h, w, 3)
        size = 2 * model.geom_size[g][:2].copy()
        out.append((data.geom_xpos[g].copy(), mat_to_wxyz(data.geom_xmat[g].reshape(3, 3)), size, image))
    return out
