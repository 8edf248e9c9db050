"""The viewer without a browser: geometry in true size from the model numbers, kinematics of the
drawn geoms, lanes and cameras, the per-kick numbers (= the protocol's trial 0), the server's
scene state as the timeline moves, the evaluate button, recorded rollouts, the update rate."""

from __future__ import annotations

import math
import threading
import time

import mujoco
import numpy as np
import pytest
from _shared import EXTERNAL

from k2p.motion.errors import ConfigError, K2PError
from k2p.motion.evaluate import evaluate, trial_ball_offset
from k2p.motion.policy import Action, Observation
from k2p.motion.robot import robot_spec
from k2p.motion.rollout import Rollout
from k2p.motion.sources import load_source
from k2p.motion.viewer import (
    EpisodeStats,
    KickViewer,
    ViewerSource,
    camera_pose,
    lane_offsets_m,
    robot_shapes,
    rollout_source,
    simulate_source,
    track_geoms,
    update_rate,
)
from k2p.motion.viewer.geometry import (
    BOX,
    CAPSULE,
    SPHERE,
    box_scales_m,
    capsule_mesh,
    field_boxes,
    mat_to_wxyz,
    sphere_scales_m,
    unit_box_mesh,
)
from k2p.motion.viewer.layout import GHOST_OPACITY, LANE_SPACING_M, PALETTE
from k2p.motion.viewer.sources import world_config_for
from k2p.motion.world import WorldConfig, build_model

FCP_KICK = EXTERNAL / "fcportugal" / "slot" / "r0" / "Kick_Motion.xml"
FCP_KICK_T4 = EXTERNAL / "fcportugal" / "slot" / "r4" / "Kick_Motion.xml"
NEWBIE_KICK = EXTERNAL / "robonewbie" / "kick_Rijeka2013.txt"


def world_model(robot_type: int) -> mujoco.MjModel:
    return build_model(WorldConfig(robot_type=robot_type, field_lines=True))


def quat_rotate(wxyz: np.ndarray, v: np.ndarray) -> np.ndarray:
    w, x, y, z = wxyz
    r = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    return r @ v


@pytest.fixture(scope="module")
def sources() -> list[ViewerSource]:
    out = []
    for path in (FCP_KICK, NEWBIE_KICK):
        s = load_source(path)
        name, make_policy, robot_type = s.name, s.make_policy, s.robot_type
        out.append(simulate_source(name, make_policy, WorldConfig(robot_type=robot_type), seed=3))
    return out


# ---- geometry ---------------------------------------------------------------------------------


def test_mat_to_wxyz_matches_mujoco_on_every_branch():
    rng = np.random.default_rng(0)
    quats = rng.normal(size=(400, 4))
    # rotations by ~180° about x, y, z: the trace is negative, each diagonal branch is taken
    quats[:3] = [[0.01, 1, 0, 0], [0.01, 0, 1, 0], [0.01, 0, 0, 1]]
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    mats = np.empty((len(quats), 9))
    for i, q in enumerate(quats):
        mujoco.mju_quat2Mat(mats[i], q)
    ours = mat_to_wxyz(mats.reshape(-1, 3, 3))
    expected = quats * np.sign(quats[:, :1])
    np.testing.assert_allclose(ours, expected, atol=1e-12)


@pytest.mark.parametrize("robot_type", [0, 4])
def test_drawn_bodies_have_the_model_numbers_true_size(robot_type):
    model = world_model(robot_type)
    shapes = robot_shapes(model)
    spec = robot_spec(robot_type)
    names = [model.geom(g).name for g in shapes.robot]
    boxes, spheres = box_scales_m(shapes), sphere_scales_m(shapes)
    box_names = [names[i] for i in shapes.of_type(BOX)]
    sphere_names = [names[i] for i in shapes.of_type(SPHERE)]
    colliders = [b for b in spec.bodies if b.collider]
    assert len(shapes.robot) == len(spec.bodies)  # one drawn geom per body, nothing else
    for body in spec.bodies:
        if not body.collider:  # the 1 cm marker of a body the server gives no collider
            assert spheres[sphere_names.index(f"{body.name}_visual")] == pytest.approx(0.01)
        elif body.shape == "box":
            np.testing.assert_allclose(boxes[box_names.index(f"{body.name}_geom")], body.size_m, rtol=1e-12)
        elif body.shape == "sphere":
            assert spheres[sphere_names.index(f"{body.name}_geom")] == pytest.approx(body.size_m[0])
        else:  # capsule: (radius, cylinder length); the mesh spans 2 r across and length + 2 r along z
            i = shapes.of_type(CAPSULE)[0]
            v, _ = capsule_mesh(*shapes.sizes_m[i, :2])
            extent = v.max(axis=0) - v.min(axis=0)
            r, length = body.size_m
            np.testing.assert_allclose(extent, [2 * r, 2 * r, length + 2 * r], atol=1e-6)
    assert len(colliders) == int((~shapes.visual).sum())
    assert shapes.ball_radius_m == pytest.approx(0.042)
    v, _ = unit_box_mesh()
    np.testing.assert_allclose(v.max(axis=0) - v.min(axis=0), [1, 1, 1])


def test_drawn_poses_follow_the_torso_and_stand_on_the_ground():
    """At the zero pose every body is axis-aligned with the torso at its spec offset; turning and
    moving the free joint moves every drawn geom rigidly; the lowest drawn point is the ground."""
    model = world_model(0)
    shapes = robot_shapes(model)
    spec = robot_spec(0)
    names = [model.geom(g).name.rsplit("_", 1)[0] for g in shapes.robot]
    offsets = np.array([spec.body(n).pos_in_torso_m for n in names])
    yaw = 0.7
    q_yaw = np.array([math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)])
    qpos = np.tile(model.qpos0, (2, 1))
    qpos[1, 0:3] += [1.5, -0.4, 0.0]
    qpos[1, 3:7] = q_yaw
    track = track_geoms(model, shapes, qpos)
    torso0 = model.qpos0[0:3]
    np.testing.assert_allclose(track.pos_world[0], torso0 + offsets, atol=1e-12)
    np.testing.assert_allclose(track.wxyz[0], np.tile([1.0, 0, 0, 0], (len(names), 1)), atol=1e-12)
    expected = qpos[1, 0:3] + np.array([quat_rotate(q_yaw, o) for o in offsets])
    np.testing.assert_allclose(track.pos_world[1], expected, atol=1e-12)
    np.testing.assert_allclose(track.wxyz[1], np.tile(q_yaw, (len(names), 1)), atol=1e-12)
    # lowest corner of the drawn boxes = the soles on z = 0 (MJCF: torso at standing height)
    lowest = math.inf
    for k in shapes.of_type(BOX):
        half = shapes.sizes_m[k]
        for corner in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).T.reshape(-1, 3):
            lowest = min(lowest, (track.pos_world[1, k] + quat_rotate(track.wxyz[1, k], corner * half))[2])
    assert lowest == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(track.ball_pos_world[0], model.qpos0[-7:-4])


def test_field_is_drawn_from_the_world_model():
    boxes = field_boxes(world_model(0))
    plane = boxes[0]
    assert plane[2][0] > 30 and plane[2][1] > 20  # the field plane, 30 x 20 m plus the border
    assert plane[0][2] + plane[2][2] / 2 == pytest.approx(0.0)  # its top is the plane z = 0
    lines = boxes[1:]
    assert len(lines) == 29  # touch, goal and halfway lines plus a 24-segment centre circle
    assert all(np.allclose(rgba[:3], 1.0) for *_, rgba in lines)


def test_wrong_qpos_width_is_refused():
    model = world_model(0)
    with pytest.raises(ValueError, match=f"needs \\(steps, {model.nq}\\)"):
        track_geoms(model, robot_shapes(model), np.zeros((3, model.nq - 1)))


# ---- lanes and cameras ------------------------------------------------------------------------


def test_lanes_ghosts_and_camera_presets():
    lanes = lane_offsets_m(3, "lanes")
    np.testing.assert_allclose(lanes[:, 1], [LANE_SPACING_M, 0, -LANE_SPACING_M])
    assert not lanes[:, [0, 2]].any()
    assert not lane_offsets_m(3, "overlay").any()
    with pytest.raises(ConfigError, match="valid: lanes, overlay"):
        lane_offsets_m(2, "stacked")
    side, look = camera_pose("side", lanes)
    assert side[1] < lanes[:, 1].min() and side[2] > 0.5  # to the right of every lane, raised
    assert (look - side)[1] > 0 and abs((look - side)[0]) < 1e-9  # looking along +y: the kick goes right
    behind, behind_look = camera_pose("behind", lanes)
    assert behind[0] < -1.0 and (behind_look - behind)[0] > 0 and abs((behind_look - behind)[1]) < 1e-9
    top, top_look = camera_pose("top", lanes)
    assert top[2] > 3 and np.hypot(*(top - top_look)[:2]) < 0.1  # straight down, or nearly
    with pytest.raises(ConfigError, match="valid: side, behind, top"):
        camera_pose("front", lanes)


# ---- the per-kick numbers ---------------------------------------------------------------------


def test_episode_stats_on_a_known_ball_path():
    n = 11
    t = np.arange(n) * 0.02
    ball = np.zeros((n, 3))
    ball[:, 0] = np.linspace(0.2, 1.2, n)
    ball[:, 1] = np.linspace(0.0, -0.3, n)
    ball[:, 2] = 0.042 + 0.1 * np.sin(np.linspace(0, np.pi, n))
    vel = np.gradient(ball, 0.02, axis=0)
    rollout = _rollout(t, ball, vel)
    s = EpisodeStats.of(rollout)
    assert s.distance_m == pytest.approx(1.0)
    assert s.lateral_m == pytest.approx(-0.3)
    assert s.height_max_m == pytest.approx(0.1)
    assert s.launch_speed_m_s == pytest.approx(np.linalg.norm(vel, axis=1).max())
    assert s.counted


def test_shown_kick_is_trial_zero_of_the_protocol(sources):
    """The kick on screen starts where `evaluate`'s trial 0 of the same seed starts, and the
    numbers beside it are that trial's; the recorded roll agrees with the protocol's distance."""
    s = load_source(FCP_KICK)
    make_policy, robot_type = s.make_policy, s.robot_type
    config = WorldConfig(robot_type=robot_type)
    report = evaluate(make_policy, config, trials=1, seed=3)
    assert sources[0].trial == report.results[0]
    offset = trial_ball_offset(3, 0, config.ball_offset_range_m)
    assert tuple(sources[0].rollout.extra["ball_offset_m"]) == pytest.approx(offset)
    trial, recorded = report.results[0], EpisodeStats.of(sources[0].rollout)
    assert trial.launch_speed_m_s > 0.5  # a real kick, not a ball at rest
    assert recorded.launch_speed_m_s == pytest.approx(trial.launch_speed_m_s, rel=1e-9)
    assert recorded.height_max_m == pytest.approx(trial.height_max_m, abs=1e-9)
    # the protocol may extrapolate the free roll; the recording rolls it out in MuJoCo
    assert recorded.distance_m == pytest.approx(trial.distance_m, rel=0.1, abs=0.1)
    assert recorded.lateral_m == pytest.approx(trial.lateral_m, rel=0.1, abs=0.1)
    assert np.linalg.norm(sources[0].rollout.ball_vel_world[-1]) < 0.05  # recorded until the ball stopped


# ---- the server -------------------------------------------------------------------------------


def test_timeline_moves_every_source_and_short_rollouts_hold(sources):
    short = ViewerSource("short", _cut(sources[1].rollout, 40))
    with KickViewer([sources[0], short], port=0) as viewer:
        assert viewer.url.startswith("http://127.0.0.1:")
        assert viewer.steps == sources[0].rollout.steps
        lane0, lane1 = viewer.lanes
        assert lane0.color == PALETTE[0] and lane1.color == PALETTE[1]
        k = 120
        viewer.show_step(k)
        np.testing.assert_allclose(lane0.box_mesh.batched_positions, lane0.track.pos_world[k, lane0.boxes], atol=1e-6)
        np.testing.assert_allclose(lane0.box_mesh.batched_wxyzs, lane0.track.wxyz[k, lane0.boxes], atol=1e-6)
        np.testing.assert_allclose(lane0.ball.position, sources[0].rollout.ball_pos_world[k], atol=1e-6)
        # the trail ends at the ball: the drawn path is the ball's path up to step k
        np.testing.assert_allclose(lane0.trail.points[:k, 0], sources[0].rollout.ball_pos_world[:k], atol=1e-6)
        later = lane0.trail.points[k:]
        np.testing.assert_allclose(later, np.broadcast_to(sources[0].rollout.ball_pos_world[k], later.shape), atol=1e-6)
        np.testing.assert_allclose(lane1.ball.position, short.rollout.ball_pos_world[39], atol=1e-6)
        assert viewer._slider.value == k
        viewer.show_step(10**6)
        assert viewer.step == viewer.steps - 1
        viewer._slider.value = 5  # what a browser's slider does
        assert viewer.step == 5 and lane1.step == 5
        np.testing.assert_allclose(lane1.box_mesh.batched_positions, lane1.track.pos_world[5, lane1.boxes], atol=1e-6)
        # lanes: side by side; overlay: true positions, every source but the first a ghost
        lane_y = [lane.root.position[1] for lane in viewer.lanes]
        np.testing.assert_allclose(lane_y, [LANE_SPACING_M / 2, -LANE_SPACING_M / 2])
        viewer.set_layout("overlay")
        assert all(np.allclose(lane.root.position, 0) for lane in viewer.lanes)
        assert lane0.box_mesh.opacity is None and lane1.box_mesh.opacity == pytest.approx(GHOST_OPACITY)
        for preset in ("side", "behind", "top"):
            viewer.set_camera(preset)
            np.testing.assert_allclose(viewer.server.initial_camera.position, camera_pose(preset, np.zeros((2, 3)))[0])
        with pytest.raises(ConfigError, match="0.1..2.0"):
            viewer.set_speed(3.0)
        assert update_rate(viewer, 50) > 0


class _Clock:
    """``time`` for the viewer's playback thread: its clock moves only when the test says, so the
    playback law is checked exactly, with no wall-clock window."""

    def __init__(self) -> None:
        self.now, self.until, self.waiting = 0.0, 0.0, False
        self._cond = threading.Condition()

    def perf_counter(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        with self._cond:
            target = self.now + seconds
            while target > self.until + 1e-12:
                self.waiting = True
                self._cond.notify_all()
                self._cond.wait()
            self.waiting, self.now = False, target

    def run(self, seconds: float) -> None:
        """Let the playback run ``seconds`` of its clock; return once it waits for more."""
        with self._cond:
            self.until += seconds
            self.waiting = False
            self._cond.notify_all()
            assert self._cond.wait_for(lambda: self.waiting, timeout=30)


def test_playback_advances_speed_times_the_clock(sources, monkeypatch):
    import k2p.motion.viewer.app as app

    clock = _Clock()
    monkeypatch.setattr(app, "time", clock)
    with KickViewer(sources[:1], port=0) as viewer:
        clock.run(0.0)
        viewer.show_step(0)
        viewer.set_speed(2.0)
        viewer.play()
        clock.run(0.5)  # 0.5 s at 2x = 1.0 s of motion = 50 cycles
        assert viewer.step in (49, 50)  # 50 ticks of 10 ms summed in floating point
        viewer.pause()
        clock.run(0.5)
        assert viewer.step in (49, 50)  # paused: no step
        viewer.set_speed(0.5)
        viewer.play()
        clock.run(0.4)  # 0.2 s of motion: 10 more cycles
        assert viewer.step in (59, 60)
        viewer.pause()
        viewer.show_step(viewer.steps - 2)
        clock.run(0.01)  # one tick paused: the playback takes the shown step
        viewer.play()
        clock.run(0.1)  # 2.5 cycles: past the end, the timeline loops to the start
        assert viewer.step == 0


def test_evaluate_button_runs_the_protocol(sources):
    with KickViewer(sources[:1], port=0) as viewer:
        panel = viewer._panels[0]
        panel.trials.value = 2
        panel._start_evaluation()
        deadline = time.monotonic() + 30
        while "trials, seed" not in panel.report.content and time.monotonic() < deadline:
            time.sleep(0.05)
        assert panel.progress.value == pytest.approx(100.0)
        s = load_source(FCP_KICK)
        make_policy, robot_type = s.make_policy, s.robot_type
        report = evaluate(make_policy, WorldConfig(robot_type=robot_type), trials=2, seed=3)
        assert "**2 trials, seed 3**" in panel.report.content
        assert f"accuracy {100 * report.accuracy:.0f} %" in panel.report.content
        assert f"distance {report.distance_mean_m:.2f} ± {report.distance_std_m:.2f} m" in panel.report.content
        assert not panel.button.disabled


def test_recorded_rollout_is_shown_as_simulated(sources, tmp_path):
    path = tmp_path / "kick.npz"
    sources[0].rollout.save(path)
    loaded = rollout_source(path)
    assert loaded.name == "kick" and loaded.evaluate is None
    with KickViewer([sources[0], loaded], port=0) as viewer:
        a, b = viewer.lanes
        np.testing.assert_allclose(a.track.pos_world, b.track.pos_world, atol=1e-12)
        assert viewer._panels[1].button.disabled


def test_type4_and_wrong_width_rollouts(sources):
    s = load_source(FCP_KICK_T4)
    name, make_policy, robot_type = s.name, s.make_policy, s.robot_type
    t4 = simulate_source(name, make_policy, WorldConfig(robot_type=robot_type), seed=0)
    assert world_config_for(t4.rollout).robot_type == 4
    bad = ViewerSource("bad", _cut(sources[0].rollout, 5, qpos_width=30))
    with pytest.raises(K2PError, match="qpos has 30 values per step"):
        KickViewer([t4, bad], port=0)
    with KickViewer([sources[0], t4], port=0) as viewer:
        assert len(viewer.lanes[1].shapes.robot) == len(robot_spec(4).bodies)


class HoldStill:
    """A policy kind the viewer has never heard of: holds the start pose and is done at once."""

    def __init__(self, robot_type: int, joint_names: tuple[str, ...]) -> None:
        self.robot_type, self.joint_names = robot_type, joint_names
        self.q0 = None

    def reset(self, obs: Observation) -> None:
        self.q0 = obs.q_rad.copy()

    def act(self, obs: Observation) -> Action:
        return Action(joint_velocity_rad_s=(self.q0 - obs.q_rad) / 0.02 * 0.2, q_target_rad=self.q0, done=True)


def test_any_policy_kind_is_shown_and_evaluated_unchanged():
    from k2p.motion.joints import joint_names

    make = lambda: HoldStill(0, joint_names(0))
    source = simulate_source("hold", make, WorldConfig(robot_type=0), seed=1)
    assert source.trial is not None and not source.trial.counted and source.trial.distance_m == pytest.approx(0)
    assert source.rollout.steps == round(1.0 / 0.02) + 1  # done at once: fall check, ball at rest, stop
    with KickViewer([source], port=0) as viewer:
        viewer.show_step(viewer.steps - 1)
        lane = viewer.lanes[0]
        np.testing.assert_allclose(lane.box_mesh.batched_positions, lane.track.pos_world[-1, lane.boxes], atol=1e-6)
        assert "not counted" in viewer._stats.content


def _rollout(t: np.ndarray, ball: np.ndarray, vel: np.ndarray) -> Rollout:
    n = len(t)
    return Rollout(
        time_s=t,
        qpos=np.zeros((n, 38)),
        q_rad=np.zeros((n, 22)),
        q_target_rad=np.zeros((n, 22)),
        joint_velocity_cmd_rad_s=np.zeros((n, 22)),
        torso_pos_world=np.zeros((n, 3)),
        torso_quat_wxyz=np.tile([1.0, 0, 0, 0], (n, 1)),
        ball_pos_world=ball,
        ball_vel_world=vel,
        foot_contacts=np.zeros((n, 2), dtype=bool),
        robot_type=0,
        joint_names=tuple(f"j{i}" for i in range(22)),
        dt_s=0.02,
    )


def _cut(r: Rollout, steps: int, qpos_width: int | None = None) -> Rollout:
    arrays = {
        name: getattr(r, name)[:steps]
        for name in (
            "time_s",
            "qpos",
            "q_rad",
            "q_target_rad",
            "joint_velocity_cmd_rad_s",
            "torso_pos_world",
            "torso_quat_wxyz",
            "ball_pos_world",
            "ball_vel_world",
            "foot_contacts",
        )
    }
    if qpos_width is not None:
        arrays["qpos"] = arrays["qpos"][:, :qpos_width]
    return Rollout(**arrays, robot_type=r.robot_type, joint_names=r.joint_names, dt_s=r.dt_s, source=r.source)


def test_view_command_serves_prints_the_url_and_warns_off_localhost(tmp_path):
    """`k2p view` end to end without a browser: simulates, serves the page, prints the URL,
    warns when bound beyond this machine, stops cleanly on Ctrl-C (SIGINT)."""
    import signal
    import subprocess
    import sys
    import urllib.request

    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "k2p.cli",
            "view",
            str(FCP_KICK),
            str(NEWBIE_KICK),
            "--robot-type",
            "0",
            "--host",
            "0.0.0.0",
            "--port",
            "0",
            "--record",
            str(tmp_path),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # Ctrl-C as a user sends it: a shell's background job inherits SIGINT ignored
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        line = proc.stdout.readline()
        assert "2 sources at http://localhost:" in line, line
        url = line.split(" at ", 1)[1].split()[0]
        with urllib.request.urlopen(url.replace("localhost", "127.0.0.1"), timeout=10) as response:
            assert response.status == 200 and b"<html" in response.read(2000).lower()
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            out, err = proc.communicate(timeout=120)  # a hang guard
        except subprocess.TimeoutExpired:
            proc.kill()  # never leave a server behind for the tests that follow
            proc.communicate()
            raise
    assert proc.returncode == 0, err
    assert "warning: binding 0.0.0.0" in err
    recorded = Rollout.load(tmp_path / "Kick_Motion.npz")  # --record: viewable later as a source
    assert recorded.robot_type == 0 and recorded.seed == 0 and recorded.steps > 50


def test_view_command_errors_are_one_line(tmp_path, capsys):
    from k2p.cli import main

    assert main(["view", str(tmp_path / "missing.kf.toml")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("k2p view: error:") and "missing.kf.toml" in err and "\n" not in err
    assert main(["view", str(FCP_KICK), "--joint", "knee"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    errors = [ln for ln in lines if "error:" in ln]
    assert len(errors) == 1 and "joint 'knee'; valid: hj1 hj2" in errors[0]
    assert all("error:" in ln or "ball in front of the right foot" in ln for ln in lines)  # and which foot kicks
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    assert main(["view", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "bad.npz" in err and "not a k2p rollout" in err and "\n" not in err


# ---- legibility: names, labels, the stats table, the joint plot's window -----------------------


def test_same_stem_sources_are_named_by_their_shortest_distinguishing_path():
    from k2p.motion.viewer.names import distinct_names

    paths = [
        "ext/fcportugal/slot/r0/Kick_Motion.xml",
        "ext/fcportugal/slot/r4/Kick_Motion.xml",
        "ext/magma/r0/Kick_Motion.xml",
        "keyframes/k2p_kick_right.kf.toml",
    ]
    names = ["Kick_Motion", "Kick_Motion", "Kick_Motion", "k2p_kick_right"]
    assert distinct_names(names, paths) == [
        "slot/r0/Kick_Motion",
        "r4/Kick_Motion",
        "magma/r0/Kick_Motion",
        "k2p_kick_right",
    ]
    # a unique name stays as the source gave it; the same file twice is numbered
    assert distinct_names(["SKILL_KICK", "a"], ["x/ut.kf.toml", "a.txt"]) == ["SKILL_KICK", "a"]
    assert distinct_names(["k", "k"], ["/d/k.xml", "/d/k.xml"]) == ["k #1", "k #2"]


def test_view_command_names_same_stem_recordings_by_path(sources, tmp_path):
    import argparse

    from k2p.commands.view import add_arguments, load_sources

    for team in ("fcportugal", "magma"):
        sources[0].rollout.save(tmp_path / team / "r0" / "Kick_Motion.npz")
    parser = argparse.ArgumentParser()
    add_arguments(parser)
    args = parser.parse_args([str(tmp_path / t / "r0" / "Kick_Motion.npz") for t in ("fcportugal", "magma")])
    assert [s.name for s in load_sources(args)] == ["fcportugal/r0/Kick_Motion", "magma/r0/Kick_Motion"]


def test_every_robot_carries_its_name_and_the_panel_tables_every_source(sources):
    with KickViewer(sources, port=0) as viewer:
        for lane, source in zip(viewer.lanes, sources, strict=True):
            assert lane.label.text == source.name and lane.label.visible
            head_z = lane.track.pos_world[0, :, 2].max()
            assert head_z < lane.label.position[2] < head_z + 0.3  # above the robot, near it
        table = viewer._stats.content
        for i, source in enumerate(sources):
            stats = EpisodeStats.of_trial(source.trial)
            assert f'id="k2p-row-{i}"' in table and source.name in table
            assert f"{stats.distance_m:.2f}" in table and f"{stats.lateral_m:+.2f}" in table
            assert f"background:rgb{viewer.lanes[i].color}".replace(" ", "") in table.replace(" ", "")
        viewer.set_layout("overlay")  # same place: the names stack
        z = [lane.label.position[2] for lane in viewer.lanes]
        assert z[1] > z[0]
        viewer.show_labels(False)
        assert not any(lane.label.visible for lane in viewer.lanes)


def test_joint_plot_shows_the_kick_with_room_for_its_labels(sources):
    from k2p.motion.viewer.plots import MARGIN_AFTER_S, MARGIN_BEFORE_S, kick_window_s

    kick = sources[0].rollout  # FC Portugal's kick: under a second of motion in a 6.7 s episode
    start_s, end_s = kick_window_s([kick])
    assert end_s - start_s < 0.3 * float(kick.time_s[-1])  # the kick, not the ball rolling out
    rollouts = [s.rollout for s in sources]
    start_s, end_s = kick_window_s(rollouts)
    for r in rollouts:  # every moving joint is inside the common window, with the margins
        speed = np.abs(np.diff(r.q_rad, axis=0)).max(axis=1) / r.dt_s
        moving = r.time_s[1:][speed > 0.5]
        assert start_s <= max(0.0, moving.min() - MARGIN_BEFORE_S) + 0.03
        assert end_s >= min(float(r.time_s[-1]), moving.max() + MARGIN_AFTER_S) - 0.03
    assert end_s < max(float(r.time_s[-1]) for r in rollouts) - 0.3
    with KickViewer(sources, port=0, joint="rlj3") as viewer:
        for panel in viewer._panels:
            t, target, executed = panel.plot.data
            assert t[0] >= start_s - 1e-9 and t[-1] <= end_s + 1e-9
            low, high = panel.plot.scales["y"]["range"]
            span = max(np.nanmax(target), np.nanmax(executed)) - min(np.nanmin(target), np.nanmin(executed))
            assert high - max(np.nanmax(target), np.nanmax(executed)) >= 0.1 * span  # headroom on top
            assert min(np.nanmin(target), np.nanmin(executed)) - low >= 0.1 * span
            assert panel.plot.padding[0] > 0
        viewer._joint_dropdown.value = "llj4"  # another joint: its own range
        panel = viewer._panels[0]
        assert panel.plot.scales["y"]["range"][1] >= np.nanmax(panel.plot.data[1])
