"""The feet's ground twins (motion/world/foot_ground.py): where they sit, what they touch, and that a
robot at rest is the same robot with or without them."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from k2p.motion.errors import ConfigError
from k2p.motion.world.config import WorldConfig
from k2p.motion.world.foot_ground import foot_colliders
from k2p.motion.world.kick_world import KickWorld
from k2p.motion.world.placement import lowest_point_z


def _rotation(axis: np.ndarray, angle_rad: float) -> np.ndarray:
    quat = np.empty(4)
    mujoco.mju_axisAngle2Quat(quat, axis / np.linalg.norm(axis), angle_rad)
    mat = np.empty(9)
    mujoco.mju_quat2Mat(mat, quat)
    return mat.reshape(3, 3)


def test_a_robot_at_rest_stands_as_it_does_without_twins():
    plain, twinned = KickWorld(WorldConfig()), KickWorld(WorldConfig(foot_ground="server"))
    a, b = plain.reset(seed=0), twinned.reset(seed=0)
    # the settling differs only in the last digits (the settle's small lead and drift; no midphase)
    np.testing.assert_allclose(b.torso_pos_world, a.torso_pos_world, atol=1e-8)
    np.testing.assert_allclose(b.q_rad, a.q_rad, atol=1e-8)
    for _ in range(10):  # at rest: no lead, no drift to speak of, the same contacts (to a micrometre)
        a = plain.step(np.zeros(len(plain.joint_names)))
        b = twinned.step(np.zeros(len(twinned.joint_names)))
    np.testing.assert_allclose(b.torso_pos_world, a.torso_pos_world, atol=1e-6)
    assert twinned.foot_contacts().tolist() == plain.foot_contacts().tolist() == [True, True]


def test_a_twin_sits_exactly_where_it_is_put_in_the_world():
    world = KickWorld(WorldConfig(foot_ground="server"))
    world.reset(seed=0)
    m, d, twins = world.model, world.data, world.ground_twins
    k = len(twins.twins)
    rng = np.random.default_rng(0)
    pos = d.geom_xpos[twins.originals] + rng.uniform(-0.02, 0.02, (k, 3))
    mats = np.stack([_rotation(rng.normal(size=3), 0.05) @ d.geom_xmat[g].reshape(3, 3) for g in twins.originals])
    twins.place(d, pos, mats.reshape(k, 9))
    mujoco.mj_kinematics(m, d)
    np.testing.assert_allclose(d.geom_xpos[twins.twins], pos, atol=1e-12)
    np.testing.assert_allclose(d.geom_xmat[twins.twins].reshape(k, 3, 3), mats, atol=1e-12)
    twins.reset()
    mujoco.mj_kinematics(m, d)
    np.testing.assert_allclose(d.geom_xpos[twins.twins], d.geom_xpos[twins.originals], atol=1e-12)


def test_only_the_twin_meets_the_field_even_moved_off_its_compiled_place():
    """The right foot lifted 5 mm and its twin put 5 mm below it: the field meets the twin (MuJoCo's
    midphase, left on, would prune it by the box compiled where the foot is) and not the foot."""
    world = KickWorld(WorldConfig(foot_ground="server"))
    world.reset(seed=0)
    m, d, twins = world.model, world.data, world.ground_twins
    right = m.geom("rfoot_geom").id
    d.qpos[2] += 0.005  # the whole robot 5 mm up: no foot touches
    mujoco.mj_forward(m, d)
    assert d.ncon == 0 or not world.foot_contacts().any()
    i = int(np.flatnonzero(twins.originals == right)[0])
    pos = d.geom_xpos[twins.originals].copy()
    pos[i, 2] -= 0.010
    twins.place(d, pos, d.geom_xmat[twins.originals].copy())
    mujoco.mj_forward(m, d)
    assert lowest_point_z(m, d, twins.twins[i]) == pytest.approx(lowest_point_z(m, d, right) - 0.010, abs=1e-9)
    touching = {m.geom(int(g)).name for pair in d.contact.geom[: d.ncon] for g in pair}
    assert "rfoot_ground" in touching and "rfoot_geom" not in touching
    assert world.foot_contacts().tolist() == [False, True]


def test_the_ball_contact_records_the_servers_feet_when_asked_and_rest_is_the_joints():
    world = KickWorld(WorldConfig())
    contact, d = world.ball_contact, world.data
    feet = foot_colliders(world.model)
    assert len(contact.posed_geoms) == 0  # without twins nobody reads them: not copied every cycle
    twinned = KickWorld(WorldConfig(foot_ground="server"))
    assert list(twinned.ball_contact.posed_geoms) == list(foot_colliders(twinned.model))
    contact.record_poses(feet)
    world.reset(seed=0)
    for _ in range(5):
        world.step(np.zeros(len(world.joint_names)))
    assert list(contact.posed_geoms) == list(feet) and len(feet) == 2  # type 0: one box per foot
    mujoco.mj_kinematics(world.model, d)
    np.testing.assert_allclose(contact.posed_xpos, d.geom_xpos[feet], atol=1e-5)


def test_the_twins_need_the_servers_pose():
    with pytest.raises(ConfigError, match="foot_ground"):
        WorldConfig(foot_ground="server", ball_contact="mujoco")
    with pytest.raises(ConfigError, match="foot_ground"):
        WorldConfig(foot_ground="server", ball_contact_lead=False, ball_contact_drift=False)
    with pytest.raises(ConfigError, match="valid: joints, server"):
        WorldConfig(foot_ground="twin")
