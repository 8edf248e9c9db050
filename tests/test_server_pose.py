"""Where the server's bodies are (motion/world/server_pose.py): the semi-implicit lead of a joint
and the drift of ODE's joints, checked against their closed forms and in the kick world."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from k2p.motion.evaluate import Protocol, run_trial
from k2p.motion.formats import load_motion
from k2p.motion.player import KeyframePlayer
from k2p.motion.world.config import WorldConfig
from k2p.motion.world.kick_world import KickWorld
from k2p.motion.world.server_pose import ODE_ERP, REST_RAD_S, ServerPose, userdata_size

REPO = Path(__file__).resolve().parents[1]

ARM_M = 0.2  # the pendulum's centre of mass below its hinge
PENDULUM = f"""
<mujoco>
  <size nuserdata="{userdata_size(1)}"/>
  <worldbody>
    <body name="root">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" mass="100"/>
      <body name="bob">
        <joint name="hinge" type="hinge" axis="0 1 0"/>
        <geom type="sphere" size="0.02" pos="0 0 -{ARM_M}" mass="1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


@pytest.fixture
def server(simspark_install):
    """The league's server as a kick world (``simspark_install``: in CI a missing one fails the
    test, elsewhere it skips)."""
    from k2p.motion.simspark import SimSparkWorld

    return SimSparkWorld(WorldConfig())


def _pendulum() -> tuple[mujoco.MjModel, mujoco.MjData, ServerPose]:
    m = mujoco.MjModel.from_xml_string(PENDULUM)
    d = mujoco.MjData(m)
    return m, d, ServerPose(m, m.body("root").id)


def test_a_spinning_body_drifts_outward_to_its_steady_state():
    """A bob on a hinge turning at ω about a still root: every step its anchor comes apart by
    ½ ω² dt² r toward its centre of mass (the centre moves on the tangent, the point on the
    circle), and ERP takes back 20 % per step, so the separation settles at δ / ERP, pointing
    from the hinge to the bob (the body flies outward)."""
    m, d, pose = _pendulum()
    omega = 6.0  # rad/s, about the speed clamp
    d.qvel[6] = omega
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    mujoco.mj_comVel(m, d)
    for _ in range(200):
        pose.advance_drift(d)
    delta = 0.5 * (omega * pose.dt_s) ** 2 * ARM_M
    s = pose.separations_m(d)[0]
    np.testing.assert_allclose(s, [0.0, 0.0, -delta / ODE_ERP], atol=1e-12)
    bob = m.body("bob").id
    np.testing.assert_allclose(pose.offsets_m(d)[bob], s)
    np.testing.assert_allclose(pose.offsets_m(d)[m.body("root").id], 0.0)
    np.testing.assert_allclose(pose.correction_velocity_m_s(s), -ODE_ERP / pose.dt_s * s)


def test_the_lead_is_the_end_velocity_step_minus_the_motion_and_goes_at_rest():
    """ODE moves a joint by its end-of-step velocity for the whole step: a joint that went
    from rest to v in a cycle with a straight ramp (moved v·dt/2) is v·dt/2 ahead, stays so at
    constant speed, and is back at our angle once it rests (a slow joint's lead fades)."""
    m, d, pose = _pendulum()
    v, dt = 6.0, pose.dt_s

    def cycle(dq: float, v_end: float) -> float:
        d.qpos[7] += dq
        d.qvel[6] = v_end
        pose.advance_lead(d)
        return float(pose.leads_rad(d)[0])

    assert cycle(0.0, 0.0) == 0.0  # the first call only remembers the angle
    assert cycle(v * dt / 2, v) == pytest.approx(v * dt / 2)
    assert cycle(v * dt, v) == pytest.approx(v * dt / 2)
    assert cycle(0.0, REST_RAD_S / 2) == pytest.approx((v * dt / 2 + REST_RAD_S / 2 * dt) / 2)
    assert cycle(0.0, 0.0) == 0.0


def test_a_fast_swing_sits_ahead_behind_and_below_in_the_kick_world():
    """Our default (whip) kick's swing at the speed clamp: when the foot meets the ball, the kick hip and
    knee lead by 1–2° (the server measured 1.6–2.1°) and the foot sits 1–2 cm behind and below
    its joints (the server: 1.1 cm behind, 1.5 cm below; docs/fidelity.md)."""
    world = KickWorld(WorldConfig())
    pose = world.ball_contact.pose
    m = world.model
    foot = m.body("rfoot").id
    seen = {}
    apply = world.ball_contact.apply

    def spy(data):
        contacts = apply(data)
        if contacts and not seen:
            seen["lead"] = np.degrees(pose.leads_rad(data).copy())
            seen["offset"] = pose.offsets_m(data)[foot].copy()
        return contacts

    world.ball_contact.apply = spy
    run_trial(world, KeyframePlayer(load_motion(REPO / "keyframes/k2p_kick_right.kf.toml")), (0.0, 0.0), Protocol())
    hinge = {m.joint(int(j)).name: k for k, j in enumerate(pose.joints)}
    for joint in ("rlj3", "rlj4"):
        assert 1.0 < abs(seen["lead"][hinge[joint]]) < 2.5, joint
    dx, _, dz = seen["offset"]
    assert -0.02 < dx < -0.003 and -0.025 < dz < -0.01
    assert math.hypot(dx, dz) < 0.025


@pytest.mark.simspark
def test_the_drift_predicts_the_servers_swinging_foot(server):
    """The default (whip) kick in the server: the drift stepped on the server's own joint angles and their
    cycle-to-cycle velocities puts the kicking foot within 4 mm of where the server has it (3.1 mm
    measured), in every cycle of the swing, where the foot sits up to 2 cm off its joints
    (``scripts/server_leg_drift.py`` prints the same)."""
    seen = {}

    def record(obs, _action) -> None:
        seen[obs.step] = (obs, server.snapshot.robot_parts["rfoot"][:3, 3] - server.spot_field)

    try:
        kick = KeyframePlayer(load_motion(REPO / "keyframes/k2p_kick_right.kf.toml"))
        run_trial(server, kick, (0.0, 0.0), Protocol(), on_cycle=record)
    finally:
        server.close()
    world = KickWorld(WorldConfig())
    m, d, pose = world.model, world.data, world.ball_contact.pose
    foot = m.body("rfoot").id
    steps = sorted(seen)
    gaps, misses = [], []
    for a, b in zip(steps, steps[1:], strict=False):
        world.put_observed(seen[b][0], seen[a][0], seen[b][0])  # after the step a -> b, with its velocities
        pose.advance_drift(d)
        server_off = seen[b][1] - d.xpos[foot]  # the server's foot off its joints' kinematics
        if np.linalg.norm(server_off) > 0.005:
            gaps.append(np.linalg.norm(server_off))
            misses.append(np.linalg.norm(pose.offsets_m(d)[foot] - server_off))
    assert len(gaps) >= 5 and max(gaps) > 0.015
    assert max(misses) < 0.004


@pytest.mark.simspark
def test_the_servers_kicking_toe_is_predicted_to_millimetres_down_to_the_ground(server):
    """The default kick's downswing (cycles 112–116, the hip at up to 6 rad/s): the lowest corner of
    the kicking foot where the ball contact puts the server's foot (lead and drift) is within 5 mm
    of the server's own, and both are within 1 cm of the ground at the bottom, where our joints'
    foot is 8 mm up and the server's 1 mm (measured: misses +1, 0, −2, −4, −4 mm; docs/fidelity.md,
    "Kicking-toe clearance")."""
    from k2p.motion.simspark.frames import box_corners_world
    from k2p.motion.simspark.world import sole_sizes
    from k2p.motion.world.foot_ground import foot_colliders
    from k2p.motion.world.placement import box_corners

    size = sole_sizes(0)["rfoot"]
    theirs = {}

    def record_server(obs, _action) -> None:
        part = server.snapshot.robot_parts["rfoot"]
        theirs[obs.step] = float(box_corners_world(part, size)[:, 2].min()) - float(server.spot_field[2])

    kick = REPO / "keyframes/k2p_kick_right.kf.toml"
    try:
        run_trial(server, KeyframePlayer(load_motion(kick)), (0.0, 0.0), Protocol(), on_cycle=record_server)
    finally:
        server.close()
    world = KickWorld(WorldConfig())
    m, contact = world.model, world.ball_contact
    contact.record_poses(foot_colliders(m))
    foot = m.geom("rfoot_geom").id
    i = int(np.flatnonzero(foot_colliders(m) == foot)[0])
    predicted = {}  # the server's foot after cycle k: the pose the ball contact gives cycle k + 1

    def record_ours(obs, _action) -> None:
        rot = contact.posed_xmat[i].reshape(3, 3)
        predicted[obs.step - 1] = float(box_corners(contact.posed_xpos[i], rot, m.geom_size[foot])[:, 2].min())

    run_trial(world, KeyframePlayer(load_motion(kick)), (0.0, 0.0), Protocol(), on_cycle=record_ours)
    misses = [predicted[k] - theirs[k] for k in range(112, 117)]
    assert max(abs(x) for x in misses) < 0.005, misses
    assert min(theirs[k] for k in range(112, 117)) < 0.01 and min(predicted[k] for k in range(112, 117)) < 0.01
