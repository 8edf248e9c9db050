"""Issue [I]: RCSSServerMJ's Booster T1 (needs the extra .[rcssmj]; marked ``rcssmj``).

The T1's table against the installed model; the alias table checked by forward kinematics on both
robots; the default kick retargeted (its figures); the PD keyframe player; the official
simulation in-process against k2p's own T1 world on the same trials.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.rcssmj

KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_push_right.kf.toml"


def test_table_is_the_installed_model():
    import mujoco

    from k2p.motion.t1 import table
    from k2p.motion.t1.model import mujoco_robot

    m = mujoco_robot()
    assert m.nu == 3 * len(table.JOINTS) and math.isclose(float(m.body_mass.sum()), 31.614, abs_tol=1e-3)
    for j in table.JOINTS:
        jid = m.joint(j.model_joint).id
        assert tuple(m.jnt_range[jid]) == pytest.approx((j.min_rad, j.max_rad))
        assert tuple(m.jnt_actfrcrange[jid]) == pytest.approx((-j.torque_limit_nm, j.torque_limit_nm))
        sensor = m.sensor(f"q_{j.perceptor}")
        assert sensor.type[0] == mujoco.mjtSensor.mjSENS_JOINTPOS and m.sensor_objid[sensor.id] == jid
        for suffix in ("_tau", "_pos", "_vel"):
            assert m.actuator_trnid[m.actuator(j.name + suffix).id][0] == jid


def test_mujoco_and_pinocchio_agree_on_the_t1():
    import mujoco
    import pinocchio as pin

    from k2p.motion.t1.model import model_qpos_address, mujoco_robot, t1_adapter

    rng = np.random.default_rng(0)
    adapter, m = t1_adapter(), mujoco_robot()
    d = mujoco.MjData(m)
    for _ in range(5):
        q = rng.uniform(adapter.lower_rad, adapter.upper_rad)
        d.qpos[:] = m.qpos0
        d.qpos[:3] = 0.0
        d.qpos[model_qpos_address(m)] = q
        mujoco.mj_kinematics(m, d)
        data = adapter.model.createData()
        pin.framesForwardKinematics(adapter.model, data, adapter.configuration(q))
        for body in ("left_foot_link", "right_foot_link", "H2", "left_hand_link"):
            fid = adapter.model.getFrameId(body, pin.FrameType.BODY)
            assert np.allclose(data.oMf[fid].translation, d.xpos[m.body(body).id], atol=1e-9)


def _rotation_of(adapter, joint: str, q: np.ndarray) -> np.ndarray:
    import pinocchio as pin

    data = adapter.model.createData()
    pin.framesForwardKinematics(adapter.model, data, adapter.configuration(q))
    return data.oMi[adapter.model.getJointId(joint)].rotation


@pytest.mark.parametrize("delta_rad", [0.3, -0.2])
def test_leg_and_head_aliases_turn_the_same_way(delta_rad):
    """One aliased joint moved alone turns its link the same way on both robots (legs, head)."""
    import pinocchio as pin

    from k2p.motion.retarget import nao_adapter
    from k2p.motion.t1 import table
    from k2p.motion.t1.aliases import PARTIAL, T1_FROM_NAO
    from k2p.motion.t1.model import t1_adapter

    t1, nao = t1_adapter(), nao_adapter(0)
    for name, link in T1_FROM_NAO.items():
        if name[1] == "a":  # arms: offset zero poses, checked by direction below
            continue
        qn = np.zeros(len(nao.joint_names))
        qn[nao.joint_names.index(link.source)] = delta_rad
        qt = np.zeros(len(t1.joint_names))
        qt[t1.joint_names.index(name)] = link.sign * delta_rad
        wn = pin.log3(_rotation_of(nao, link.source, qn))
        wt = pin.log3(_rotation_of(t1, table.joint(name).model_joint, qt))
        if name in PARTIAL:  # the hip yaw-pitch: only its yaw component is the T1's hip yaw
            assert wn[2] * wt[2] > 0 and math.isclose(abs(wn[2]), abs(delta_rad) / math.sqrt(2), rel_tol=1e-3)
        else:
            assert np.allclose(wn, wt, atol=1e-6), name


@pytest.mark.parametrize(
    "pose_deg",
    [{"laj1": -90, "raj1": -90}, {"laj1": 0, "raj1": 0}, {"laj1": -90, "laj2": 30, "raj1": -90, "raj2": -30}],
)
def test_arm_aliases_point_the_arm_the_same_way(pose_deg):
    """Upper arm direction (shoulder roll axis point to elbow) within 8° (the Nao's elbow sits 9 mm higher)."""
    import pinocchio as pin

    from k2p.motion.retarget import nao_adapter
    from k2p.motion.t1.aliases import nao_to_t1
    from k2p.motion.t1.model import t1_adapter

    t1, nao = t1_adapter(), nao_adapter(0)
    qn = np.zeros(len(nao.joint_names))
    for k, v in pose_deg.items():
        qn[nao.joint_names.index(k)] = math.radians(v)
    qt = nao_to_t1().map(qn[None], nao, t1)[0]

    def direction(adapter, q, a, b):
        data = adapter.model.createData()
        pin.framesForwardKinematics(adapter.model, data, adapter.configuration(q))
        v = data.oMi[adapter.model.getJointId(b)].translation - data.oMi[adapter.model.getJointId(a)].translation
        return v / np.linalg.norm(v)

    for (na, nb), (ta, tb) in (
        (("laj2", "laj4"), ("Left_Shoulder_Roll", "Left_Elbow_Yaw")),
        (("raj2", "raj4"), ("Right_Shoulder_Roll", "Right_Elbow_Yaw")),
    ):
        cos = float(direction(nao, qn, na, nb) @ direction(t1, qt, ta, tb))
        assert math.degrees(math.acos(min(1.0, cos))) < 8.0


def test_default_kick_retargets_to_the_t1():
    from k2p.motion.formats import load_motion
    from k2p.motion.t1.retarget import retarget_to_t1

    kick = retarget_to_t1(load_motion(KICK))
    r = kick.report
    assert r.meets_goals and r.limit_violations == 0 and r.speed_violations == 0
    assert r.scale == pytest.approx(0.5579 / 0.2723, rel=1e-3)
    assert kick.motion.robot_type == "t1" and len(kick.motion.joint_names) == 23


def test_pd_player_reaches_frame_targets_and_t1_file_round_trips(tmp_path):
    from k2p.motion.formats import load_motion, save_motion
    from k2p.motion.keyframe import Execution, Keyframe, KeyframeMotion
    from k2p.motion.pd_player import PDKeyframePlayer
    from k2p.motion.player import _kinematic_obs
    from k2p.motion.sources import keyframe_source

    motion = KeyframeMotion(
        (Keyframe(0.1, {"rle1": -0.5, "rle4": 1.0}), Keyframe(0.04, {"rle1": -0.7})), "t1", Execution.REACH, "pd"
    )
    assert isinstance(keyframe_source(motion)(), PDKeyframePlayer)
    player = PDKeyframePlayer(motion)
    q0 = np.zeros(23)
    obs = _kinematic_obs(0, q0, q0)
    player.reset(obs)
    actions = [player.act(obs) for _ in range(8)]
    i, k = motion.joint_names.index("rle1"), motion.joint_names.index("rle4")
    assert actions[4].q_target_rad[i] == pytest.approx(-0.5) and actions[4].q_target_rad[k] == pytest.approx(1.0)
    assert actions[0].q_target_rad[i] == pytest.approx(-0.1) and actions[0].joint_velocity_rad_s[i] == pytest.approx(
        -5.0
    )
    assert actions[6].q_target_rad[i] == pytest.approx(-0.7) and not actions[6].done and actions[7].done
    path = tmp_path / "t1.kf.toml"
    save_motion(motion, path, fmt="k2p")
    assert load_motion(path) == motion


def test_official_simulation_and_own_world_agree(tmp_path, monkeypatch):
    """The same kick, the same 4 trials: k2p's T1 world within 10 % of the official simulation
    (rcsssmj SoccerSimulation in-process) in distance, and the same accuracy and falls; the kick
    really kicks (> 3 m) and stands."""
    from k2p.motion.evaluate import evaluate
    from k2p.motion.formats import load_motion
    from k2p.motion.sources import keyframe_source
    from k2p.motion.t1.official import OfficialT1World
    from k2p.motion.t1.retarget import retarget_to_t1
    from k2p.motion.t1.sim import T1WorldConfig
    from k2p.motion.t1.world import T1KickWorld

    monkeypatch.chdir(tmp_path)
    source = keyframe_source(retarget_to_t1(load_motion(KICK)).motion)
    own = evaluate(source, T1WorldConfig(), trials=4, seed=0, make_world=T1KickWorld)
    official = evaluate(source, T1WorldConfig(), trials=4, seed=0, make_world=OfficialT1World)
    assert official.distance_mean_m > 3.0 and official.fall_rate == 0.0 and official.accuracy == 1.0
    assert abs(own.distance_mean_m - official.distance_mean_m) <= 0.1 * official.distance_mean_m
    assert own.accuracy == official.accuracy and own.fall_rate == official.fall_rate
