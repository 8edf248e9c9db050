"""Fine-tuning a T1 clone (issue [I] item 3's `finetune --robot t1`): the PD reach law, the hybrid
start that sends the clone's own PD commands, the config's T1 world, and (``-m rcssmj``, slow)
the command line end to end: a tiny run, resumed, its checkpoint evaluated in both T1 simulators."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from k2p.finetune.checkpoint import Checkpoint, build_model
from k2p.finetune.commands import Commander
from k2p.finetune.config import FinetuneConfig, RewardSpec
from k2p.finetune.observation import aim_cycles
from k2p.finetune.policy import FinetunedPolicy
from k2p.finetune.reference import clone_reference
from k2p.finetune.worlds import world_config
from k2p.imitation.network import CloneNet
from k2p.imitation.policy import ClonePolicy, torch_evaluator
from k2p.motion.errors import ConfigError
from k2p.motion.joints import CYCLE_S, joint_names, limits_rad
from k2p.motion.policy import Observation
from k2p.motion.t1.sim import T1WorldConfig

KICK = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_push_right.kf.toml"
K2P = [sys.executable, "-m", "k2p.cli"]
N = 23


@pytest.fixture(scope="module")
def t1_clone() -> CloneNet:
    """A short T1 clone (a squat and back, 0.6 s), its flag set past 0.5 s."""
    from k2p.imitation.data import samples_from_arrays
    from k2p.imitation.train import TrainConfig, fit
    from k2p.motion.world.stand import standing_pose_rad

    t = np.arange(0, 0.62, 0.02)
    q = np.tile(standing_pose_rad("t1"), (len(t), 1))
    bend = 0.3 * np.sin(np.pi * t / t[-1])
    for name, sign in (("lle1", -1), ("rle1", -1), ("lle4", 2), ("rle4", 2), ("lle5", -1), ("rle5", -1)):
        q[:, joint_names("t1").index(name)] += sign * bend
    samples = samples_from_arrays(t, t / t[-1], q, np.gradient(q, t, axis=0), (t > 0.5).astype(float), input="time")
    config = TrainConfig(epochs=600, target_mae_rad=0.003, target_max_error_rad=0.0, fast_weight=0.0, seed=1)
    return fit(samples, "t1", config).net


def _obs(step: int, q_rad: np.ndarray) -> Observation:
    return Observation(
        time_s=step * CYCLE_S,
        step=step,
        q_rad=q_rad,
        qd_rad_s=np.zeros(N),
        torso_pos_world=np.array([0.0, 0.0, 0.67]),
        torso_quat_wxyz=np.array([1.0, 0.0, 0.0, 0.0]),
        torso_angvel_local_rad_s=np.zeros(3),
        ball_pos_world=np.array([0.3, -0.1, 0.11]),
        ball_vel_world=np.zeros(3),
    )


def test_pd_reach_law_sends_the_slope_between_targets_and_holds_after_the_kick():
    lower, upper = limits_rad("t1")
    start = (lower + upper) / 2
    commander = Commander("reach", "t1", kick_cycles=3, start_rad=start)
    q = start - 0.05  # the measured pose plays no part in the slope
    a0, a1 = start + 0.02, start + 0.05
    dq0, q0 = commander.command(0, a0, q)
    dq1, q1 = commander.command(1, a1, q)
    assert np.allclose(q0, a0) and np.allclose(dq0, 0.02 / CYCLE_S)
    assert np.allclose(q1, a1) and np.allclose(dq1, 0.03 / CYCLE_S)
    dq2, q2 = commander.command(2, upper + 1.0, q)  # beyond the range: q* is the limit
    assert np.array_equal(q2, upper) and np.allclose(dq2, np.minimum((upper - a1) / CYCLE_S, 12.0))
    dq3, q3 = commander.command(3, start, q)  # the kick is over: the action is ignored, q* held
    assert np.array_equal(dq3, np.zeros(N)) and np.array_equal(q3, upper)
    without_start = Commander("reach", "t1", kick_cycles=2)
    assert np.allclose(without_start.command(0, a0, q)[0], 0.07 / CYCLE_S)  # from the measured pose


def test_velocity_laws_are_refused_for_the_t1():
    with pytest.raises(ConfigError, match="valid: reach"):
        Commander("pcontrol", "t1", kick_cycles=3)
    world = world_config("t1")
    with pytest.raises(ConfigError, match="valid: reach"):
        FinetuneConfig(world=world, action="pcontrol")
    with pytest.raises(ConfigError, match="risd"):
        FinetuneConfig(world=world, reward=RewardSpec(("rnr",), risd=True))


def test_t1_config_survives_json_with_its_own_world():
    config = FinetuneConfig(world=world_config("t1", ball_offset_range_m=0.03), samples=500)
    again = FinetuneConfig.from_json(config.to_json())
    assert again == config and isinstance(again.world, T1WorldConfig)
    assert FinetuneConfig.from_json(FinetuneConfig().to_json()) == FinetuneConfig()  # the Nao's as before


def test_t1_reference_aims_one_cycle_ahead_and_starts_at_the_nets_first_pose(t1_clone):
    import torch

    reference = clone_reference(t1_clone)
    assert aim_cycles("t1") == 1 and aim_cycles(0) == 2
    with torch.no_grad():
        net = t1_clone.eval()(torch.tensor([[0.0], [CYCLE_S], [5 * CYCLE_S]])).numpy()
    assert np.allclose(reference.start_rad, net[0, :N], atol=1e-6)
    assert np.allclose(reference.targets_rad[0], net[1, :N], atol=1e-6)  # cycle 0 aims at t = 1 cycle
    assert np.allclose(reference.targets_rad[4], net[2, :N], atol=1e-6)
    assert 24 <= reference.kick_cycles <= 27  # the flag is set past 0.5 s


def test_t1_hybrid_start_sends_the_clones_pd_commands(t1_clone):
    config = FinetuneConfig(world=world_config("t1"), workers=1, envs_per_worker=1, steps_per_env=8)
    reference = clone_reference(t1_clone)
    model = build_model(config, t1_clone, N, reference.kick_cycles)
    ours = FinetunedPolicy(Checkpoint(config, t1_clone.config, reference, model))
    theirs = ClonePolicy(t1_clone.config, torch_evaluator(t1_clone))
    rng = np.random.default_rng(0)
    q = rng.normal(0.0, 0.2, N)
    for policy in (ours, theirs):
        policy.reset(_obs(0, q))
    for step in range(reference.kick_cycles + 5):
        obs = _obs(step, q + rng.normal(0.0, 0.01, N))  # measured poses do not enter the PD reach law
        a, b = ours.act(obs), theirs.act(obs)
        assert a.done == b.done
        assert np.allclose(a.q_target_rad, b.q_target_rad, atol=1e-6)
        assert np.allclose(a.joint_velocity_rad_s, b.joint_velocity_rad_s, atol=1e-4)
    assert a.done and np.array_equal(a.joint_velocity_rad_s, np.zeros(N))


# ---- the command line, in k2p's T1 world and the official simulation ----------------------------


def _k2p(*args: str, cwd: Path, ok: bool = True) -> subprocess.CompletedProcess:
    out = subprocess.run([*K2P, *args], cwd=cwd, capture_output=True, text=True, timeout=1200)
    assert (out.returncode == 0) == ok, out.stderr
    return out


@pytest.mark.rcssmj
@pytest.mark.slow
def test_t1_finetune_runs_resumes_and_evaluates_in_both_t1_simulators(tmp_path):
    _k2p("dataset", str(KICK), "-o", "t1.npz", "--robot", "t1", cwd=tmp_path)
    _k2p("clone", "t1.npz", "-o", "t1.pt", "--robot", "t1", "--epochs", "3000", cwd=tmp_path)
    bad = _k2p("finetune", "t1.pt", "-o", "run", "--robot", "nao", cwd=tmp_path, ok=False)
    assert bad.stderr.strip().count("\n") == 0 and "for robot t1, not --robot nao" in bad.stderr
    run = ["finetune", "t1.pt", "-o", "run", "--workers", "1", "--envs-per-worker", "2", "--epochs", "2"]
    # Two updates of the critic alone: the actor is still the clone, so it kicks as the clone does.
    first = json.loads(_k2p(*run, "--samples", "1", "--value-warmup", "2", "--json", cwd=tmp_path).stdout)
    assert first["updates"] == 1
    trials = ["--robot", "t1", "--trials", "2", "--workers", "1", "--json"]
    clone = json.loads(_k2p("eval", "t1.pt", *trials, cwd=tmp_path).stdout)
    hybrid = json.loads(_k2p("eval", "run/checkpoint.pt", *trials, cwd=tmp_path).stdout)
    assert hybrid["distance_mean_m"] == pytest.approx(clone["distance_mean_m"], abs=0.02)
    resumed = json.loads(
        _k2p(*run, "--samples", "2000", "--value-warmup", "2", "--resume", "--json", cwd=tmp_path).stdout
    )
    assert resumed["updates"] >= 3 and resumed["samples"] > first["samples"]  # went on from update 1
    own = json.loads(_k2p("eval", "run/checkpoint.pt", *trials, "--sim", "mujoco", cwd=tmp_path).stdout)
    official = json.loads(_k2p("eval", "run", *trials, "--sim", "rcssmj", cwd=tmp_path).stdout)  # the run folder
    for report in (own, official):
        assert report["trials"] == 2 and report["robot_type"] == "t1"
    assert official["distance_mean_m"] == pytest.approx(own["distance_mean_m"], rel=0.1)
    nao = _k2p("eval", "run/checkpoint.pt", "--trials", "1", cwd=tmp_path, ok=False)
    assert "add --robot t1" in nao.stderr
