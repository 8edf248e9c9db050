"""The generated Nao model (types 0-4): MuJoCo and Pinocchio agree, and the model matches the server.

Expected figures come from reference/nao-model-facts.md (§1.1, §1.2, §2.2, §2.3), written out
here independently of motion/robot/nao_tables.py. Run with ``-s`` to see the measured FK
disagreement per type.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from k2p.motion import joints as J
from k2p.motion.errors import ConfigError
from k2p.motion.robot import (
    HETERO,
    body_positions_mujoco,
    body_positions_pin,
    body_rotations_mujoco,
    body_rotations_pin,
    com_mujoco,
    com_pin,
    mujoco_model,
    mujoco_qpos_address,
    mujoco_qpos_to_pin,
    pin_q_index,
    pin_q_to_mujoco,
    pinocchio_model,
    robot_mjcf,
    robot_spec,
    ss_to_ours,
    standing_qpos,
)

TYPES = (0, 1, 2, 3, 4)
SIDES = ("l", "r")


def random_qpos(robot_type: int, rng: np.random.Generator) -> np.ndarray:
    """A random free-flyer pose and random hinge angles within the server's ranges."""
    model = mujoco_model(robot_type)
    qpos = np.zeros(model.nq)
    qpos[:3] = rng.uniform(-2.0, 2.0, 3)
    quat = rng.normal(size=4)
    qpos[3:7] = quat / np.linalg.norm(quat)
    adr = mujoco_qpos_address(robot_type)
    for j in J.joint_table(robot_type):
        qpos[adr[j.name]] = rng.uniform(j.min_rad, j.max_rad)
    return qpos


# ---------------------------------------------------------------- MuJoCo vs Pinocchio


@pytest.mark.parametrize("robot_type", TYPES)
def test_forward_kinematics_agree(robot_type):
    mj, pm = mujoco_model(robot_type), pinocchio_model(robot_type)
    rng = np.random.default_rng(1000 + robot_type)
    worst_pos = worst_rot = worst_com = 0.0
    for _ in range(100):
        qpos = random_qpos(robot_type, rng)
        q = mujoco_qpos_to_pin(qpos)
        pos_mj, pos_pin = body_positions_mujoco(mj, qpos), body_positions_pin(pm, q)
        rot_mj, rot_pin = body_rotations_mujoco(mj, qpos), body_rotations_pin(pm, q)
        assert set(pos_mj) == set(pos_pin) == set(robot_spec(robot_type).body_names)
        worst_pos = max(worst_pos, max(np.abs(pos_mj[n] - pos_pin[n]).max() for n in pos_mj))
        worst_rot = max(worst_rot, max(np.abs(rot_mj[n] - rot_pin[n]).max() for n in rot_mj))
        worst_com = max(worst_com, np.abs(com_mujoco(mj, qpos) - com_pin(pm, q)).max())
    print(
        f"\ntype {robot_type}: max |FK MuJoCo - Pinocchio| over 100 configs: body position "
        f"{worst_pos:.2e} m, rotation entry {worst_rot:.2e}, CoM {worst_com:.2e} m"
    )
    assert worst_pos < 1e-6 and worst_com < 1e-6 and worst_rot < 1e-9


@pytest.mark.parametrize("robot_type", TYPES)
def test_dynamics_agree(robot_type):
    """Same inertias in both engines: hinge block of the mass matrix and gravity torques."""
    mj, pm = mujoco_model(robot_type), pinocchio_model(robot_type)
    data, pdata = mujoco.MjData(mj), pm.createData()
    names = J.joint_names(robot_type)
    dof_mj = np.array([mj.jnt_dofadr[mj.joint(n).id] for n in names])
    dof_pin = np.array([pm.idx_vs[pm.getJointId(n)] for n in names])
    rng = np.random.default_rng(2000 + robot_type)
    for _ in range(10):
        qpos = random_qpos(robot_type, rng)
        data.qpos[:] = qpos
        mujoco.mj_forward(mj, data)
        m_mj = np.zeros((mj.nv, mj.nv))
        mujoco.mj_fullM(mj, m_mj, data.qM)
        q = mujoco_qpos_to_pin(qpos)
        m_pin = pin.crba(pm, pdata, q)
        m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
        g_pin = pin.rnea(pm, pdata, q, np.zeros(pm.nv), np.zeros(pm.nv))
        np.testing.assert_allclose(m_mj[np.ix_(dof_mj, dof_mj)], m_pin[np.ix_(dof_pin, dof_pin)], atol=1e-12)
        np.testing.assert_allclose(data.qfrc_bias[dof_mj], g_pin[dof_pin], atol=1e-10)
        assert np.abs(g_pin[dof_pin]).max() > 0.1  # gravity does load the hinges


def test_fk_is_not_trivially_equal():
    """The comparison above can fail: a wrong hinge order moves the bodies by centimetres."""
    mj, pm = mujoco_model(0), pinocchio_model(0)
    qpos = random_qpos(0, np.random.default_rng(5))
    q = mujoco_qpos_to_pin(qpos)
    q[7:] = q[7:][::-1]  # hinges by position in the wrong order
    a, b = body_positions_mujoco(mj, qpos), body_positions_pin(pm, q)
    assert max(np.abs(a[n] - b[n]).max() for n in a) > 1e-2


def test_quaternion_layouts():
    qpos = standing_qpos(0)
    yaw = 0.7
    qpos[3:7] = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]  # MuJoCo: w x y z
    q = mujoco_qpos_to_pin(qpos)
    np.testing.assert_allclose(q[3:7], [0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)])
    pm = pinocchio_model(0)
    data = pm.createData()
    pin.forwardKinematics(pm, data, q)
    expected = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]])
    np.testing.assert_allclose(data.oMi[1].rotation, expected, atol=1e-12)
    np.testing.assert_allclose(pin_q_to_mujoco(q), qpos)
    batch = np.stack([random_qpos(4, np.random.default_rng(s)) for s in range(3)])
    np.testing.assert_allclose(pin_q_to_mujoco(mujoco_qpos_to_pin(batch)), batch)
    with pytest.raises(ConfigError):
        mujoco_qpos_to_pin(np.zeros(10))


@pytest.mark.parametrize("robot_type", (0, 4))
def test_joint_maps_by_name(robot_type):
    pm, mj = pinocchio_model(robot_type), mujoco_model(robot_type)
    pq, mq = pin_q_index(robot_type), mujoco_qpos_address(robot_type)
    assert set(pq) == set(mq) == set(J.joint_names(robot_type))
    for name in J.joint_names(robot_type):
        assert pm.idx_qs[pm.getJointId(name)] == pq[name]
        assert mj.jnt_qposadr[mj.joint(name).id] == mq[name]
    assert sorted(pq.values()) == list(range(7, pm.nq))


def test_pinocchio_model_is_a_copy():
    a = pinocchio_model(0)
    a.inertias[2] = pin.Inertia.Zero()
    a.lowerPositionLimit[:] = 0
    b = pinocchio_model(0)
    assert b.inertias[2].mass == pytest.approx(0.05)
    assert b.lowerPositionLimit[7] < 0


def test_pinocchio_free_flyer_and_limits():
    pm = pinocchio_model(0)
    assert pm.names[1] == "root" and pm.joints[1].shortname() == "JointModelFreeFlyer"
    assert pm.nq == 29 and pm.nv == 28 and pinocchio_model(4).nq == 31
    assert np.all(pm.upperPositionLimit[:3] > 1e300)  # the parser's +-1.01 is undone
    assert np.all(pm.velocityLimit[6:] == pytest.approx(J.MAX_SPEED_RAD_S))
    pin2 = pinocchio_model(2)
    v = pin2.velocityLimit
    assert v[pin2.idx_vs[pin2.getJointId("llj5")]] == pytest.approx(8.80667)
    assert v[pin2.idx_vs[pin2.getJointId("rlj6")]] == pytest.approx(3.47234)


# ---------------------------------------------------------------- mass, heights, CoM


@pytest.mark.parametrize("robot_type", TYPES)
def test_total_mass(robot_type):
    mj, pm = mujoco_model(robot_type), pinocchio_model(robot_type)
    assert mj.body_mass.sum() == pytest.approx(4.6071, abs=1e-4)
    assert sum(i.mass for i in pm.inertias) == pytest.approx(4.6071, abs=1e-4)
    assert robot_spec(robot_type).total_mass_kg == pytest.approx(4.6071, abs=1e-4)


def _lowest_collider_point(model: mujoco.MjModel, data: mujoco.MjData) -> float:
    lowest = math.inf
    for g in range(model.ngeom):
        if model.geom_contype[g] == 0 and model.geom_conaffinity[g] == 0:
            continue
        size, kind = model.geom_size[g], model.geom_type[g]
        if kind == mujoco.mjtGeom.mjGEOM_BOX:
            corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * size
            z = (data.geom_xpos[g] + corners @ data.geom_xmat[g].reshape(3, 3).T)[:, 2].min()
        elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            z = data.geom_xpos[g][2] - size[0]
        else:  # capsule along its local z
            axis = data.geom_xmat[g].reshape(3, 3)[:, 2]
            z = data.geom_xpos[g][2] - abs(axis[2]) * size[1] - size[0]
        lowest = min(lowest, z)
    return lowest


@pytest.mark.parametrize("robot_type,height", [(0, 0.385), (1, 0.42164), (2, 0.385), (3, 0.44074), (4, 0.385)])
def test_torso_height_above_sole(robot_type, height):
    mj = mujoco_model(robot_type)
    data = mujoco.MjData(mj)
    mujoco.mj_kinematics(mj, data)  # qpos0: the zero pose, torso at the MJCF's pos
    torso_z = data.xpos[mj.body("torso").id][2]
    sole_z = _lowest_collider_point(mj, data)
    assert torso_z - sole_z == pytest.approx(height, abs=1e-4)
    assert sole_z == pytest.approx(0.0, abs=1e-9)  # standing on z = 0


def test_type0_com_at_zero_pose():
    mj = mujoco_model(0)
    qpos = standing_qpos(0)
    com = com_mujoco(mj, qpos) - qpos[:3]
    np.testing.assert_allclose(com, [0.0163, 0.0, -0.0788], atol=1e-4)
    com_p = com_pin(pinocchio_model(0), mujoco_qpos_to_pin(qpos)) - qpos[:3]
    np.testing.assert_allclose(com_p, com, atol=1e-12)


# ---------------------------------------------------------------- joints


@pytest.mark.parametrize("robot_type", TYPES)
def test_joint_ranges_equal_the_joint_table(robot_type):
    mj, pm = mujoco_model(robot_type), pinocchio_model(robot_type)
    hinges = [i for i in range(mj.njnt) if mj.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE]
    assert len(hinges) == (24 if robot_type == 4 else 22)
    free = [i for i in range(mj.njnt) if mj.jnt_type[i] == mujoco.mjtJoint.mjJNT_FREE]
    assert [mj.joint(i).name for i in free] == ["root"]
    for info in J.joint_table(robot_type):
        jid = mj.joint(info.name).id
        assert mj.jnt_limited[jid]
        np.testing.assert_allclose(mj.jnt_range[jid], [info.min_rad, info.max_rad], atol=1e-12)
        iq = pm.idx_qs[pm.getJointId(info.name)]
        assert pm.lowerPositionLimit[iq] == pytest.approx(info.min_rad, abs=1e-12)
        assert pm.upperPositionLimit[iq] == pytest.approx(info.max_rad, abs=1e-12)


def test_asymmetric_ranges_as_in_the_server():
    """nao-model-facts.md §1.2, degrees, right then left."""
    mj = mujoco_model(4)
    expected = {
        "raj2": (-95, 1),
        "laj2": (-1, 95),
        "raj4": (-1, 90),
        "laj4": (-90, 1),
        "rlj2": (-45, 25),
        "llj2": (-25, 45),
        "rlj6": (-25, 45),
        "llj6": (-45, 25),
        "llj3": (-25, 100),
        "rlj4": (-130, 1),
        "llj5": (-45, 75),
        "llj1": (-90, 1),
        "hj1": (-120, 120),
        "hj2": (-45, 45),
        "llj7": (-1, 70),
        "rlj7": (-1, 70),
    }
    for name, deg in expected.items():
        np.testing.assert_allclose(np.degrees(mj.jnt_range[mj.joint(name).id]), deg, atol=1e-9)


@pytest.mark.parametrize("robot_type", (0, 4))
def test_axes_in_our_frame(robot_type):
    """The RSG axes (SimSpark frame) converted: X_ss -> -y, Y_ss -> x, Z_ss -> z (§1.2 x-fwd column)."""
    mj = mujoco_model(robot_type)
    s = 1 / math.sqrt(2)
    expected = {"hj1": (0, 0, 1), "hj2": (0, -1, 0), "rlj1": (0, s, s), "llj1": (0, s, -s)}
    for side in SIDES:
        expected |= {
            f"{side}aj1": (0, -1, 0),
            f"{side}aj2": (0, 0, 1),
            f"{side}aj3": (1, 0, 0),
            f"{side}aj4": (0, 0, 1),
            f"{side}lj2": (1, 0, 0),
            f"{side}lj3": (0, -1, 0),
            f"{side}lj4": (0, -1, 0),
            f"{side}lj5": (0, -1, 0),
            f"{side}lj6": (1, 0, 0),
        }
        if robot_type == 4:
            expected[f"{side}lj7"] = (0, -1, 0)
    assert len(expected) == len(J.joint_names(robot_type))
    for name, axis in expected.items():
        np.testing.assert_allclose(mj.jnt_axis[mj.joint(name).id], axis, atol=1e-12)
    assert ss_to_ours((1.0, 0.0, 0.0)) == (0.0, -1.0, 0.0)
    assert ss_to_ours((0.0, 1.0, 0.0)) == (1.0, 0.0, 0.0)


# ---------------------------------------------------------------- axis signs


def _pose(robot_type: int = 0, **angles: float) -> tuple[dict, dict]:
    """Body positions and rotations in the torso frame (torso upright at the origin)."""
    mj = mujoco_model(robot_type)
    qpos = np.zeros(mj.nq)
    qpos[3] = 1.0
    adr = mujoco_qpos_address(robot_type)
    for name, value in angles.items():
        qpos[adr[name]] = value
    return body_positions_mujoco(mj, qpos), body_rotations_mujoco(mj, qpos)


def test_hip_pitch_positive_swings_the_leg_forward():
    zero, _ = _pose()
    for side in SIDES:
        p, _ = _pose(**{f"{side}lj3": 0.5})
        hip = zero[f"{side}hip2"]
        assert p[f"{side}foot"][0] - hip[0] > zero[f"{side}foot"][0] - hip[0] + 0.1
        assert p[f"{side}foot"][2] > zero[f"{side}foot"][2]


def test_knee_negative_bends_it():
    zero, _ = _pose()
    for side in SIDES:
        p, _ = _pose(**{f"{side}lj4": -0.8})
        assert p[f"{side}ankle"][0] < zero[f"{side}ankle"][0] - 0.05  # the lower leg folds back
        assert p[f"{side}ankle"][2] > zero[f"{side}ankle"][2]
        assert np.allclose(p[f"{side}thigh"], zero[f"{side}thigh"])
    # MAN's stance llj3 +19.7, llj4 -41.0, llj5 +20.3 (deg): knee forward, sole about flat, torso lower.
    a = dict(llj3=math.radians(19.7), llj4=math.radians(-41.0), llj5=math.radians(20.3))
    p, r = _pose(**a)
    assert p["lshank"][0] > zero["lshank"][0]
    assert p["lfoot"][2] > zero["lfoot"][2] + 0.01
    np.testing.assert_allclose(r["lfoot"], np.eye(3), atol=0.02)


def test_ankle_pitch_positive_lifts_the_toes():
    for side in SIDES:
        for robot_type in (0, 4):
            zero_p, zero_r = _pose(robot_type)
            p, r = _pose(robot_type, **{f"{side}lj5": 0.4})
            foot = f"{side}foot"
            tip = [0.06, 0, 0]
            heel = [-0.06, 0, 0]
            assert (p[foot] + r[foot] @ tip)[2] > (zero_p[foot] + zero_r[foot] @ tip)[2] + 0.02
            assert (p[foot] + r[foot] @ heel)[2] < (zero_p[foot] + zero_r[foot] @ heel)[2]


def test_toe_pitch_positive_lifts_the_toe():
    zero, _ = _pose(4)
    for side in SIDES:
        p, _ = _pose(4, **{f"{side}lj7": 0.6})
        assert p[f"{side}toe"][2] > zero[f"{side}toe"][2] + 0.005
        assert np.allclose(p[f"{side}foot"], zero[f"{side}foot"])


def test_shoulder_pitch_positive_raises_the_arm():
    """Zero pose: arms straight forward; aj1 = -90 deg puts them down (FCP pose 'Zero', §6.2)."""
    zero, _ = _pose()
    for side in SIDES:
        sh = zero[f"{side}shoulder"]
        assert zero[f"{side}lowerarm"][0] > sh[0] + 0.1  # forward at zero
        up, _ = _pose(**{f"{side}aj1": 0.5})
        assert up[f"{side}lowerarm"][2] > zero[f"{side}lowerarm"][2] + 0.05
        down, _ = _pose(**{f"{side}aj1": -math.pi / 2})
        assert down[f"{side}lowerarm"][2] < sh[2] - 0.12
        assert abs(down[f"{side}lowerarm"][0] - sh[0]) < 0.02


def test_hip_roll_and_shoulder_yaw_open_outwards_within_the_range():
    """§1.2: the side whose range reaches 45 (hip roll) / 95 (shoulder yaw) degrees swings out."""
    zero, _ = _pose()
    p, _ = _pose(llj2=0.3, rlj2=-0.3, laj2=0.5, raj2=-0.5)
    assert p["lfoot"][1] > zero["lfoot"][1] + 0.05 and p["rfoot"][1] < zero["rfoot"][1] - 0.05
    assert p["llowerarm"][1] > zero["llowerarm"][1] + 0.05
    assert p["rlowerarm"][1] < zero["rlowerarm"][1] - 0.05
    # Elbow (aj4): the 90-degree side of the range bends the forearm inwards.
    p, _ = _pose(raj4=1.0, laj4=-1.0)
    assert p["rlowerarm"][1] > zero["rlowerarm"][1] + 0.02
    assert p["llowerarm"][1] < zero["llowerarm"][1] - 0.02


def test_neck_pitch_positive_looks_up():
    """Real HeadPitch (positive = down) is -hj2 (§6.1); the head centre sits 5 mm above the axis."""
    zero, _ = _pose()
    _, r = _pose(hj2=0.5)
    assert (r["head"] @ [1, 0, 0])[2] > 0.4  # the head's forward axis points up
    assert _pose(hj2=0.5)[0]["head"][0] < zero["head"][0]


@pytest.mark.parametrize("robot_type", (0, 3, 4))
def test_left_right_mirror(robot_type):
    """Mirrored angles (UT's toReflectAngle, §6.2) give mirrored bodies (y -> -y)."""
    rng = np.random.default_rng(7)
    names = J.joint_names(robot_type)
    for _ in range(10):
        left = {
            n: rng.uniform(J.joint_info(robot_type, n).min_rad, J.joint_info(robot_type, n).max_rad)
            for n in names
            if n[0] == "l"
        }
        angles = dict(left)
        for n, v in left.items():
            m = J.mirror_name(n)
            angles[m] = -v if m in J.MIRROR_NEGATED else v
        p, _ = _pose(robot_type, **angles)
        for name, pos in p.items():
            if name[0] in "lr":
                other = p[("r" if name[0] == "l" else "l") + name[1:]]
                np.testing.assert_allclose(pos, other * [1, -1, 1], atol=1e-12)


# ---------------------------------------------------------------- geometry per type


@pytest.mark.parametrize("robot_type", TYPES)
def test_hetero_lengths(robot_type):
    """§2.2 derived lengths, measured between MuJoCo joint anchors at the zero pose."""
    hip_knee = {0: 0.120, 1: 0.13832, 2: 0.120, 3: 0.147868424, 4: 0.120}[robot_type]
    knee_ankle = {0: 0.100, 1: 0.11832, 2: 0.100, 3: 0.127868424, 4: 0.100}[robot_type]
    sh_elbow = {0: 0.090, 1: 0.12664, 2: 0.090, 3: 0.145736848, 4: 0.090}[robot_type]
    hip_y = {0: 0.055, 1: 0.055, 2: 0.055, 3: 0.072954143, 4: 0.055}[robot_type]
    mj = mujoco_model(robot_type)
    data = mujoco.MjData(mj)
    mujoco.mj_kinematics(mj, data)
    a = {mj.joint(i).name: data.xanchor[i].copy() for i in range(mj.njnt)}
    for s, sign in (("l", 1), ("r", -1)):
        np.testing.assert_allclose(a[f"{s}lj4"] - a[f"{s}lj3"], [0.005, 0, -hip_knee], atol=1e-9)
        np.testing.assert_allclose(a[f"{s}lj5"] - a[f"{s}lj4"], [0, 0, -knee_ankle], atol=1e-9)
        np.testing.assert_allclose(a[f"{s}aj3"] - a[f"{s}aj1"], [sh_elbow, 0, 0.009], atol=1e-9)
        np.testing.assert_allclose(a[f"{s}lj1"], a[f"{s}lj2"], atol=1e-12)  # hip axes intersect
        np.testing.assert_allclose(a[f"{s}lj1"], a[f"{s}lj3"], atol=1e-12)
        np.testing.assert_allclose(a[f"{s}aj1"], a[f"{s}aj2"], atol=1e-12)
        np.testing.assert_allclose(a[f"{s}aj3"], a[f"{s}aj4"], atol=1e-12)
        assert a[f"{s}lj1"][1] == pytest.approx(sign * hip_y, abs=1e-9)
        assert a[f"{s}lj1"][0] - data.xpos[1][0] == pytest.approx(-0.01, abs=1e-9)
        assert a[f"{s}lj5"][2] == pytest.approx(0.05, abs=1e-9)  # ankle pitch axis 5 cm above the sole
        assert a[f"{s}lj6"][2] - a[f"{s}lj5"][2] == pytest.approx(-0.005, abs=1e-9)  # RSG §7.5
    assert HETERO[robot_type].use_toe == (robot_type == 4)


def test_type4_toe_geometry():
    """§2.3: foot 0.08 x 0.124482344 x 0.02 (0.177801 kg), toe 0.08 x 0.035517656 x 0.01 (0.022199 kg)."""
    mj = mujoco_model(4)
    data = mujoco.MjData(mj)
    mujoco.mj_kinematics(mj, data)
    torso = data.xpos[mj.body("torso").id]
    for s, sign in (("l", 1), ("r", -1)):
        foot, toe = mj.geom(f"{s}foot_geom"), mj.geom(f"{s}toe_geom")
        np.testing.assert_allclose(foot.size * 2, [0.124482344, 0.08, 0.02], atol=1e-12)
        np.testing.assert_allclose(toe.size * 2, [0.035517656, 0.08, 0.01], atol=1e-12)
        assert mj.body(f"{s}foot").mass[0] == pytest.approx(0.177801, abs=1e-6)
        assert mj.body(f"{s}toe").mass[0] == pytest.approx(0.022199, abs=1e-6)
        ankle = data.xpos[mj.body(f"{s}ankle").id]
        fp, tp = data.geom_xpos[foot.id], data.geom_xpos[toe.id]
        assert fp[0] - foot.size[0] - ankle[0] == pytest.approx(-0.05, abs=1e-9)  # heel
        assert fp[0] + foot.size[0] == pytest.approx(tp[0] - toe.size[0], abs=1e-9)  # flush
        assert tp[0] + toe.size[0] - ankle[0] == pytest.approx(0.11, abs=1e-9)  # toe tip
        assert fp[2] - foot.size[2] == pytest.approx(0.0, abs=1e-9)  # both soles on the ground
        assert tp[2] - toe.size[2] == pytest.approx(0.0, abs=1e-9)
        anchor = data.xanchor[mj.joint(f"{s}lj7").id] - torso
        np.testing.assert_allclose(anchor, [0.069482, sign * 0.055, -0.385], atol=1e-6)
    assert len(J.joint_names(4)) == 24
    assert "ltoe" not in robot_spec(0).body_names


def test_inertia_is_the_uniform_solid():
    """§1.1 / §2.3 inertia columns (SimSpark axes Ixx, Iyy, Izz; ours is (Iyy, Ixx, Izz))."""
    facts_ss = {
        0: {
            "torso": (4.300e-3, 4.300e-3, 2.029e-3),
            "neck": (4.50e-5, 4.50e-5, 5.4e-6),
            "head": (5.915e-4,) * 3,
            "rupperarm": (1.250e-4, 1.063e-4, 1.413e-4),
            "rlowerarm": (2.433e-4, 8.33e-5, 2.433e-4),
            "rthigh": (5.615e-4, 5.615e-4, 2.246e-4),
            "rshank": (3.188e-4, 3.469e-4, 2.119e-4),
            "lfoot": (4.333e-4, 1.133e-4, 5.333e-4),
            "lshoulder": (2.8e-6,) * 3,
        },
        4: {"lfoot": (2.355e-4, 1.008e-4, 3.244e-4), "rtoe": (2.52e-6, 1.202e-5, 1.417e-5)},
    }
    for robot_type, rows in facts_ss.items():
        mj, pm = mujoco_model(robot_type), pinocchio_model(robot_type)
        for body, (ixx, iyy, izz) in rows.items():
            np.testing.assert_allclose(mj.body(body).inertia, [iyy, ixx, izz], rtol=2e-3)
            inertia = pm.inertias[pm.frames[pm.getFrameId(body)].parentJoint].inertia
            np.testing.assert_allclose(np.diag(inertia), [iyy, ixx, izz], rtol=2e-3)
            np.testing.assert_allclose(mj.body(body).ipos, 0.0, atol=1e-15)  # CoM at the centre


# ---------------------------------------------------------------- MJCF shape


@pytest.mark.parametrize("robot_type", TYPES)
def test_mjcf_names_and_colliders(robot_type):
    xml = robot_mjcf(robot_type)
    assert '<compiler angle="radian"' in xml
    spec = mujoco.MjSpec.from_string(xml)
    assert not spec.actuators and spec.worldbody.first_geom() is None  # robot only, no floor
    mj = spec.compile()
    colliders = {"torso", "neck", "head", "upperarm", "lowerarm", "thigh", "shank", "foot", "toe"}
    for b in robot_spec(robot_type).bodies:
        base = b.name if b.name in ("torso", "neck", "head") else b.name[1:]
        gid = mj.body(b.name).geomadr[0]
        if base in colliders:
            assert mj.geom(gid).name == f"{b.name}_geom"
            assert (mj.geom_contype[gid], mj.geom_conaffinity[gid]) == (1, 0)
        else:
            assert (mj.geom_contype[gid], mj.geom_conaffinity[gid]) == (0, 0)
    n_coll = sum(1 for g in range(mj.ngeom) if mj.geom_contype[g])
    assert n_coll == (15 if robot_type == 4 else 13)  # 3 + 2 x 5 (+ 2 toes)
    assert mj.body("torso").pos[2] == pytest.approx(robot_spec(robot_type).torso_height_m)


def test_robot_stands_on_a_floor():
    """With a floor added through MjSpec the soles (and toes) touch it and nothing else does."""
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[5, 5, 0.1])
    spec.worldbody.add_frame().attach_body(mujoco.MjSpec.from_string(robot_mjcf(4)).body("torso"), "", "")
    mj = spec.compile()
    data = mujoco.MjData(mj)
    data.qpos[2] -= 0.001
    mujoco.mj_forward(mj, data)
    touching = {mj.geom(c.geom2).name for c in data.contact[: data.ncon]}
    assert touching == {"lfoot_geom", "rfoot_geom", "ltoe_geom", "rtoe_geom"}


def test_bad_type_is_a_config_error():
    with pytest.raises(ConfigError, match="valid: 0, 1, 2, 3, 4"):
        robot_mjcf(5)
    with pytest.raises(ConfigError):
        pinocchio_model(-1)


def test_speed_tables_agree():
    for t in TYPES:
        speeds = dict(zip(J.joint_names(t), J.max_speed_rad_s(t), strict=True))
        assert speeds["llj5"] == pytest.approx(HETERO[t].lj5_max_abs_speed_rad_s, abs=1e-4)
        assert speeds["rlj6"] == pytest.approx(HETERO[t].lj6_max_abs_speed_rad_s, abs=1e-4)
        assert robot_spec(t).joint("llj5").max_speed_rad_s == speeds["llj5"]
