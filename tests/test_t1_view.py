"""`k2p view --robot t1` (issue [I] item 3): the T1 kick simulated in k2p's T1 world and drawn from
the model's own meshes, without a browser (``-m rcssmj``: the meshes are the installed package's)."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

pytestmark = pytest.mark.rcssmj

KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_push_right.kf.toml"


@pytest.fixture(scope="module")
def t1_source():
    from k2p.motion.formats import load_motion
    from k2p.motion.sources import keyframe_source
    from k2p.motion.t1.retarget import retarget_to_t1
    from k2p.motion.t1.sim import T1WorldConfig
    from k2p.motion.viewer.sources import simulate_source

    kick = retarget_to_t1(load_motion(KICK))
    return simulate_source("t1 kick", keyframe_source(kick.motion), T1WorldConfig(), seed=0)


def _world_vertices(model, shapes, track, step: int) -> np.ndarray:
    from k2p.motion.viewer.geometry import geom_mesh

    out = []
    for k, g in enumerate(shapes.robot):
        v, _ = geom_mesh(model, int(g))
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, track.wxyz[step, k])
        out.append(v @ rot.reshape(3, 3).T + track.pos_world[step, k])
    return np.concatenate(out)


def test_the_t1_is_drawn_from_its_visual_meshes_standing_on_the_field(t1_source):
    from k2p.motion.viewer import KickViewer
    from k2p.motion.viewer.geometry import MESH, geom_mesh

    assert t1_source.rollout.robot_type == "t1" and t1_source.trial.counted and not t1_source.trial.fell
    with KickViewer([t1_source], port=0) as viewer:
        lane = viewer.lanes[0]
        model, shapes = lane.model, lane.shapes
        torso = model.body("r-1-1-torso").id
        visual = [
            g
            for g in range(model.ngeom)
            if model.body_rootid[model.geom_bodyid[g]] == torso and model.geom_type[g] == MESH
        ]
        # The meshes MuJoCo's viewer shows (group 2), not the collision capsules and boxes (group 3).
        assert sorted(shapes.robot.tolist()) == visual and len(visual) == 24
        assert set(model.geom_group[shapes.robot].tolist()) == {2}
        assert len(lane.single_meshes) == 24 and shapes.ball_radius_m == pytest.approx(0.11)
        for g in shapes.robot:  # the compiled mesh lies in its geom's frame: its box is the model's
            v, f = geom_mesh(model, int(g))
            centre, half = (v.max(0) + v.min(0)) / 2, (v.max(0) - v.min(0)) / 2
            assert np.allclose(centre, model.geom_aabb[g, :3], atol=1e-5)
            assert np.allclose(half, model.geom_aabb[g, 3:], atol=1e-5)
            assert f.max() < len(v)
        standing = _world_vertices(model, shapes, lane.track, 0)
        assert -0.01 < standing[:, 2].min() < 0.01  # the soles on the field
        assert 1.1 < standing[:, 2].max() < 1.3  # the head's top: a 1.2 m robot
        assert viewer._joint_dropdown.value == "rle1"  # the T1's right hip pitch, its kicking swing
        viewer.show_step(120)
        assert viewer.step == 120 and lane.step == 120
    assert t1_source.rollout.foot_contacts[0].all()


def test_a_recorded_t1_rollout_is_viewed_as_it_was(t1_source, tmp_path):
    from k2p.motion.viewer import KickViewer
    from k2p.motion.viewer.sources import rollout_source

    path = tmp_path / "t1.npz"
    t1_source.rollout.save(path)
    loaded = rollout_source(path)
    assert loaded.rollout.robot_type == "t1"
    # Measured on the recording, from the T1 ball's bottom (radius 0.11 m), as the protocol measures.
    from k2p.motion.viewer.sources import EpisodeStats

    stats = EpisodeStats.of(loaded.rollout)
    assert stats.height_max_m == pytest.approx(t1_source.trial.height_max_m, abs=0.01) and stats.counted
    assert np.array_equal(loaded.rollout.qpos, t1_source.rollout.qpos)
    with KickViewer([loaded, t1_source], port=0) as viewer:
        a, b = viewer.lanes
        assert np.array_equal(a.track.pos_world, b.track.pos_world)


def test_view_command_retargets_a_nao_kick_with_robot_t1_and_refuses_a_t1_kick_without(t1_source, tmp_path):
    import argparse

    from k2p.commands.view import add_arguments, load_sources
    from k2p.motion.errors import ConfigError
    from k2p.motion.formats import load_motion, save_motion
    from k2p.motion.t1.retarget import retarget_to_t1

    parser = argparse.ArgumentParser()
    add_arguments(parser)
    (source,) = load_sources(parser.parse_args([str(KICK), "--robot", "t1"]))
    assert source.rollout.robot_type == "t1" and source.name == "k2p_kick_push_right_t1"
    # The command's source is the fixture's kick: the same retargeting, world and trial.
    assert source.trial == t1_source.trial
    assert source.rollout.qpos.shape == t1_source.rollout.qpos.shape
    t1_file = tmp_path / "t1.kf.toml"
    save_motion(retarget_to_t1(load_motion(KICK)).motion, t1_file)
    with pytest.raises(ConfigError, match="add --robot t1"):
        load_sources(parser.parse_args([str(t1_file)]))


def test_the_t1_pitch_is_the_packages_own_picture():
    from k2p.motion.viewer.geometry import field_textures
    from k2p.motion.viewer.robots import robot_scene

    ((centre, wxyz, size_m, image),) = field_textures(robot_scene("t1").build("t1"))
    assert np.array_equal(centre, np.zeros(3)) and np.allclose(wxyz, [1, 0, 0, 0])
    assert np.array_equal(size_m, [64.0, 48.0])  # world.xml's pitch plane, size 32 24
    red, green, blue = image.reshape(-1, 3).mean(0)
    assert image.shape == (839, 1281, 3) and green > 2 * red and green > 2 * blue  # grass
    assert field_textures(robot_scene(0).build(0)) == []  # the Nao's field is boxes of colour
