"""What would SimSpark's ODE contact do with our kicking foot? A ball-only ODE emulation.

SimSpark takes ONE ``dWorldStep`` of h = 0.02 s per cycle and resolves the foot–ball and
ball–field contacts at the velocity level: per contact a normal row with soft ERP/CFM and the
bounce rule (target separating speed = bounce · incoming speed above bounce_vel), and, since
μ = ∞, two unbounded friction rows softened only by force-dependent slip (FDS: CFM = slip).
This script re-implements that step for the ball alone (nao-model-facts §1.4, §3; the ODE
contact joint's equations), drives it with the right foot's motion recorded in our MuJoCo world
(UT's kick, ball parked out of the way, so the foot is kinematic: the 26 g ball does not slow
it), and lets the ball fly and roll with SimSpark's drag (ball.rsg: −0.01·v, −5e-5·ω).

    .venv/bin/python scripts/simspark_contact_emulation.py            # checks + kicks, ~10 s
    .venv/bin/python scripts/simspark_contact_emulation.py --trials 20 --team-spot --no-checks

Printed: (1) checks of the emulated ball against SimSpark facts — the rolling deceleration FC
Portugal fitted in SimSpark (a = −0.01·v·|v| − 1.0·v) and the bounce (0.8 above 0.8 m/s);
(2) the UT kick's launch speed, elevation and final distance with the ODE step at h = 0.02 s
(SimSpark), at h = 0.005 s (same contact, our time resolution), and with contact variants.
Approximations: the foot is kinematic (its recorded motion, not pushed back by the ball); only
the kicking foot's box collides with the ball; the field is the plane z = 0.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from team_kick_sweep import VARIANTS, ball_gap_for_spot, kicks, load_ut_kick

from k2p.motion.evaluate import trial_ball_offset
from k2p.motion.player import KeyframePlayer
from k2p.motion.world import WorldConfig
from k2p.motion.world.ball import BALL_MASS_KG, BALL_RADIUS_M
from k2p.motion.world.kick_world import KickWorld

G = np.array([0.0, 0.0, -9.81])
M = BALL_MASS_KG
R = BALL_RADIUS_M
INERTIA = 0.4 * M * R * R
SURFACE_LAYER_M = 0.001  # spark.rb: contact surface layer (ODE min_depth)


@dataclass(frozen=True)
class Surface:
    """One contact type's ODE surface parameters (after SimSpark's mixing rule)."""

    erp: float
    cfm: float
    slip: float
    bounce: float
    bounce_vel: float


# nao-model-facts §1.4 "Resulting pairs [derived]"
FOOT_BALL = Surface(erp=0.55, cfm=0.02505, slip=0.3025, bounce=0.8, bounce_vel=0.8)
BALL_FIELD = Surface(erp=0.35, cfm=0.05, slip=0.3025, bounce=0.8, bounce_vel=0.8)
LIN_DRAG = 0.01
ANG_DRAG = 5e-5


@dataclass
class Ball:
    x: np.ndarray
    v: np.ndarray
    w: np.ndarray


@dataclass(frozen=True)
class FootSample:
    t: float
    pos: np.ndarray
    rot: np.ndarray
    half: np.ndarray
    v: np.ndarray
    w: np.ndarray


def sphere_box(center: np.ndarray, foot: FootSample) -> tuple[np.ndarray, np.ndarray, float] | None:
    """ODE's dCollideSphereBox, one contact: (point, normal pushing the ball out, depth)."""
    local = foot.rot.T @ (center - foot.pos)
    clamped = np.clip(local, -foot.half, foot.half)
    inside = bool(np.all(np.abs(local) <= foot.half))
    if not inside:
        d = local - clamped
        dist = float(np.linalg.norm(d))
        if dist >= R:
            return None
        n_local = d / dist
        point_local = clamped
        depth = R - dist
    else:  # centre inside the box: push out through the nearest face
        gaps = foot.half - np.abs(local)
        axis = int(np.argmin(gaps))
        n_local = np.zeros(3)
        n_local[axis] = 1.0 if local[axis] >= 0 else -1.0
        point_local = local.copy()
        point_local[axis] = n_local[axis] * foot.half[axis]
        depth = R + float(gaps[axis])
    return foot.pos + foot.rot @ point_local, foot.rot @ n_local, depth


def _tangents(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(n, a)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def ode_step(
    ball: Ball,
    h: float,
    foot0: FootSample | None,
    foot1: FootSample | None,
    foot_surface: Surface = FOOT_BALL,
    field_surface: Surface = BALL_FIELD,
) -> bool:
    """One dWorldStep for the ball: contacts found at the step start, velocities solved with
    the contact rows, then x += h·v_new. Returns whether the foot touched the ball."""
    rows_j, rows_c, rows_cfm, rows_known, normal = [], [], [], [], []
    contacts = []
    if ball.x[2] < R:  # field plane
        contacts.append(
            (
                ball.x - np.array([0.0, 0.0, ball.x[2]]),
                np.array([0.0, 0.0, 1.0]),
                R - ball.x[2],
                np.zeros(3),
                np.zeros(3),
                np.zeros(3),
                field_surface,
            )
        )
    touched = False
    if foot0 is not None:
        hit = sphere_box(ball.x, foot0)
        if hit is not None:
            touched = True
            p, n, depth = hit
            v_pre = foot0.v + np.cross(foot0.w, p - foot0.pos)
            v_now = foot1.v + np.cross(foot1.w, p - foot1.pos)
            contacts.append((p, n, depth, v_pre, v_now, p, foot_surface))
    for p, n, depth, v_other_pre, v_other, _, s in contacts:
        rc = p - ball.x
        rel_pre = ball.v + np.cross(ball.w, rc) - v_other_pre
        vn_pre = float(n @ rel_pre)
        c = s.erp * max(depth - SURFACE_LAYER_M, 0.0) / h
        if s.bounce > 0 and -vn_pre > s.bounce_vel:
            c = max(c, -s.bounce * vn_pre)
        t1, t2 = _tangents(n)
        for d, target, cfm, is_normal in ((n, c, s.cfm, True), (t1, 0.0, s.slip, False), (t2, 0.0, s.slip, False)):
            rows_j.append(np.concatenate([d, np.cross(rc, d)]))
            rows_c.append(target)
            rows_cfm.append(cfm)
            rows_known.append(float(d @ v_other))
            normal.append(is_normal)
    u = np.concatenate([ball.v, ball.w])
    f_ext = np.concatenate([M * G - LIN_DRAG * ball.v, -ANG_DRAG * ball.w])
    minv = np.array([1 / M] * 3 + [1 / INERTIA] * 3)
    if rows_j:
        J = np.array(rows_j)
        A = (J * minv) @ J.T + np.diag(np.array(rows_cfm) / h)
        b = (np.array(rows_c) - (J @ u - np.array(rows_known))) / h - J @ (minv * f_ext)
        lam = _lcp(A, b, np.array(normal))
        f_ext = f_ext + J.T @ lam
    u = u + h * minv * f_ext
    ball.v, ball.w = u[:3], u[3:]
    ball.x = ball.x + h * ball.v
    return touched


def _lcp(A: np.ndarray, b: np.ndarray, bounded: np.ndarray) -> np.ndarray:
    """A·λ − b = w with λ_i ≥ 0, w_i ≥ 0, λ_i·w_i = 0 on the bounded (normal) rows; the friction
    rows (μ = ∞) are unbounded equalities. Normal rows come with their two friction rows: a
    contact whose normal is inactive contributes nothing (enumerated active sets)."""
    idx_normals = np.flatnonzero(bounded)
    k = len(idx_normals)
    for mask in range(2**k - 1, -1, -1):
        active = np.zeros(len(b), dtype=bool)
        for j, i in enumerate(idx_normals):
            if mask >> j & 1:
                active[i : i + 3] = True
        lam = np.zeros(len(b))
        if active.any():
            lam[active] = np.linalg.solve(A[np.ix_(active, active)], b[active])
        w = A @ lam - b
        ok = all(lam[i] >= -1e-12 if active[i] else w[i] >= -1e-9 for i in idx_normals)
        if ok:
            return lam
    return np.zeros(len(b))


def simulate_ball(
    ball: Ball, h: float, feet: list[FootSample] | None, t_max: float = 12.0, foot_surface: Surface = FOOT_BALL
) -> dict:
    """Step until the ball rests (speed < 0.01 m/s after the foot has gone) or t_max."""
    start = ball.x.copy()
    peak, launch_v, touched_at = 0.0, np.zeros(3), None
    n_steps = int(round(t_max / h))
    for k in range(n_steps):
        f0 = feet[k] if feet is not None and k + 1 < len(feet) else None
        f1 = feet[k + 1] if f0 is not None else None
        if ode_step(ball, h, f0, f1, foot_surface) and touched_at is None:
            touched_at = k * h
        speed = float(np.linalg.norm(ball.v))
        if speed > peak:
            peak, launch_v = speed, ball.v.copy()
        if (feet is None or k + 1 >= len(feet)) and speed < 0.01 and k * h > 0.5:
            break
    return {
        "distance_m": float(ball.x[0] - start[0]),
        "lateral_m": float(ball.x[1] - start[1]),
        "launch_m_s": peak,
        "elev_deg": math.degrees(math.atan2(launch_v[2], math.hypot(*launch_v[:2]))),
        "touch_s": touched_at,
    }


def record_foot(motion, config: WorldConfig, offset: tuple[float, float], kick_s: float = 3.0):
    """The right foot box's pose and velocity after every MuJoCo substep of our world (UT kick
    played with the ball parked far away), and the ball's start position of that trial."""
    world = KickWorld(config)
    obs = world.reset(ball_offset_m=offset)
    ball0 = world.ball_start_world.copy()
    world.set_ball(np.array([0.0, -5.0, world.ball_start_world[2]]))
    obs = world.observe()
    g = world._rfoot_geom
    half = world.model.geom_size[g].copy()
    vel = np.zeros(6)
    samples: list[FootSample] = []
    t = [0.0]
    dt = world.model.opt.timestep

    def sample() -> None:
        mujoco.mj_objectVelocity(world.model, world.data, mujoco.mjtObj.mjOBJ_GEOM, g, vel, 0)
        samples.append(
            FootSample(
                t[0],
                world.data.geom_xpos[g].copy(),
                world.data.geom_xmat[g].reshape(3, 3).copy(),
                half,
                vel[3:].copy(),
                vel[:3].copy(),
            )
        )

    real_step = mujoco.mj_step

    def step(m, d, nstep=1):
        for _ in range(nstep):
            real_step(m, d)
            t[0] += dt
            sample()

    sample()
    player = KeyframePlayer(motion)
    player.reset(obs)
    mujoco.mj_step = step
    try:
        for _ in range(int(round(kick_s / 0.02))):
            obs = world.step(player.act(obs))
    finally:
        mujoco.mj_step = real_step
    return samples, ball0, dt


def checks() -> None:
    h = 0.02
    print("checks of the emulated SimSpark ball (h = 0.02 s, no foot):")
    for v0 in (1.0, 2.0, 3.0, 5.0):
        ball = Ball(np.array([0.0, 0.0, R - 0.0017]), np.array([v0, 0, 0.0]), np.array([0.0, v0 / R, 0.0]))
        for _ in range(10):  # settle into the soft contact
            ode_step(ball, h, None, None)
        v_a = ball.v[0]
        for _ in range(10):
            ode_step(ball, h, None, None)
        a = (ball.v[0] - v_a) / (10 * h)
        vm = 0.5 * (v_a + ball.v[0])
        fcp = -0.01 * vm * abs(vm) - 1.0 * vm
        res = simulate_ball(
            Ball(np.array([0.0, 0.0, R - 0.0017]), np.array([v0, 0, 0.0]), np.array([0.0, v0 / R, 0.0])), h, None
        )
        print(
            f"  rolling at {vm:4.2f} m/s: deceleration {a:6.3f} m/s² (FCP's SimSpark fit {fcp:6.3f}); "
            f"rolls {res['distance_m']:.2f} m from {v0} m/s"
        )
    ball = Ball(np.array([0.0, 0.0, 1.0 + R]), np.zeros(3), np.zeros(3))
    apex, falling, vin = 0.0, True, 0.0
    for _ in range(200):
        ode_step(ball, h, None, None)
        if falling and ball.v[2] > 0:
            falling = False
        if falling:
            vin = -ball.v[2]
        else:
            apex = max(apex, ball.x[2] - R)
            if ball.v[2] < 0:
                break
    print(
        f"  drop from 1 m: impact {vin:.2f} m/s, bounce apex {apex:.3f} m "
        f"(restitution {math.sqrt(2 * 9.81 * apex) / vin:.2f} by energy, drag ignored)"
    )


def world_ball_flight(v0: float, elev_deg: float, simspark_drag: bool, t_max: float = 12.0) -> float:
    """Distance a ball launched from the field at (v0, elev) without spin goes in our MuJoCo
    world (robot standing 1 m behind it, holding its pose), with our drag law or SimSpark's."""
    from k2p.motion.world.stand import hold_velocity_rad_s

    world = KickWorld(WorldConfig(ball_drag=not simspark_drag))
    world.reset()
    if simspark_drag:
        bv = world._bv
        world.model.dof_damping[bv : bv + 3] = LIN_DRAG
        world.model.dof_damping[bv + 3 : bv + 6] = ANG_DRAG
    e = math.radians(elev_deg)
    x0 = np.array([1.0, 0.0, world._ball_rest_z + 0.001])
    world.set_ball(x0, np.array([v0 * math.cos(e), 0.0, v0 * math.sin(e)]))
    for k in range(int(round(t_max / 0.02))):
        q = world.data.qpos[world._jq]
        world.step(hold_velocity_rad_s(world.stand_pose_rad, q))
        if k > 25 and world.ball_speed_m_s() < 0.01:
            break
    return float(world.data.qpos[world._bq] - x0[0])


def ball_only_table() -> None:
    print("\nball physics alone: a ball launched from the field without spin, distance to rest [m]:")
    print(f"  {'launch':>16s} {'our world':>10s} {'our world, SimSpark drag':>25s} {'ODE emulation':>14s}")
    for v0, elev in ((5.6, 23.0), (5.5, 10.0), (3.0, 10.0), (2.5, 20.0), (3.0, 0.0)):
        ours = world_ball_flight(v0, elev, False)
        ours_ss = world_ball_flight(v0, elev, True)
        e = math.radians(elev)
        ode = simulate_ball(
            Ball(np.array([0.0, 0.0, R - 0.0017]), np.array([v0 * math.cos(e), 0, v0 * math.sin(e)]), np.zeros(3)),
            0.02,
            None,
        )["distance_m"]
        print(f"  {v0:4.1f} m/s at {elev:4.1f}° {ours:10.2f} {ours_ss:25.2f} {ode:14.2f}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--team-spot",
        action="store_true",
        help="ball where UT's optimiser put it (0.1876 m ahead, 0.0813 m right of the torso)",
    )
    ap.add_argument("--no-checks", action="store_true", help="skip the ball checks and the ball-only table")
    args = ap.parse_args(argv)
    if not args.no_checks:
        checks()
        ball_only_table()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        motion = load_ut_kick()
    config = WorldConfig()
    if args.team_spot:
        gap, lateral = ball_gap_for_spot(config, VARIANTS[0], kicks()["ut0"].spot_rel_torso_m)
        config = replace(config, ball_gap_m=gap, ball_lateral_m=lateral)
    variants = [
        ("SimSpark step h=0.02 s", 0.02, FOOT_BALL),
        ("same contact, h=0.005 s", 0.005, FOOT_BALL),
        ("h=0.02, no bounce", 0.02, replace(FOOT_BALL, bounce=0.0)),
        ("h=0.02, stiff (CFM 1e-5)", 0.02, replace(FOOT_BALL, cfm=1e-5)),
        ("h=0.02, no slip (FDS 1e-5)", 0.02, replace(FOOT_BALL, slip=1e-5)),
    ]
    results = {name: [] for name, _, _ in variants}
    for i in range(args.trials):
        offset = trial_ball_offset(args.seed, i, config.ball_offset_range_m)
        feet, ball0, dt = record_foot(motion, config, offset)
        for name, h, surface in variants:
            stride = int(round(h / dt))
            res = simulate_ball(
                Ball(ball0.copy() - np.array([0, 0, 0.0017]), np.zeros(3), np.zeros(3)),
                h,
                feet[::stride],
                foot_surface=surface,
            )
            results[name].append(res)
    spot = "UT's spot" if args.team_spot else "our default spot"
    print(
        f"\nUT kick type 0, right foot recorded in our world, ball at {spot}, {args.trials} trials "
        f"(seed {args.seed} offsets):"
    )
    print(
        f"  {'variant':30s} {'launch m/s':>11s} {'elev°':>6s} {'distance m':>12s} {'median [min, max]':>20s} "
        f"{'lateral m':>9s}"
    )
    for name, rows in results.items():
        la = np.array([r["launch_m_s"] for r in rows])
        el = np.array([r["elev_deg"] for r in rows])
        di = np.array([r["distance_m"] for r in rows])
        lat = np.array([r["lateral_m"] for r in rows])
        print(
            f"  {name:30s} {la.mean():5.2f}±{la.std():4.2f} {el.mean():6.1f} {di.mean():6.2f}±{di.std():4.2f} "
            f"{np.median(di):6.2f} [{di.min():5.2f}, {di.max():5.2f}] {lat.mean():+9.2f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
