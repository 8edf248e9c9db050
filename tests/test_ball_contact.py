"""The server's ball–robot contact rule (motion/world/ball_contact.py): ODE's geometry tests,
its contact-joint impulse, and the effect in the kick world."""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numpy as np
import pytest

from k2p.motion.world.ball import BALL_MASS_KG, BALL_RADIUS_M
from k2p.motion.world.ball_contact import (
    SERVER_SURFACE,
    Surface,
    contact_impulse,
    sphere_box,
    sphere_segment,
    tangent_basis,
)
from k2p.motion.world.config import WorldConfig
from k2p.motion.world.kick_world import KickWorld

HALF = np.array([0.08, 0.04, 0.01])  # the Nao's foot box, half sizes
R = BALL_RADIUS_M


def test_a_centre_inside_the_box_leaves_through_the_nearest_face():
    rot = np.eye(3)
    hit = sphere_box(np.array([0.068, 0.0, 0.007]), R, np.zeros(3), rot, HALF)
    assert hit is not None
    point, normal, depth = hit
    np.testing.assert_allclose(normal, [0, 0, 1])  # 3 mm to the top face, 12 mm to the toe face
    assert depth == pytest.approx(0.003 + R)
    np.testing.assert_allclose(point, [0.068, 0.0, 0.007])


def test_a_pitched_box_pushes_along_its_own_top_normal():
    """A toe pitched 28° down meeting the ball's centre: the ball is pushed up and forward at
    62°, as the server launched UT's t0 kick (its first contact state, recorded)."""
    a = np.radians(28.0)
    rot = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])
    centre = rot @ np.array([0.068, 0.0, 0.007])
    _point, normal, _depth = sphere_box(centre, R, np.zeros(3), rot, HALF)
    assert np.degrees(np.arctan2(normal[2], normal[0])) == pytest.approx(62.0, abs=1e-9)


def test_outside_the_box_the_normal_runs_from_the_nearest_point():
    hit = sphere_box(np.array([0.08 + 0.03, 0.0, 0.0]), R, np.zeros(3), np.eye(3), HALF)
    assert hit is not None
    point, normal, depth = hit
    np.testing.assert_allclose(point, [0.08, 0, 0])
    np.testing.assert_allclose(normal, [1, 0, 0])
    assert depth == pytest.approx(R - 0.03)
    assert sphere_box(np.array([0.08 + R + 1e-6, 0.0, 0.0]), R, np.zeros(3), np.eye(3), HALF) is None


def test_capsule_and_sphere_tests():
    a, b = np.array([0.0, 0.0, -0.05]), np.array([0.0, 0.0, 0.05])
    end = sphere_segment(np.array([0.0, 0.0, 0.05 + 0.05]), R, a, b, 0.02)  # beyond the end: the cap
    assert end is not None
    np.testing.assert_allclose(end[1], [0, 0, 1])
    assert end[2] == pytest.approx(R + 0.02 - 0.05)
    hit = sphere_segment(np.array([0.05, 0.0, 0.0]), R, a, b, 0.02)
    point, normal, depth = hit
    np.testing.assert_allclose(normal, [1, 0, 0])
    assert depth == pytest.approx(R + 0.02 - 0.05)
    assert sphere_segment(np.array([0.07, 0.0, 0.0]), R, a, b, 0.02) is None


def test_tangent_basis_is_orthonormal():
    for n in (np.array([0, 0, 1.0]), np.array([0.6, 0.0, 0.8]), np.array([1.0, 0, 0])):
        rows = tangent_basis(n)
        np.testing.assert_allclose(rows @ rows.T, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(rows[0], n)


def _ball_inv_mass() -> np.ndarray:
    return np.eye(3) / BALL_MASS_KG  # contact at the centre: no lever arm


def test_the_push_out_is_erp_times_depth_per_step_softened_by_cfm():
    """A ball at rest, a still robot of infinite mass: (1/m + CFM/dt)·P = ERP·depth/dt."""
    depth, dt = 0.04, 0.02
    p = contact_impulse(tangent_basis(np.array([0, 0, 1.0])), _ball_inv_mass(), np.zeros(3), depth, SERVER_SURFACE, dt)
    target = SERVER_SURFACE.erp * depth / dt
    assert p[0] == pytest.approx(target / (1 / BALL_MASS_KG + SERVER_SURFACE.cfm / dt))
    assert p[1] == pytest.approx(0.0) and p[2] == pytest.approx(0.0)


def test_a_fast_approach_bounces_at_the_balls_restitution():
    rigid = Surface(erp=0.2, cfm=0.0, slip=0.0)
    v_rel = np.array([0.0, 0.0, -3.0])  # the ball comes in at 3 m/s
    p = contact_impulse(tangent_basis(np.array([0, 0, 1.0])), _ball_inv_mass(), v_rel, 0.001, rigid, 0.02)
    assert v_rel[2] + p[0] / BALL_MASS_KG == pytest.approx(rigid.bounce * 3.0)


def test_friction_is_unbounded_and_slips_by_the_force():
    """μ = ∞: the tangential impulse stops the sliding but for the force-dependent slip,
    v_t' = slip·F_t = slip·P_t/dt."""
    dt = 0.02
    v_rel = np.array([2.0, 0.0, 0.0])
    p = contact_impulse(tangent_basis(np.array([0, 0, 1.0])), _ball_inv_mass(), v_rel, 0.0, SERVER_SURFACE, dt)
    rows = tangent_basis(np.array([0, 0, 1.0]))
    v_after = v_rel + rows.T @ p / BALL_MASS_KG
    impulse_t = rows.T @ p
    np.testing.assert_allclose(v_after[:2], -SERVER_SURFACE.slip * impulse_t[:2] / dt, atol=1e-12)
    soft = SERVER_SURFACE.slip / dt
    assert v_after[0] == pytest.approx(2.0 * soft / (1 / BALL_MASS_KG + soft))  # 0.56 m/s: the ball's slip is large


def _ball_into_shin(world: KickWorld) -> None:
    m, d = world.model, world.data
    mujoco.mj_forward(m, d)
    centre = d.xpos[m.body("rshank").id] + np.array([0.035 + R - 0.01, 0.0, 0.0])  # 1 cm into the shin's front
    world.set_ball(centre, (-2.0, 0.0, 0.0))


@pytest.mark.parametrize("motors", ["hold", "free"])
def test_the_impulse_conserves_momentum_between_ball_and_robot(motors):
    """A ball set into the standing robot's right shin: the robot gains what the ball loses,
    whether its motors hold its joints during the contact or not."""
    world = KickWorld(WorldConfig(ball_contact_motors=motors))
    world.reset(seed=0)
    m, d = world.model, world.data
    _ball_into_shin(world)
    total = m.body_subtreemass[m.body("torso").id]

    def momenta():
        mujoco.mj_forward(m, d)
        mujoco.mj_subtreeVel(m, d)
        robot = d.subtree_linvel[m.body("torso").id] * total
        ball = d.qvel[world._bv : world._bv + 3] * BALL_MASS_KG
        return robot.copy(), ball.copy()

    r0, b0 = momenta()
    contacts = world.ball_contact.apply(d)
    r1, b1 = momenta()
    assert contacts and world.ball_contact.impulses
    np.testing.assert_allclose(b1 - b0, world.ball_contact.impulses[0], atol=1e-9)
    np.testing.assert_allclose(r1 - r0, -(b1 - b0), atol=1e-9)
    assert b1[0] > 0  # pushed back out of the shin


def test_mujoco_pairs_only_in_mujoco_mode():
    server = KickWorld(WorldConfig())
    mj = KickWorld(replace(WorldConfig(), ball_contact="mujoco"))
    assert server.model.npair == 1 and server.ball_contact is not None
    assert mj.model.npair > 1 and mj.ball_contact is None


def test_held_motors_keep_the_joints_and_the_ball_meets_the_whole_robot():
    """With the motors holding (ODE solves the contact with their velocity constraints) the
    impulse leaves every joint's velocity as it was and moves the robot as one body, so the ball
    comes off the shin faster than off a free leg that gives way."""
    exit_speed = {}
    for motors in ("hold", "free"):
        world = KickWorld(WorldConfig(ball_contact_motors=motors))
        world.reset(seed=0)
        _ball_into_shin(world)
        joints = world.data.qvel[world._jv].copy()
        world.ball_contact.apply(world.data)
        if motors == "hold":
            np.testing.assert_array_equal(world.data.qvel[world._jv], joints)
        else:
            assert np.abs(world.data.qvel[world._jv] - joints).max() > 1e-3
        exit_speed[motors] = float(world.data.qvel[world._bv])
    assert exit_speed["hold"] > exit_speed["free"] > 0.0


def test_the_field_holds_a_ball_pressed_into_it_in_the_same_step():
    """A face pushing the ball forward and down (normal 30° below the horizontal, 2 m/s into it)
    while the ball rests on the field: solved alone the ball is driven into the field; solved
    with the field contact (ODE's one LCP) the field pushes back in the same step: the ball keeps
    less than half of that downward speed (the face's unbounded but soft friction holds it against
    sliding up the face) and leaves faster along the field."""
    from k2p.motion.world.ball_contact import FIELD_SURFACE, UP, joint_impulses

    n = np.array([math.cos(math.radians(30)), 0.0, -math.sin(math.radians(30))])
    face = tangent_basis(n)
    field = tangent_basis(UP)
    point_vel = 2.0 * n  # the face's point, into the resting ball (a heavy robot: only the ball moves)
    inv_m = 1.0 / BALL_MASS_KG

    def ball_velocity(with_field: bool) -> np.ndarray:
        rows = np.vstack([face, field]) if with_field else face
        w = inv_m * rows @ rows.T
        v = np.concatenate([face @ -point_vel, field @ np.zeros(3)]) if with_field else face @ -point_vel
        depths = [0.01, 0.0] if with_field else [0.01]
        surfaces = [SERVER_SURFACE, FIELD_SURFACE] if with_field else [SERVER_SURFACE]
        p = joint_impulses(w, v, depths, surfaces, 0.02)
        return inv_m * rows.T @ p

    alone, together = ball_velocity(False), ball_velocity(True)
    assert alone[2] < -0.5  # driven into the field
    assert together[2] > 0.5 * alone[2]
    assert together[0] > alone[0] > 0.0
