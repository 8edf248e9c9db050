"""Fine-tuning: GAE by hand, PPO's pieces, rewards, the env, the hybrid start, sampling, resume."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
import pytest
import torch

from k2p.finetune.checkpoint import Checkpoint, build_model, load_checkpoint
from k2p.finetune.config import FinetuneConfig, PPOConfig, RewardSpec
from k2p.finetune.env import KickEnv
from k2p.finetune.exploration import phase_features
from k2p.finetune.model import ObsNormaliser
from k2p.finetune.policy import FinetunedPolicy
from k2p.finetune.ppo import PPO
from k2p.finetune.reference import clone_reference
from k2p.finetune.rewards import (
    CLEARANCE_M,
    SWING_M_S,
    StepState,
    backswing,
    clearance,
    fall,
    height,
    lateral,
    rnr,
    rrr,
)
from k2p.finetune.runner import Runner
from k2p.finetune.storage import Batch, compute_gae
from k2p.imitation.network import CloneNet
from k2p.imitation.policy import ClonePolicy, torch_evaluator
from k2p.motion.errors import ConfigError
from k2p.motion.world import WorldConfig
from k2p.motion.world.kick_world import KickWorld

ROOT = Path(__file__).resolve().parents[1]


# ---- GAE and PPO ------------------------------------------------------------------------------


def test_gae_matches_a_hand_computed_example():
    # One env, 3 steps, the episode ends after step 1; gamma 0.9, lambda 0.5.
    r = torch.tensor([[1.0], [2.0], [3.0]])
    v = torch.tensor([[0.5], [1.0], [1.5]])
    d = torch.tensor([[False], [True], [False]])
    last = torch.tensor([2.0])
    adv, ret = compute_gae(r, v, d, last, gamma=0.9, lam=0.5)
    # step 2: delta = 3 + 0.9*2 - 1.5 = 3.3; A2 = 3.3
    # step 1 (terminal): delta = 2 - 1 = 1; A1 = 1
    # step 0: delta = 1 + 0.9*1.0 - 0.5 = 1.4; A0 = 1.4 + 0.45*1 = 1.85
    assert torch.allclose(adv[:, 0], torch.tensor([1.85, 1.0, 3.3]))
    assert torch.allclose(ret, adv + v)


def test_gae_with_lambda_one_is_the_discounted_return_minus_value():
    g = 0.95
    r = torch.rand(6, 2)
    v = torch.rand(6, 2)
    d = torch.zeros(6, 2, dtype=torch.bool)
    adv, _ = compute_gae(r, v, d, torch.zeros(2), gamma=g, lam=1.0)
    disc = torch.stack([sum(g**k * r[t + k] for k in range(6 - t)) for t in range(6)])
    assert torch.allclose(adv, disc - v, atol=1e-6)


def test_normaliser_matches_numpy_statistics():
    norm = ObsNormaliser(3)
    x = torch.randn(500, 3) * torch.tensor([1.0, 5.0, 0.1]) + torch.tensor([2.0, -1.0, 0.0])
    for chunk in x.chunk(7):
        norm.update(chunk)
    assert torch.allclose(norm.mean.float(), x.mean(0), atol=1e-4)
    assert torch.allclose(norm.var.float(), x.var(0, unbiased=False), rtol=1e-3)


def test_a_feature_constant_in_training_reaches_the_policy_scaled_by_1e4_unless_floored():
    """The ``ball`` observation's height is the same in every kick of our world (-0.3276 m in the
    torso frame), the server's 0.4 mm higher: divided by √(var + 1e-8) that is about 4 standard units;
    with a 0.01 floor 0.04. Features that vary more than the floor are normalised bit for bit as
    without it."""
    g = torch.Generator().manual_seed(0)
    train = torch.stack(
        [torch.rand(6272, generator=g) * 3.9, 0.1836 + 0.02 * (2 * torch.rand(6272, generator=g) - 1)], 1
    )
    train = torch.cat([train, torch.full((6272, 1), -0.3276)], 1)
    plain, floored = ObsNormaliser(3), ObsNormaliser(3, min_std=0.01)
    for norm in (plain, floored):
        for _ in range(20):  # 20 updates of a run: the start's unit variance has faded
            norm.update(train)
    server = torch.tensor([[1.0, 0.1835, -0.3272]])
    assert float(plain(server)[0, 2]) > 3.0
    assert abs(float(floored(server)[0, 2])) < 0.05
    assert torch.equal(plain(train[:, :2]), floored(train[:, :2]))
    assert torch.equal(plain(server)[:, :2], floored(server)[:, :2])

    config = FinetuneConfig(actor="scratch", obs="ball")
    assert build_model(config, None, 22, kick_cycles=25).normaliser.min_std == 0.01  # the default
    assert FinetuneConfig.from_json(config.with_(obs_min_std=0.02).to_json()).obs_min_std == 0.02
    old = json.loads(config.to_json())
    del old["obs_min_std"]  # a run from before the floor: loaded as it was trained
    assert FinetuneConfig.from_json(json.dumps(old)).obs_min_std == 0.0
    with pytest.raises(ConfigError, match="obs_min_std"):
        FinetuneConfig(obs_min_std=-0.01)


def _scratch_model(**kw):
    config = FinetuneConfig(actor="scratch", **kw)
    return build_model(config, None, 22, kick_cycles=25)


def test_phase_features_have_unit_norm_and_peak_at_their_centres():
    t = torch.linspace(-0.1, 0.6, 71, dtype=torch.float64)
    phi = phase_features(t, 0.5, 6)
    assert torch.allclose(phi.norm(dim=-1), torch.ones(71, dtype=torch.float64))
    centres = torch.linspace(0, 0.5, 6, dtype=torch.float64)
    assert torch.equal(phase_features(centres, 0.5, 6).argmax(-1), torch.arange(6))


def test_episode_noise_log_prob_is_the_gaussian_density_of_its_draws():
    model = _scratch_model(noise="episode", noise_features=4, init_std=0.02)
    with torch.no_grad():
        model.log_std.add_(0.5 * torch.randn(model.log_std.shape, generator=torch.Generator().manual_seed(1)))
    n = 40_000
    obs = torch.full((n, 1), 0.31)
    generator = torch.Generator().manual_seed(0)
    with torch.no_grad():
        action, log_prob = model.act(obs, model.draw_noise(generator, n))
        noise = (action - model.action_mean(obs)).double()
    # σ_j(t) = sqrt(Σ_k φ_k(t)² σ_kj²), by hand
    phi = phase_features(torch.tensor(0.31, dtype=torch.float64), 0.5, 4)
    std = torch.sqrt((phi[:, None] ** 2 * model.log_std.detach().double().exp() ** 2).sum(0))
    assert torch.allclose(noise.mean(0), torch.zeros(22, dtype=torch.float64), atol=4 * float(std.max()) / n**0.5)
    assert torch.allclose(noise.std(0), std, rtol=0.02)  # the draws have the density's spread
    density = (-0.5 * (noise / std) ** 2 - torch.log(std) - 0.5 * math.log(2 * math.pi)).sum(-1)
    assert torch.allclose(log_prob.double(), density, atol=2e-3)


def test_episode_noise_is_one_smooth_change_per_episode_and_cycle_noise_is_white():
    times = torch.tensor([[0.20], [0.22]]).repeat(20_000, 1)  # two consecutive cycles, many episodes
    generator = torch.Generator().manual_seed(0)
    correlations = {}
    for noise in ("cycle", "episode"):
        model = _scratch_model(noise=noise, init_std=0.01)
        if noise == "episode":  # one draw per episode of two cycles, as the rollout draws it
            z = model.draw_noise(generator, times.shape[0] // 2).repeat_interleave(2, 0)
        else:  # one per cycle
            z = model.draw_noise(generator, times.shape[0])
        with torch.no_grad():
            action, _ = model.act(times, z)
            d = (action - model.action_mean(times)).reshape(-1, 2, 22)
        correlations[noise] = float(torch.corrcoef(torch.stack([d[:, 0, 5], d[:, 1, 5]]))[0, 1])
        assert float(d.std()) == pytest.approx(0.01, rel=0.02)  # |φ(t)| = 1: the per-cycle std is init_std
    assert correlations["episode"] > 0.9 and abs(correlations["cycle"]) < 0.05


def test_value_warmup_trains_the_critic_alone_at_its_own_rate():
    model = _scratch_model(noise="episode")
    ppo = PPO(model, PPOConfig(learning_rate=1e-4, value_learning_rate=1e-3, minibatches=2, update_epochs=2))
    assert [g["lr"] for g in ppo.optimizer.param_groups] == [1e-4, 1e-3]
    generator = torch.Generator().manual_seed(0)
    obs = torch.rand(64, 1) * 0.5
    with torch.no_grad():
        actions, log_probs = model.act(obs, model.draw_noise(generator, 64))
        values = model.value(obs)
    returns = torch.rand(64) * 3
    batch = Batch(obs, actions, log_probs, values, returns - values, returns)
    before = {k: v.clone() for k, v in model.state_dict().items()}
    ppo.update(batch, generator, policy=False)
    after = model.state_dict()
    changed = {k for k in before if not torch.equal(before[k], after[k])}
    assert changed and all(k.startswith("critic.") for k in changed)
    ppo.update(batch, generator)
    assert not torch.equal(before["log_std"], model.state_dict()["log_std"])


# ---- rewards ----------------------------------------------------------------------------------


def _state(**kw) -> StepState:
    base = dict(
        ball_prev_world=np.array([0.2, 0.0, 0.042]),
        ball_world=np.array([0.2, 0.0, 0.042]),
        ball_start_world=np.array([0.2, 0.0, 0.042]),
        target_dir=np.array([1.0, 0.0]),
        q_rad=np.zeros(2),
        q_ref_rad=np.zeros(2),
        joint_weights=np.ones(2),
        torso_height_m=0.37,
        stand_height_m=0.37,
        foot_prev_world=np.zeros(3),
        foot_world=np.zeros(3),
        foot_lowest_m=0.05,
        ball_touched=False,
        fell=False,
        terminal=False,
        roll_left_m=np.zeros(2),
    )
    base.update(kw)
    return StepState(**base)


def test_rnr_is_progress_toward_the_target_plus_the_rest_of_the_roll():
    s = _state(ball_world=np.array([0.3, 0.05, 0.042]))
    assert rnr(s) == pytest.approx(0.1)
    s = _state(ball_world=np.array([0.3, 0.0, 0.042]), target_dir=np.array([0.6, 0.8]))
    assert rnr(s) == pytest.approx(0.06)
    s = _state(ball_world=np.array([0.3, 0.0, 0.042]), terminal=True, roll_left_m=np.array([2.0, 1.0]))
    assert rnr(s) == pytest.approx(2.1)


def test_rrr_lateral_height_fall_backswing():
    assert rrr(_state()) == 1.0
    assert rrr(_state(q_rad=np.array([0.1, 0.2]), joint_weights=np.array([2.0, 1.0]))) == pytest.approx(math.exp(-0.06))
    assert lateral(_state(ball_world=np.array([1.0, 0.3, 0.04]))) == 0.0  # only at the end
    end = _state(ball_world=np.array([1.0, 0.3, 0.04]), terminal=True, roll_left_m=np.array([1.0, -0.5]))
    assert lateral(end) == pytest.approx(-0.2)
    assert height(_state(torso_height_m=0.36)) == 0.0  # within the 2 cm margin
    assert height(_state(torso_height_m=0.25)) == pytest.approx(-0.10)
    assert fall(_state(fell=True)) == -1.0 and fall(_state()) == 0.0
    back = _state(foot_prev_world=np.array([0.0, 0.0, 0.05]), foot_world=np.array([-0.02, 0.0, 0.06]))
    assert backswing(back) == pytest.approx(0.03)
    assert backswing(_state(foot_world=np.array([-0.02, 0.0, 0.0]), ball_touched=True)) == 0.0


def test_clearance_charges_the_fast_swing_for_each_metre_below_the_margin_and_nothing_else():
    fast = dict(foot_prev_world=np.zeros(3), foot_world=np.array([0.04, 0.0, 0.0]))  # 2 m/s
    assert clearance(_state(foot_lowest_m=0.05, **fast)) == 0.0
    assert clearance(_state(foot_lowest_m=CLEARANCE_M, **fast)) == 0.0
    assert clearance(_state(foot_lowest_m=0.007, **fast)) == pytest.approx(-(CLEARANCE_M - 0.007))
    assert clearance(_state(foot_lowest_m=-0.002, **fast)) == pytest.approx(-(CLEARANCE_M + 0.002))  # dug in
    # a foot set down or slid slowly (below SWING_M_S), and the foot after the ball is met, are not charged
    slow = dict(foot_prev_world=np.zeros(3), foot_world=np.array([0.0, 0.0, -0.99 * SWING_M_S * 0.02]))
    assert clearance(_state(foot_lowest_m=0.0, **slow)) == 0.0
    assert clearance(_state(foot_lowest_m=0.0, ball_touched=True, **fast)) == 0.0


def test_reward_spec_parses_names_weights_and_modifiers():
    spec = RewardSpec.parse("rnr+rrr:0.5+risd+ret")
    assert spec.terms == ("rnr", "rrr") and spec.weights == (1.0, 0.5) and spec.risd and spec.ret
    with pytest.raises(ConfigError, match="valid: rnr"):
        RewardSpec.parse("rnr+speed")
    with pytest.raises(ConfigError, match="obs"):
        FinetuneConfig(obs="pixels")


# ---- a small clone and the env ------------------------------------------------------------------


@pytest.fixture(scope="module")
def clone() -> CloneNet:
    """A short clone (a squat and back, 0.6 s), its flag set past 0.5 s: cheap kicks for tests."""
    from k2p.imitation.data import samples_from_arrays
    from k2p.imitation.train import TrainConfig, fit
    from k2p.motion.world.stand import standing_pose_rad

    t = np.arange(0, 0.62, 0.02)
    stand = standing_pose_rad(0)
    q = np.tile(stand, (len(t), 1))
    bend = 0.3 * np.sin(np.pi * t / t[-1])
    for name, sign in (("llj3", 1), ("rlj3", 1), ("llj4", -2), ("rlj4", -2), ("llj5", 1), ("rlj5", 1)):
        from k2p.motion.joints import joint_names

        q[:, joint_names(0).index(name)] += sign * bend
    end = (t > 0.5).astype(float)
    samples = samples_from_arrays(t, t / t[-1], q, np.gradient(q, t, axis=0), end, input="time")
    return fit(
        samples, 0, TrainConfig(epochs=600, target_mae_rad=0.003, target_max_error_rad=0.0, fast_weight=0.0, seed=1)
    ).net


def small_config(**kw) -> FinetuneConfig:
    base = dict(
        samples=192,
        workers=1,
        envs_per_worker=2,
        steps_per_env=16,
        hold_s=0.1,
        checkpoint_every=2,
        ppo=PPOConfig(update_epochs=2, minibatches=2),
    )
    base.update(kw)
    return FinetuneConfig(**base)


@pytest.mark.parametrize(("noise", "critic"), [("cycle", "actor"), ("episode", "state")])
def test_hybrid_start_sends_the_clones_commands_cycle_by_cycle(clone, noise, critic):
    config = small_config(noise=noise, critic=critic)
    reference = clone_reference(clone)
    model = build_model(config, clone, 22, reference.kick_cycles)
    ours = FinetunedPolicy(Checkpoint(config, clone.config, reference, model))
    theirs = ClonePolicy(clone.config, torch_evaluator(clone))
    commands = []
    for policy in (theirs, ours):
        world = KickWorld(WorldConfig())
        obs = world.reset(ball_offset_m=(0.01, -0.005))
        policy.reset(obs)
        rows = []
        for _ in range(reference.kick_cycles + 10):
            action = policy.act(obs)
            rows.append((action.joint_velocity_rad_s, action.done))
            obs = world.step(action)
        commands.append(rows)
    assert 20 <= reference.kick_cycles <= 30
    for (v_clone, done_clone), (v_ours, done_ours) in zip(*commands, strict=True):
        assert np.array_equal(v_clone, v_ours) and done_clone == done_ours


@pytest.mark.parametrize("obs_kind", ["ball", "state"])
def test_residual_start_is_the_clone_too(clone, obs_kind):
    config = small_config(actor="residual", obs=obs_kind)
    model = build_model(config, clone, 22)
    obs = torch.randn(5, model.spec.obs_size)
    obs[:, 0] = torch.linspace(0, 0.5, 5)
    assert torch.equal(model.action_mean(obs), clone(obs[:, :1])[:, :22])


def test_a_state_critic_sees_the_ball_where_the_phase_actor_sees_time_alone(clone):
    config = small_config(critic="state")
    reference = clone_reference(clone)
    obs, _ = KickEnv(config, reference).reset(seed=0)
    assert obs.shape == (57,) and obs[0] == pytest.approx(0.04)
    model = build_model(config, clone, 22, reference.kick_cycles)
    model.normaliser.update(torch.randn(64, 57))
    x = torch.from_numpy(obs).repeat(4, 1)
    x[1:, 1:] += torch.randn(3, 56)  # other joint states and ball positions at the same time
    mean = model.action_mean(x)
    assert torch.equal(mean, model.action_mean(x[:, :1])) and torch.equal(mean[0], mean[3])
    assert len(set(model.value(x).tolist())) == 4


def test_the_ball_observation_is_the_time_and_where_the_ball_lies_from_the_torso(clone):
    reference = clone_reference(clone)
    ball = KickEnv(small_config(obs="ball", actor="residual"), reference)
    state = KickEnv(small_config(obs="state", actor="residual"), reference)
    rows = {}
    for offset in ((0.0, 0.0), (0.02, -0.01)):
        b, _ = ball.reset(seed=0, options={"ball_offset_m": offset})
        s, _ = state.reset(seed=0, options={"ball_offset_m": offset})
        assert b.shape == (4,) and b[0] == pytest.approx(0.04)
        assert np.array_equal(b[1:], s[-6:-3])  # the state's ball, in the torso frame
        rows[offset] = b
    # the robot stands facing +x at the reset, so the torso frame's offset is the world's
    moved = rows[(0.02, -0.01)][1:] - rows[(0.0, 0.0)][1:]
    assert moved == pytest.approx([0.02, -0.01, 0.0], abs=1e-3)
    assert 0.1 < rows[(0.0, 0.0)][1] < 0.3 and rows[(0.0, 0.0)][3] < -0.2  # ahead of and below the torso
    # it is where the ball lay at the start, held through the kick while the torso and the ball move
    start = rows[(0.02, -0.01)]
    for _ in range(ball.reference.kick_cycles - 1):
        b, *_ = ball.step(ball.reference.targets_rad[ball._step])
        s, *_ = state.step(state.reference.targets_rad[state._step])
        assert np.array_equal(b[1:], start[1:]) and b[0] == s[0]
    assert np.abs(s[-6:-3] - start[1:]).max() > 0.01  # the state's ball has moved in the torso frame
    with pytest.raises(ConfigError, match="obs 'ball'"):
        FinetuneConfig(obs="ball")  # the clone cannot read it: a correction must


def test_env_passes_gymnasiums_and_sb3s_checkers(clone):
    from gymnasium.utils.env_checker import check_env as gym_check
    from stable_baselines3.common.env_checker import check_env as sb3_check

    for obs_kind, actor in (("phase", "clone"), ("ball", "residual"), ("state", "residual")):
        env = KickEnv(small_config(obs=obs_kind, actor=actor), clone_reference(clone))
        gym_check(env, skip_render_check=True)
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # targets in radians are not rescaled to [-1, 1]
            sb3_check(env, warn=False)


def test_env_is_registered_with_gymnasium(clone, tmp_path):
    import gymnasium as gym

    from k2p.imitation.checkpoint import save_checkpoint

    save_checkpoint(tmp_path / "c.pt", clone)
    env = gym.make("k2p/Kick-v0", clone=str(tmp_path / "c.pt"))
    obs, _ = env.reset(seed=0)
    assert obs.shape == (1,) and env.action_space.shape == (22,)


def test_episode_return_under_rnr_is_the_predicted_distance(clone):
    env = KickEnv(small_config(reward=RewardSpec(("rnr",), ret=False)), clone_reference(clone))
    obs, _ = env.reset(seed=3)
    total, done = 0.0, False
    while not done:
        obs, r, done, _, info = env.step(env.reference.targets_rad[min(env._step, env.reference.kick_cycles - 1)])
        total += r
    assert total == pytest.approx(info["kick"]["distance_m"], abs=1e-9)
    assert info["length"] == env.reference.kick_cycles


def test_the_clearance_reader_is_the_kicking_soles_lowest_corner_above_the_field():
    from k2p.finetune.worlds import robot_world

    world = KickWorld(WorldConfig())
    world.reset(seed=0)
    sole = robot_world(0).right_sole_z(world)
    assert abs(sole()) < 0.001  # standing: on the field (placed 0.5 mm up, settled into it)
    world.data.qpos[2] += 0.05
    mujoco.mj_kinematics(world.model, world.data)
    assert sole() == pytest.approx(0.05, abs=0.001)
    # the foot pitched 0.2 rad (either way): an end of its sole goes down by about half its length × 0.2
    m, d = world.model, world.data
    rfoot = m.geom("rfoot_geom").id
    half_length = float(m.geom_size[rfoot][0])
    before = sole()
    d.qpos[world._jq[world.joint_names.index("rlj5")]] -= 0.2
    mujoco.mj_kinematics(m, d)
    assert before - sole() > 0.5 * half_length * 0.2


def test_risd_starts_inside_the_reference_kick(clone):
    env = KickEnv(small_config(reward=RewardSpec(("rnr",), risd=True)), clone_reference(clone))
    starts = set()
    for seed in range(12):
        obs, _ = env.reset(seed=seed)
        starts.add(env._step)
        assert obs[0] == pytest.approx(env._step * 0.02 + 0.04, abs=1e-6)
    assert len(starts) > 3 and min(starts) >= 0 and max(starts) < env.reference.kick_cycles


# ---- runs: determinism, workers, resume -------------------------------------------------------


def _weights(ckpt) -> dict:
    return {k: v.clone() for k, v in ckpt.model.state_dict().items()}


@pytest.mark.slow
def test_same_seed_and_workers_same_weights(clone, tmp_path):
    serial = Runner(small_config(), clone, tmp_path / "a").train()
    again = Runner(small_config(), clone, tmp_path / "b").train()
    procs = Runner(small_config(workers=2, envs_per_worker=1), clone, tmp_path / "c").train()
    procs_again = Runner(small_config(workers=2, envs_per_worker=1), clone, tmp_path / "e").train()
    other = Runner(small_config(seed=1), clone, tmp_path / "d").train()
    w, p = _weights(serial), _weights(procs)
    assert all(torch.equal(w[k], v) for k, v in _weights(again).items())
    assert all(torch.equal(p[k], v) for k, v in _weights(procs_again).items())  # 2 processes, each with its policy
    # The same 2 envs and noise in 2 processes: only the batched products' rounding differs.
    assert all(torch.allclose(w[k], v, rtol=0, atol=1e-4) for k, v in p.items())
    assert not all(torch.allclose(w[k], v, rtol=0, atol=1e-4) for k, v in _weights(other).items())
    assert serial.update == 6 and serial.samples == 192
    loaded = load_checkpoint(tmp_path / "a" / "checkpoint.pt")
    assert all(torch.equal(w[k], v) for k, v in _weights(loaded).items())
    assert (tmp_path / "a" / "learning_curve.png").stat().st_size > 1000
    assert any((tmp_path / "a" / "tb").iterdir())


@pytest.mark.slow
def test_resume_after_sigkill_gives_the_uninterrupted_weights(clone, tmp_path):
    from k2p.imitation.checkpoint import save_checkpoint

    save_checkpoint(tmp_path / "clone.pt", clone)
    args = [
        sys.executable,
        "-m",
        "k2p.cli",
        "finetune",
        str(tmp_path / "clone.pt"),
        "--samples",
        "640",
        "--workers",
        "1",
        "--envs-per-worker",
        "2",
        "--steps-per-env",
        "16",
        "--epochs",
        "2",
        "--target-kl",
        "0",
        "--value-warmup",  # the actor trains from the first update, so the weights tell
        "0",
        "--checkpoint-every",
        "2",
        "--seed",
        "5",
    ]
    subprocess.run([*args, "-o", str(tmp_path / "whole")], check=True, capture_output=True)
    run = tmp_path / "killed"
    proc = subprocess.Popen([*args, "-o", str(run)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        if (run / "checkpoint.pt").exists() and 2 <= load_checkpoint(run / "checkpoint.pt").update < 20:
            break
        time.sleep(0.05)
    killed_mid_run = proc.poll() is None
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert killed_mid_run
    assert load_checkpoint(run / "checkpoint.pt").update < 20
    subprocess.run([*args, "-o", str(run), "--resume"], check=True, capture_output=True)
    whole, resumed = load_checkpoint(tmp_path / "whole" / "checkpoint.pt"), load_checkpoint(run / "checkpoint.pt")
    assert resumed.update == whole.update == 20
    w = _weights(whole)
    assert all(torch.equal(w[k], v) for k, v in _weights(resumed).items())


def test_finetune_checkpoint_is_a_kick_source(clone, tmp_path):
    from k2p.motion.evaluate import evaluate
    from k2p.motion.sources import load_source

    Runner(small_config(samples=32), clone, tmp_path / "run").train()
    source = load_source(tmp_path / "run" / "checkpoint.pt")
    assert (source.name, source.robot_type, source.kind) == ("run", 0, "finetuned")
    report = evaluate(source.make_policy, WorldConfig(), trials=2, seed=0)
    assert report.trials == 2 and math.isfinite(report.distance_mean_m)


def test_bad_checkpoint_is_a_one_line_error(tmp_path):
    bad = tmp_path / "x.pt"
    torch.save({"kind": "k2p-finetune", "schema_version": 1, "config": "{"}, bad)
    proc = subprocess.run(
        [sys.executable, "-m", "k2p.cli", "eval", str(bad), "--trials", "1"], capture_output=True, text=True
    )
    errors = [line for line in proc.stderr.splitlines() if ": error:" in line]
    assert proc.returncode == 2 and len(errors) == 1 and "Traceback" not in proc.stderr and "x.pt" in errors[0]


@pytest.mark.slow
def test_two_ranks_on_loopback_train_one_model(clone, tmp_path):
    from k2p.imitation.checkpoint import save_checkpoint

    save_checkpoint(tmp_path / "clone.pt", clone)
    runs = []
    for name in ("a", "b"):
        cmd = [
            sys.executable,
            "-m",
            "torch.distributed.run",
            "--nproc_per_node",
            "2",
            "--master_addr",
            "127.0.0.1",
            "--master_port",
            str(29617 + len(runs)),
            "-m",
            "k2p.cli",
            "finetune",
            str(tmp_path / "clone.pt"),
            "-o",
            str(tmp_path / name),
            "--samples",
            "128",
            "--workers",
            "1",
            "--envs-per-worker",
            "2",
            "--steps-per-env",
            "16",
            "--epochs",
            "2",
            "--value-warmup",  # the actor trains from the first update
            "0",
            "--target-kl",
            "0",
            "--seed",
            "3",
        ]
        subprocess.run(cmd, check=True, capture_output=True, timeout=600)
        runs.append(load_checkpoint(tmp_path / name / "checkpoint.pt"))
    a, b = runs
    assert a.update == 4 and a.samples == 256  # --samples counts per rank: 2 ranks x 2 envs x 16 cycles per update
    wa = _weights(a)
    assert all(torch.equal(wa[k], v) for k, v in _weights(b).items())
    start = build_model(a.config, clone, 22, a.reference.kick_cycles).state_dict()
    assert not torch.equal(start["log_std"], wa["log_std"]) or not all(
        torch.equal(start[k], wa[k]) for k in wa if k.startswith("base.")
    )


def test_exports_onnx_with_normalisation_and_keyframes_that_replay_the_policy(clone, tmp_path):
    import onnxruntime as ort

    from k2p.finetune.export import export_onnx, to_motion
    from k2p.motion.player import KeyframePlayer

    config = small_config(actor="residual", obs="state")
    model = build_model(config, clone, 22)
    model.normaliser.update(torch.randn(64, model.spec.obs_size) * 3 + 1)  # non-trivial statistics
    torch.nn.init.normal_(model.correction[-1].weight, std=0.01)
    ckpt = Checkpoint(config, clone.config, clone_reference(clone), model)
    export_onnx(ckpt, tmp_path / "kick.onnx")
    x = torch.randn(5, model.spec.obs_size)
    session = ort.InferenceSession(str(tmp_path / "kick.onnx"), providers=["CPUExecutionProvider"])
    got = session.run(None, {"input": x.numpy()})[0]
    assert np.allclose(got, model(x).detach().numpy(), atol=1e-5)

    phase = Checkpoint(small_config(), clone.config, clone_reference(clone), build_model(small_config(), clone, 22))
    motion = to_motion(phase)
    rows = []
    for policy in (FinetunedPolicy(phase), KeyframePlayer(motion)):
        world = KickWorld(WorldConfig())
        obs = world.reset(ball_offset_m=(0.0, 0.0))
        policy.reset(obs)
        out = []
        for _ in range(phase.reference.kick_cycles + 5):
            action = policy.act(obs)
            out.append(action.joint_velocity_rad_s)
            obs = world.step(action)
        rows.append(np.array(out))
    assert np.allclose(rows[0], rows[1], atol=1e-9)


def test_resume_goes_on_with_the_normaliser_floor_the_run_was_trained_with(clone, tmp_path):
    """A run trained without the floor (as every run before it) resumes without it when
    --obs-min-std is not given, instead of refusing the changed config; an explicit other floor is
    refused."""
    from k2p.cli import main
    from k2p.imitation.checkpoint import save_checkpoint

    save_checkpoint(tmp_path / "clone.pt", clone)
    kick = clone_reference(clone).kick_cycles
    run = [str(tmp_path / "clone.pt"), "-o", str(tmp_path / "run"), "--obs", "ball", "--workers", "1"]
    run += ["--envs-per-worker", "1", "--epochs", "1"]
    assert main(["finetune", *run, "--samples", str(2 * kick), "--obs-min-std", "0"]) == 0
    assert main(["finetune", *run, "--samples", str(4 * kick), "--resume"]) == 0
    ckpt = load_checkpoint(tmp_path / "run" / "checkpoint.pt")
    assert (ckpt.update, ckpt.config.obs_min_std, ckpt.model.normaliser.min_std) == (2, 0.0, 0.0)
    assert main(["finetune", *run, "--samples", str(6 * kick), "--resume", "--obs-min-std", "0.01"]) != 0


def test_default_steps_per_env_hold_two_whole_kicks(clone, tmp_path):
    """Without --steps-per-env an update holds two of the clone's kicks per env, so every update
    ends episodes (a fixed 128 would never end one of the default kick's 141 cycles)."""
    from k2p.cli import main
    from k2p.imitation.checkpoint import save_checkpoint

    save_checkpoint(tmp_path / "clone.pt", clone)
    kick = clone_reference(clone).kick_cycles
    code = main(
        [
            "finetune",
            str(tmp_path / "clone.pt"),
            "-o",
            str(tmp_path / "run"),
            "--samples",
            str(2 * kick),
            "--workers",
            "1",
            "--envs-per-worker",
            "1",
            "--epochs",
            "1",
        ]
    )
    assert code == 0
    ckpt = load_checkpoint(tmp_path / "run" / "checkpoint.pt")
    assert ckpt.config.steps_per_env == 2 * kick
    assert ckpt.update == 1


def test_a_run_from_the_clone_defaults_to_the_recipe_and_a_scratch_run_to_its_own():
    """`k2p finetune CLONE -o RUN` alone is docs/finetune.md's recipe (episode noise of 0.01 rad and
    the rest), the demo's run is the same config, a flag still overrides one number, and
    `--scratch` keeps the PPO numbers of a fresh net."""
    from k2p.cli import build_parser
    from k2p.commands.finetune import build_config
    from k2p.finetune.config import HYBRID_DEFAULTS, SCRATCH_DEFAULTS
    from k2p.finetune.demo.config import FINETUNE

    def config(*flags):
        # run() sets --steps-per-env from the clone before it builds the config
        argv = ["finetune", "c.pt", "-o", "r", "--steps-per-env", str(FINETUNE.steps_per_env), *flags]
        return build_config(build_parser("finetune").parse_args(argv), 0)

    hybrid = config()
    assert (hybrid.noise, hybrid.init_std, hybrid.envs_per_worker) == ("episode", 0.01, 8)
    assert (hybrid.ppo.learning_rate, hybrid.ppo.value_learning_rate, hybrid.ppo.value_warmup) == (1e-4, 1e-3, 5)
    assert (hybrid.ppo.gamma, hybrid.ppo.gae_lambda, hybrid.ppo.target_kl) == (1.0, 1.0, 0.0)
    assert hybrid == HYBRID_DEFAULTS.config(world=hybrid.world, steps_per_env=hybrid.steps_per_env)
    demo = ("--obs", "ball", "--reward", "rnr+lateral:2+fall+clearance+ret", "--samples", "1000000")
    assert config(*demo, "--checkpoint-every", "5") == FINETUNE
    assert config("--residual").noise == "episode"
    ball = config("--obs", "ball")  # the clone cannot read the ball: a correction of it learns
    assert (ball.obs, ball.actor, ball.noise, ball.init_std) == ("ball", "residual", "episode", 0.01)
    assert config("--lr", "3e-5", "--noise", "cycle").ppo.learning_rate == 3e-5
    assert config("--noise", "cycle").noise == "cycle"
    scratch = config("--scratch")
    assert (scratch.noise, scratch.init_std, scratch.envs_per_worker) == ("cycle", 0.3, 4)
    assert (scratch.ppo.gamma, scratch.ppo.target_kl, scratch.ppo.value_learning_rate) == (0.995, 0.02, 0.0)
    assert scratch.ppo == SCRATCH_DEFAULTS.ppo
    assert config("--scratch", "curriculum").noise == "cycle"


@pytest.mark.slow
def test_bench_measures_the_finetune_run_of_a_clone(clone, tmp_path, capsys):
    """`k2p bench --train --clone CLONE` times the run `k2p finetune CLONE` makes (real updates, two
    worker processes) and says which workload it was; a clone of another body type is refused."""
    import json

    from k2p.cli import main
    from k2p.imitation.checkpoint import save_checkpoint

    save_checkpoint(tmp_path / "clone.pt", clone)
    assert main(["bench", "--train", "--clone", str(tmp_path / "clone.pt"), "--robot-type", "2", "--no-simspark"]) != 0
    assert "is a clone for robot 0, not --robot-type 2" in capsys.readouterr().err
    code = main(
        ["bench", "--train", "--clone", str(tmp_path / "clone.pt"), "--no-simspark", "--seconds", "0.5"]
        + ["--rounds", "2", "--json"]
    )
    assert code == 0
    out = json.loads(capsys.readouterr().out)
    assert out["training_workload"] == "clone"
    assert out["training_samples_per_s"] > 0.1 * out["results"][0]["world_cycles_per_s"]
    # two rounds, each with the 1-thread world timed between its own updates; the figure is their median
    rounds = out["training_rounds"]
    assert len(rounds) == 2
    for r in rounds:
        # the same world on the same CPU as bench's own 1-thread figure, within the shared CPU's swings
        # (its speed changes by a third from one second to the next; CI once saw 636 against 962 cycles/s)
        assert 1 / 3 < r["world_1_thread_cycles_per_s"] / out["results"][0]["world_cycles_per_s"] < 3
        assert r["ratio"] == pytest.approx(r["training_samples_per_s"] / r["world_1_thread_cycles_per_s"])
    assert out["training_vs_1_thread_world"] == pytest.approx((rounds[0]["ratio"] + rounds[1]["ratio"]) / 2)


def test_a_run_in_the_server_is_a_nao_run_without_risd(clone, monkeypatch, tmp_path, capsys):
    """`--sim simspark` trains in the league's server: its row makes SimSpark worlds and reads the
    kicking foot from the server's scene; the server has no T1 and cannot restart from our world's
    state copies (RISD); a missing server is one line before any worker starts."""
    from k2p.cli import main
    from k2p.finetune.worlds import NAO, NAO_SIMSPARK, T1, robot_world
    from k2p.imitation.checkpoint import save_checkpoint

    assert robot_world(0) is NAO and robot_world(3, "simspark") is NAO_SIMSPARK and robot_world("t1") is T1
    assert FinetuneConfig(sim="simspark").sim == "simspark"
    assert FinetuneConfig.from_json(FinetuneConfig(sim="simspark").to_json()).sim == "simspark"
    with pytest.raises(ConfigError, match="SimSpark has no robot 't1'"):
        robot_world("t1", "simspark")
    with pytest.raises(ConfigError, match="simulator 'ode' is not known; valid: mujoco, simspark"):
        FinetuneConfig(sim="ode")
    with pytest.raises(ConfigError, match="risd restarts from copies of our world's state"):
        FinetuneConfig(sim="simspark", reward=RewardSpec.parse("rnr+risd"))
    save_checkpoint(tmp_path / "clone.pt", clone)
    monkeypatch.setenv("K2P_SIMSPARK_PREFIX", str(tmp_path / "nowhere"))
    monkeypatch.setenv("PATH", "/usr/bin:/bin")
    monkeypatch.setattr("k2p.motion.simspark.server.DEFAULT_PREFIX", tmp_path / "nor-here")
    small = ["--samples", "1", "--workers", "1", "--envs-per-worker", "1"]
    code = main(["finetune", str(tmp_path / "clone.pt"), "-o", str(tmp_path / "run"), "--sim", "simspark", *small])
    err = capsys.readouterr().err
    assert code != 0 and err.count("\n") == 1 and "rcssserver3d" in err, err
    assert not (tmp_path / "run").exists()


def test_clearance_in_the_server_is_warned_about_in_one_line(clone, monkeypatch, tmp_path, capsys):
    """`clearance`'s margin is the gap between the server's toe and ours: with `--sim simspark` the
    run is told so in one line before it starts (and without the term, or in our world, not)."""
    from k2p.cli import main
    from k2p.imitation.checkpoint import save_checkpoint
    from k2p.motion.errors import K2PError

    save_checkpoint(tmp_path / "clone.pt", clone)
    monkeypatch.setattr("k2p.motion.simspark.find_server", lambda *a, **k: tmp_path)

    class Started(K2PError):
        pass

    def start(*args, **kwargs):
        raise Started("the run would start here")

    monkeypatch.setattr("k2p.finetune.runner.Runner", start)
    base = ["finetune", str(tmp_path / "clone.pt"), "-o", str(tmp_path / "run"), "--samples", "1"]
    warnings = {}
    for sim in ("simspark", "mujoco"):
        for reward in ("rnr+lateral+fall+clearance+ret", "rnr+lateral+fall+ret"):
            assert main([*base, "--sim", sim, "--reward", reward]) != 0
            err = capsys.readouterr().err
            assert "the run would start here" in err
            warnings[sim, "clearance" in reward] = [line for line in err.splitlines() if "warning" in line]
    assert len(warnings["simspark", True]) == 1 and "server's own toe" in warnings["simspark", True][0]
    assert warnings["simspark", False] == warnings["mujoco", True] == warnings["mujoco", False] == []


def test_finetune_help_lists_the_reward_registry_and_the_configs_default(capsys):
    """The command names the terms by hand (it does not import k2p.finetune to parse): the list
    and the default must be the registry's and the config's."""
    import re

    from k2p.cli import build_parser, main
    from k2p.finetune.config import REWARD_MODIFIERS, REWARD_TERMS

    with pytest.raises(SystemExit):
        main(["finetune", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    listed = re.search(r"\(terms: ([a-z ]+); modifiers: ([a-z ]+); default ([a-z+]+)\)", text)
    assert listed is not None, text
    assert tuple(listed[1].split()) == REWARD_TERMS and tuple(listed[2].split()) == REWARD_MODIFIERS
    default = build_parser("finetune").parse_args(["finetune", "c.pt", "-o", "r"]).reward
    assert listed[3] == default and RewardSpec.parse(default) == FinetuneConfig().reward


def test_a_run_started_from_another_begins_with_its_weights_and_refuses_another_layout(clone, tmp_path, capsys):
    """``--init RUN``: update 0 of the new run is the old run's policy (actor, critic, log-std and
    observation statistics), which it then trains on; another model layout or another clone is a
    one-line error before any world is made."""
    kw = dict(samples=64, obs="ball", actor="residual", ppo=PPOConfig(update_epochs=2, minibatches=2, value_warmup=0))
    trained = _weights(Runner(small_config(**kw), clone, tmp_path / "a").train())
    started = small_config(**kw, init_from=str(tmp_path / "a"))
    second = Runner(started, clone, tmp_path / "b")
    assert trained.keys() == _weights(second.ckpt).keys()
    assert all(torch.equal(trained[k], v) for k, v in _weights(second.ckpt).items())
    fresh = _weights(Runner(small_config(**kw), clone, tmp_path / "c").ckpt)
    assert not all(torch.equal(trained[k], v) for k, v in fresh.items())  # the run did learn something
    done = second.train()
    assert done.update == 2 and not all(torch.equal(trained[k], v) for k, v in _weights(done).items())
    with pytest.raises(ConfigError, match="was trained with obs 'ball', this run has 'phase'"):
        Runner(small_config(init_from=str(tmp_path / "a" / "checkpoint.pt")), clone, tmp_path / "d")
    other = CloneNet(clone.config)
    with pytest.raises(ConfigError, match="fine-tuned from another clone"):
        Runner(started, other, tmp_path / "e")
    from k2p.cli import main
    from k2p.imitation.checkpoint import save_checkpoint

    save_checkpoint(tmp_path / "clone.pt", clone)
    argv = ["finetune", str(tmp_path / "clone.pt"), "-o", str(tmp_path / "f"), "--init", str(tmp_path / "nowhere")]
    assert main(argv) == 2 and not (tmp_path / "f").exists()
    assert "nowhere: no such file" in capsys.readouterr().err


def test_the_rewards_table_in_the_docs_gives_the_default_weights():
    """docs/finetune.md's table of terms states each term's default weight: it is DEFAULT_WEIGHTS'."""
    from k2p.finetune.config import DEFAULT_WEIGHTS

    text = (Path(__file__).resolve().parents[1] / "docs" / "finetune.md").read_text()
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 3 and cells[0].startswith("`") and cells[0].strip("`") in DEFAULT_WEIGHTS:
            rows[cells[0].strip("`")] = float(cells[-1].replace(",", ""))
    assert rows == DEFAULT_WEIGHTS


def test_a_workers_envs_stepped_together_give_the_rollout_of_each_env_stepped_alone(clone, monkeypatch):
    """A worker steps its envs' world cycles together (``step_simulators``, the hold after the kick
    included); its rollout is, bit for bit, the one of stepping each env's world on its own."""
    import k2p.finetune.vec_env as vec_env
    from k2p.finetune.vec_env import SerialVecEnv

    config = small_config(envs_per_worker=3, steps_per_env=45, reward=RewardSpec(("rnr", "rrr", "fall"), risd=True))
    reference = clone_reference(clone)
    model = build_model(config, clone, 22, reference.kick_cycles)

    def rollout():
        envs = SerialVecEnv(config, reference)
        part = envs.rollout(model, 1, config.steps_per_env)
        envs.close()
        return part

    together = rollout()
    stepped: list[int] = []

    def one_by_one(worlds, actions):
        stepped.append(len(worlds))
        return [w.step(a) for w, a in zip(worlds, actions, strict=True)]

    monkeypatch.setattr(vec_env, "step_simulators", one_by_one)
    alone = rollout()
    assert len(stepped) > config.steps_per_env, "no env held its pose after a kick"
    assert together.infos and repr(together.infos) == repr(alone.infos)
    for name in ("obs", "actions", "log_probs", "values", "rewards", "dones", "last_value"):
        np.testing.assert_array_equal(getattr(together, name), getattr(alone, name), err_msg=name)


def test_a_mixed_run_splits_each_workers_envs_between_the_two_worlds():
    """``--sim mujoco+simspark``: every worker holds as many envs of our world as of the server's,
    one env is always one world, and the T1 (which the server does not have) is refused."""
    from k2p.finetune.worlds import env_simulator, robot_world, world_config

    for workers, envs in ((1, 4), (2, 16), (3, 12)):
        sims = [env_simulator("mujoco+simspark", i, workers) for i in range(workers * envs)]
        for w in range(workers):
            share = sims[w::workers]  # the round-robin share of worker w (vec_env._split)
            assert share.count("mujoco") == share.count("simspark") == envs // 2, (workers, w)
        assert [env_simulator("simspark", i, workers) for i in range(4)] == ["simspark"] * 4
    with pytest.raises(ConfigError, match="one env kicks in one simulator"):
        robot_world(0, "mujoco+simspark")
    with pytest.raises(ConfigError, match="SimSpark has no robot 't1'"):
        FinetuneConfig(sim="mujoco+simspark", world=world_config("t1"))
    with pytest.raises(ConfigError, match="drop risd"):
        FinetuneConfig(sim="mujoco+simspark", reward=RewardSpec(risd=True))


@pytest.mark.slow
@pytest.mark.simspark
def test_a_mixed_runs_world_envs_sample_as_in_a_run_in_our_world_alone(clone, simspark_install):
    """In a ``mujoco+simspark`` worker, envs 0 and 2 kick in our world and 1 and 3 in the server. The
    rollout of our world's envs is, bit for bit, theirs in a run of our world alone (the servers
    beside them change nothing), and the server's envs observe the server's robot and ball."""
    from k2p.finetune.vec_env import SerialVecEnv
    from k2p.motion.simspark import SimSparkWorld
    from k2p.motion.world import KickWorld

    steps = 40
    reference = clone_reference(clone)

    def rollout(sim: str):
        config = small_config(envs_per_worker=4, steps_per_env=steps, sim=sim, obs="state", actor="residual")
        torch.manual_seed(0)  # the same critic for both runs
        model = build_model(config, clone, 22, reference.kick_cycles)
        envs = SerialVecEnv(config, reference)
        try:
            kinds = [type(env.world) for env in envs.group.envs]
            return kinds, envs.rollout(model, 1, steps)
        finally:
            envs.close()

    kinds, mixed = rollout("mujoco+simspark")
    assert kinds == [KickWorld, SimSparkWorld, KickWorld, SimSparkWorld]
    _, alone = rollout("mujoco")
    ours = [0, 2]
    for name in ("obs", "actions", "log_probs", "values", "rewards", "dones"):
        np.testing.assert_array_equal(getattr(mixed, name)[:, ours], getattr(alone, name)[:, ours], err_msg=name)
    # the state observation (joints, torso, ball) of the server's envs is the server's, not our world's
    server = mixed.obs[:, [1, 3]]
    assert np.all(np.isfinite(server)) and not np.allclose(server, alone.obs[:, [1, 3]], atol=1e-3)
