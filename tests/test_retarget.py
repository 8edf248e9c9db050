"""Retargeting: task Jacobians vs finite differences, features vs MuJoCo, identity, the goals."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from k2p.motion.errors import ConfigError
from k2p.motion.interpolate import interpolate
from k2p.motion.joints import MIRROR_NEGATED, joint_names, limits_rad, mirror_name
from k2p.motion.keyframe import Execution, Keyframe, KeyframeMotion
from k2p.motion.retarget import (
    JointCorrespondence,
    JointLink,
    RetargetConfig,
    nao_adapter,
    retarget,
    support_world,
)
from k2p.motion.retarget.solve import joint_box, solve_pose
from k2p.motion.retarget.tasks import (
    ComTask,
    FrameOrientationTask,
    FramePoseTask,
    GroundTask,
    Kinematics,
    PostureTask,
    RelativePoseTask,
)
from k2p.motion.robot import mujoco_model, pin_q_to_mujoco

D = math.radians


def _kick(robot_type: int = 0, side: str = "r") -> KeyframeMotion:
    """A small one-leg kick: lean, lift, back-swing, swing, return; ``side`` kicks."""
    s = side
    frames = [
        Keyframe(
            0.3,
            {"llj2": D(-8), "rlj2": D(-8), "llj6": D(8), "rlj6": D(8)}
            if s == "r"
            else {"llj2": D(8), "rlj2": D(8), "llj6": D(-8), "rlj6": D(-8)},
        ),
        Keyframe(0.3, {f"{s}lj3": D(35), f"{s}lj4": D(-80), f"{s}lj5": D(40)}),
        Keyframe(0.2, {f"{s}lj3": D(15), f"{s}lj4": D(-90), f"{s}lj5": D(45)}),
        Keyframe(0.2, {f"{s}lj3": D(50), f"{s}lj4": D(-45), f"{s}lj5": D(15)}),
        Keyframe(0.2, {f"{s}lj3": D(30), f"{s}lj4": D(-70), f"{s}lj5": D(40)}),
        Keyframe(0.3, {f"{s}lj3": D(20), f"{s}lj4": D(-40), f"{s}lj5": D(20)}),
        Keyframe(0.3, {"llj2": 0.0, "rlj2": 0.0, "llj6": 0.0, "rlj6": 0.0}),
    ]
    return KeyframeMotion(tuple(frames), robot_type=robot_type, execution=Execution.REACH)


@pytest.fixture(scope="module")
def kick_trajectory():
    return interpolate(_kick(), method="linear")


def _random_q(robot, rng):
    lo, hi = robot.lower_rad, robot.upper_rad
    joints = rng.uniform(lo, hi)
    base = pin.SE3(pin.exp3(rng.normal(size=3) * 0.3), rng.normal(size=3) * 0.1)
    return robot.configuration(joints, base)


def _numeric_jacobian(robot, task, q, eps=1e-6):
    e0 = task.compute(Kinematics(robot, q)).error
    jac = np.zeros((len(e0), robot.nv))
    for i in range(robot.nv):
        dv = np.zeros(robot.nv)
        dv[i] = eps
        plus = task.compute(Kinematics(robot, pin.integrate(robot.model, q, dv))).error
        dv[i] = -eps
        minus = task.compute(Kinematics(robot, pin.integrate(robot.model, q, dv))).error
        jac[:, i] = (plus - minus) / (2 * eps)
    return jac


@pytest.mark.parametrize("robot_type", [0, 4])
def test_task_jacobians_match_finite_differences(robot_type):
    robot = nao_adapter(robot_type)
    rng = np.random.default_rng(robot_type)
    left, right, torso = robot.sole_frame_id["left"], robot.sole_frame_id["right"], robot.torso_frame_id
    for _ in range(3):
        q = _random_q(robot, rng)
        target = pin.SE3(pin.exp3(rng.normal(size=3) * 0.2), rng.normal(size=3) * 0.05)
        tasks = [
            FramePoseTask(left, target, 1.0, 1.0),
            RelativePoseTask(right, left, target, 1.0, 1.0),
            FrameOrientationTask(torso, pin.exp3(rng.normal(size=3) * 0.2), 1.0),
            ComTask(rng.normal(size=3) * 0.05, 1.0, axes=(0, 1, 2)),
            PostureTask(rng.uniform(robot.lower_rad, robot.upper_rad), 1.0),
        ]
        for task in tasks:
            analytic = task.compute(Kinematics(robot, q)).jacobian
            numeric = _numeric_jacobian(robot, task, q)
            np.testing.assert_allclose(analytic, numeric, atol=2e-6, err_msg=type(task).__name__)


def test_ground_task_heights_and_jacobian():
    robot = nao_adapter(4)
    rng = np.random.default_rng(7)
    q = _random_q(robot, rng)
    task = GroundTask(robot.contact_points["right"], 1.0)
    z, jac = task.heights(Kinematics(robot, q))
    assert z.shape == (8,) and jac.shape == (8, robot.nv)
    for i in range(robot.nv):
        dv = np.zeros(robot.nv)
        dv[i] = 1e-6
        zp, _ = task.heights(Kinematics(robot, pin.integrate(robot.model, q, dv)))
        dv[i] = -1e-6
        zm, _ = task.heights(Kinematics(robot, pin.integrate(robot.model, q, dv)))
        np.testing.assert_allclose(jac[:, i], (zp - zm) / 2e-6, atol=2e-6)
    # rows exist for the points below the ground only
    lifted = q.copy()
    lifted[2] += 10.0
    assert len(task.compute(Kinematics(robot, lifted)).error) == 0


@pytest.mark.parametrize("robot_type", [0, 1, 3, 4])
def test_features_match_mujoco_geoms(robot_type):
    """Pinocchio sole/contact points and CoM against MuJoCo's foot geoms and subtree CoM."""
    robot = nao_adapter(robot_type)
    mj = mujoco_model(robot_type)
    data = mujoco.MjData(mj)
    rng = np.random.default_rng(10 + robot_type)
    corners = np.array([[x, y, -1.0] for x in (-1, 1) for y in (-1, 1)])
    for _ in range(4):
        q = _random_q(robot, rng)
        data.qpos[:] = pin_q_to_mujoco(q, robot_type)
        mujoco.mj_kinematics(mj, data)
        mujoco.mj_comPos(mj, data)
        feats = robot.features(q)
        np.testing.assert_allclose(feats.com_m, data.subtree_com[mj.body("torso").id], atol=1e-9)
        for side, s in (("left", "l"), ("right", "r")):
            bodies = [f"{s}foot"] + ([f"{s}toe"] if robot_type == 4 else [])
            pts = []
            for body in bodies:
                g = mj.geom(f"{body}_geom").id
                R = data.geom_xmat[g].reshape(3, 3)
                pts.append(data.geom_xpos[g] + (corners * mj.geom_size[g]) @ R.T)
            np.testing.assert_allclose(feats.contact_points_m[side], np.vstack(pts), atol=1e-9)
            # the sole frame lies in the sole plane of the foot box, axes of the foot
            g = mj.geom(f"{s}foot_geom").id
            R = data.geom_xmat[g].reshape(3, 3)
            sole = feats.sole_pose[side]
            np.testing.assert_allclose(sole.rotation, R, atol=1e-9)
            local = R.T @ (sole.translation - data.geom_xpos[g])
            assert local[2] == pytest.approx(-mj.geom_size[g][2], abs=1e-9)


def test_sole_centre_is_the_same_on_type_0_and_4():
    q = np.zeros(22)
    q4 = np.zeros(24)
    a = nao_adapter(0).features_in_torso(q).sole_pose["left"].translation
    b = nao_adapter(4).features_in_torso(q4).sole_pose["left"].translation
    np.testing.assert_allclose(a, b, atol=1e-12)
    np.testing.assert_allclose(a, [0.025, 0.055, -0.385], atol=1e-12)  # nao-model-facts §1.1


def test_leg_lengths_follow_the_hetero_table():
    # hip centre to sole centre at the zero pose: vertical 0.27 (+0.03664, +0.0557369) and 0.035 forward
    for t, dz in ((0, 0.0), (1, 0.03664), (3, 0.0557369)):
        assert nao_adapter(t).leg_length_m == pytest.approx(math.hypot(0.27 + dz, 0.035), abs=1e-6)


def test_identity_retarget(kick_trajectory):
    for t in (0, 4):
        traj = kick_trajectory if t == 0 else interpolate(_kick(4), method="linear")
        robot = nao_adapter(t)
        result = retarget(traj, robot, robot)
        np.testing.assert_allclose(result.trajectory.q_rad, traj.q_rad, atol=1e-9)
        r = result.report
        assert r.path_error_max_mm < 1e-6 and r.support_slide_max_mm < 1e-6
        assert r.penetration_max_mm == pytest.approx(r.source_penetration_max_mm, abs=1e-9)
        assert r.limit_violations == 0 and r.speed_violations == 0


def test_support_foot_is_detected(kick_trajectory):
    assert support_world(nao_adapter(0), kick_trajectory.q_rad).support == "left"
    mirrored = interpolate(_kick(side="l"), method="linear")
    assert support_world(nao_adapter(0), mirrored.q_rad).support == "right"


@pytest.mark.parametrize("target_type", [1, 3, 4])
def test_retarget_meets_the_goals(kick_trajectory, target_type):
    source, target = nao_adapter(0), nao_adapter(target_type)
    result = retarget(kick_trajectory, source, target)
    r = result.report
    assert r.source_penetration_max_mm < 1e-3  # the test kick itself stays above the ground
    assert r.path_error_reachable_max_mm <= 5.0
    assert r.support_slide_max_mm <= 2.0 and r.penetration_max_mm <= 1.0
    assert r.limit_violations == 0 and r.speed_violations == 0
    assert r.meets_goals
    q = result.trajectory.q_rad
    lo, hi = limits_rad(target_type)
    assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)
    step = np.abs(np.diff(q, axis=0)).max(axis=0)
    assert np.all(step <= target.max_speed_rad_s * 0.02 + 1e-9)
    # the path really is scaled: the kicking sole's lift grows with the leg
    lift_src = max(p.translation[2] for p in support_world(source, kick_trajectory.q_rad, "left").kick_rel)
    lift_tgt = max(p.translation[2] for p in support_world(target, q, "left").kick_rel)
    assert lift_tgt == pytest.approx(r.scale * lift_src, rel=0.02)
    if target_type == 3:  # and an explicit scale replaces the leg-length ratio
        same = retarget(kick_trajectory, source, target, RetargetConfig(path_scale=1.0))
        lift = max(p.translation[2] for p in support_world(target, same.trajectory.q_rad, "left").kick_rel)
        assert same.report.scale == 1.0 and lift == pytest.approx(lift_src, rel=0.02)


def test_speed_limit_binds_when_the_source_is_too_fast(kick_trajectory):
    """A source sped up 10x cannot be followed: the retarget stays within the limit and says so."""
    from k2p.motion.trajectory import Trajectory

    fast = Trajectory(
        time_s=kick_trajectory.time_s / 10,
        q_rad=kick_trajectory.q_rad,
        joint_names=kick_trajectory.joint_names,
        robot_type=0,
    )
    result = retarget(fast, nao_adapter(0), nao_adapter(0))
    assert result.report.speed_violations == 0
    assert result.report.limited_samples > 0
    assert result.report.path_error_max_mm > 5.0
    step = np.abs(np.diff(result.trajectory.q_rad, axis=0)).max(axis=0)
    assert np.all(step <= nao_adapter(0).max_speed_rad_s * fast.dt_s + 1e-9)


def test_ground_inequality_stops_a_penetrating_path():
    robot = nao_adapter(0)
    q = robot.configuration(np.zeros(22))
    s, k = robot.sole_frame_id["left"], robot.sole_frame_id["right"]
    base = robot.features(q).sole_pose["left"].inverse()
    q = robot.configuration(np.zeros(22), base)
    # ask for the right sole 2 cm below the left one
    rel = pin.SE3(np.eye(3), np.array([0.0, -0.11, -0.02]))
    tasks = (
        FramePoseTask(s, pin.SE3.Identity(), 1000, 300),
        RelativePoseTask(k, s, rel, 200, 10),
        PostureTask(np.zeros(22), 0.3),
        GroundTask(robot.contact_points["right"], 3000.0),
    )
    sol = solve_pose(robot, q, tasks, joint_box(robot, None, None))
    z = robot.features(sol.q).contact_points_m["right"][:, 2]
    assert z.min() > -1e-4 and sol.on_ground
    free = solve_pose(robot, q, tasks[:3], joint_box(robot, None, None))
    assert robot.features(free.q).contact_points_m["right"][:, 2].min() < -0.015


def test_correspondence_sign_and_offset():
    src, tgt = nao_adapter(0), nao_adapter(0)
    links = {n: JointLink(mirror_name(n), -1.0 if n in MIRROR_NEGATED else 1.0) for n in joint_names(0)}
    corr = JointCorrespondence(links)
    q = np.random.default_rng(3).uniform(*limits_rad(0), size=(5, 22))
    twice = corr.map(corr.map(q, src, tgt), src, tgt)
    np.testing.assert_allclose(twice, q)  # mirror twice = identity
    with pytest.raises(ConfigError, match="sign"):
        JointCorrespondence({"hj1": JointLink("hj1", 2.0)})
    with pytest.raises(ConfigError, match="llj7"):
        JointCorrespondence({"llj7": JointLink("llj3")}).check(src, tgt)


def test_config_validation_names_the_choices(kick_trajectory):
    with pytest.raises(ConfigError, match="auto, left, right"):
        RetargetConfig(support_foot="both")
    with pytest.raises(ConfigError, match="kick_position_cost"):
        RetargetConfig(kick_position_cost=-1.0)
    with pytest.raises(ConfigError, match="path_scale"):
        RetargetConfig(path_scale=0.0)
    with pytest.raises(ConfigError, match="nao4"):
        retarget(kick_trajectory, nao_adapter(4), nao_adapter(0))


def test_a_robot_from_an_mjcf_file_with_its_own_joint_names(tmp_path, kick_trajectory):
    """The machinery is general: a model read from a file, joints renamed and reordered, mapped
    by a correspondence table, frames and contact points given by hand."""
    from k2p.motion.retarget import FramePoint, RobotModelAdapter
    from k2p.motion.robot import robot_mjcf

    names = joint_names(0)
    xml = robot_mjcf(0)
    for n in names:
        xml = xml.replace(f'<joint name="{n}"', f'<joint name="x_{n}"')
    path = tmp_path / "renamed.xml"
    path.write_text(xml)
    order = list(reversed(range(len(names))))
    corners = [(x * 0.08, y * 0.04, -0.01) for x in (-1, 1) for y in (-1, 1)]
    lo, hi = limits_rad(0)
    robot = RobotModelAdapter.from_file(
        path,
        joint_names=[f"j{i}" for i in order],
        model_joint={f"j{i}": f"x_{names[i]}" for i in order},
        sole={"left": FramePoint("lfoot", (0.0, 0.0, -0.01)), "right": FramePoint("rfoot", (0.0, 0.0, -0.01))},
        torso_frame="torso",
        contact_points={s: [FramePoint(f"{s[0]}foot", c) for c in corners] for s in ("left", "right")},
        hip_frame={"left": "x_llj1", "right": "x_rlj1"},
        lower_rad=lo[order],
        upper_rad=hi[order],
        max_speed_rad_s=np.full(len(names), 6.1395),
        robot_type=0,  # a Trajectory still needs a Nao type
    )
    assert robot.name == "renamed"
    assert robot.leg_length_m == pytest.approx(nao_adapter(0).leg_length_m)
    corr = JointCorrespondence({f"j{i}": JointLink(names[i]) for i in order})
    result = retarget(kick_trajectory, nao_adapter(0), robot, correspondence=corr)
    assert result.trajectory.joint_names == tuple(f"j{i}" for i in order)
    np.testing.assert_allclose(result.trajectory.q_rad, kick_trajectory.q_rad[:, order], atol=1e-9)
    assert result.report.path_error_max_mm < 1e-6
