"""Cloning: the published net, repeatable training, checkpoints, ONNX parity, the cloned policy."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from _shared import SHARED

from k2p.imitation.checkpoint import load_checkpoint, save_checkpoint
from k2p.imitation.data import samples_from_arrays
from k2p.imitation.network import CloneConfig, CloneNet
from k2p.imitation.policy import ClonePolicy, torch_evaluator
from k2p.imitation.sampling import sample_on_grid, speed_ratio
from k2p.imitation.train import TrainConfig, evaluate, fit
from k2p.motion.errors import FormatError
from k2p.motion.joints import CYCLE_S, limits_rad, max_speed_rad_s
from k2p.motion.keyframe import KeyframeMotion
from k2p.motion.policy import Observation

torch.set_num_threads(1)  # the test process owns its thread count (the library never sets it); 1 is fastest here

APOLLO = SHARED / "external-keyframes" / "dreamwing3d" / "Apollo_Open_Motion" / "Kick_15M_t0_Right.txt"


def apollo_motion() -> KeyframeMotion:
    """Apollo3D's open 15 m kick (DreamWing txt, reach frames of 20-300 ms)."""
    import warnings

    from k2p.motion.formats import load_motion

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # two targets 0.2 deg beyond a joint range are clipped
        return load_motion(APOLLO, robot_type=0)


def kick_arrays(dt_s: float = 0.02):
    """The Apollo kick as a dataset would hold it: linear interpolation through its frames."""
    from k2p.motion.interpolate import interpolate

    motion = apollo_motion()
    start = motion.target_table_rad(np.zeros(22))[0]
    traj = interpolate(motion, method="linear", dt_s=dt_s, start_q_rad=start)
    t = traj.time_s
    end = (t >= t[-1] - 1e-9).astype(float)
    return t, t / t[-1], traj.q_rad, traj.qd_rad_s(), end


@pytest.fixture(scope="module")
def kick_samples():
    return samples_from_arrays(*kick_arrays(), input="time")


@pytest.fixture(scope="module")
def trained(kick_samples):
    # Mean-error stop only, plain MSE: a quick clone for the tests of checkpoints, export and policy.
    return fit(kick_samples, 0, TrainConfig(target_mae_rad=0.004, target_max_error_rad=0.0, fast_weight=0.0, seed=3))


def test_published_parameter_count():
    net = CloneNet(CloneConfig(robot_type=0, duration_s=1.0))
    assert net.n_parameters() == 5123 == (1 * 75 + 75) + (75 * 50 + 50) + (50 * 23 + 23)
    assert net(torch.zeros(3, 1)).shape == (3, 23)
    net4 = CloneNet(CloneConfig(robot_type=4, duration_s=1.0))
    assert net4(torch.zeros(3, 1)).shape == (3, 25)
    state = CloneNet(CloneConfig(robot_type=0, duration_s=1.0, input="state"))
    assert state.config.n_inputs == 45 and state(torch.zeros(2, 45)).shape == (2, 23)


def test_input_is_normalised_and_clamped_inside_the_module():
    net = CloneNet(CloneConfig(robot_type=0, duration_s=2.0))
    first = net.mlp[0]
    t = torch.tensor([[0.0], [1.0], [2.0], [3.0], [-1.0]])
    h = first((t.clamp(0, 2) - 1.0) / 1.0)
    assert torch.allclose(
        net.mlp[0]((torch.minimum(torch.maximum(t, net.in_lo), net.in_hi) - net.in_offset) / net.in_scale), h
    )
    y = net(t)
    assert torch.equal(y[3], y[2]) and torch.equal(y[4], y[0])  # beyond the motion: its end poses


def test_training_is_repeatable_for_a_seed(kick_samples):
    config = TrainConfig(epochs=150, target_mae_rad=0.0, seed=7, check_every=50)
    a = fit(kick_samples, 0, config).net.state_dict()
    b = fit(kick_samples, 0, config).net.state_dict()
    c = fit(kick_samples, 0, TrainConfig(epochs=150, target_mae_rad=0.0, seed=8, check_every=50)).net.state_dict()
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert not torch.equal(a["mlp.0.weight"], c["mlp.0.weight"])


def test_reaches_a_loose_target_on_a_real_kick(trained, kick_samples):
    # Speed is `k2p bench`'s business, not a test's: no wall-clock bound here.
    assert trained.reached_target and trained.mae_rad <= 0.004
    assert trained.flag_accuracy == 1.0
    mae, max_err, _ = evaluate(trained.net, kick_samples)
    assert mae == pytest.approx(trained.mae_rad)
    # The error is measured against the data, not against itself: a fresh net is far off.
    fresh = fit(kick_samples, 0, TrainConfig(epochs=1, target_mae_rad=0.0)).net
    assert evaluate(fresh, kick_samples)[0] > 10 * trained.mae_rad
    # The cloned path is one the servos can follow (the data's own path is within the limit).
    assert speed_ratio(trained.net) < 1.05


def test_fast_samples_weigh_more_by_their_speed():
    """1 + w·s² per sample, s = the fastest joint step next to it / the speed limit, mean 1."""
    from k2p.imitation.train import fast_sample_weights

    limit_step = max_speed_rad_s(0)[0] * CYCLE_S
    steps = np.array([0.0, 0.0, 1.0, 1.0, 0.5, 0.0, 0.0]) * limit_step  # joint 0 only
    q = np.zeros((len(steps) + 1, 22))
    q[1:, 0] = np.cumsum(steps)
    t = np.arange(len(q)) * CYCLE_S
    samples = samples_from_arrays(t, t / t[-1], q, np.gradient(q, t, axis=0), (t >= t[-1]).astype(float))
    w = fast_sample_weights(samples, 0, 20.0)
    assert w.mean() == pytest.approx(1.0)
    s = np.array([0, 0, 1, 1, 1, 0.5, 0, 0])  # the faster of the steps into and out of each sample
    np.testing.assert_allclose(w / w[0], 1 + 20 * s**2)


def test_the_stop_waits_for_the_largest_error(kick_samples):
    """With a bound on the largest error the run goes on past the mean target until it holds."""
    mean_only = fit(kick_samples, 0, TrainConfig(target_mae_rad=0.005, target_max_error_rad=0.0, seed=1))
    assert mean_only.reached_target and mean_only.max_error_rad > 0.06
    bound = 0.06
    both = fit(kick_samples, 0, TrainConfig(target_mae_rad=0.005, target_max_error_rad=bound, seed=1))
    assert both.reached_target and both.max_error_rad <= bound and both.mae_rad <= 0.005
    assert both.epochs > mean_only.epochs


def test_checkpoint_round_trip(tmp_path, trained):
    path = tmp_path / "clone.pt"
    save_checkpoint(path, trained.net, meta={"seed": 3})
    clone = load_checkpoint(path)
    assert clone.config == trained.net.config and clone.meta == {"seed": 3}
    x = torch.linspace(-0.1, trained.net.config.duration_s + 0.1, 57)[:, None]
    assert torch.equal(clone.net(x), trained.net.eval()(x))
    assert torch.load(path, weights_only=True)["kind"] == "k2p-clone"
    assert [p.name for p in tmp_path.iterdir()] == ["clone.pt"]  # atomic: no temporary left


def test_corrupt_and_mismatched_checkpoints_give_one_line_errors(tmp_path, trained):
    good = tmp_path / "clone.pt"
    save_checkpoint(good, trained.net)
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes(good.read_bytes()[: len(good.read_bytes()) // 2])
    with pytest.raises(FormatError, match=r"corrupt\.pt: not a complete torch checkpoint") as err:
        load_checkpoint(corrupt)
    assert "inline_container" not in str(err.value) and "PytorchStreamReader" not in str(err.value)
    with pytest.raises(FormatError, match="no such file"):
        load_checkpoint(tmp_path / "missing.pt")
    # A pickled object needs weights_only=False: refused, not executed.
    evil = tmp_path / "evil.pt"
    torch.save({"kind": "k2p-clone", "obj": _Opaque()}, evil)
    with pytest.raises(FormatError, match="holds Python objects other than tensors") as err:
        load_checkpoint(evil)
    assert "weights_only" not in str(err.value) and "Weights only" not in str(err.value)
    # Weights of a different net than the config describes.
    payload = torch.load(good, weights_only=True)
    other = CloneNet(CloneConfig(robot_type=0, duration_s=1.0, hidden=(60, 50)))
    payload["state_dict"] = other.state_dict()
    mismatched = tmp_path / "mismatched.pt"
    torch.save(payload, mismatched)
    with pytest.raises(FormatError, match=r"mlp\.0\.weight has shape \(60, 1\).*needs \(75, 1\)") as err:
        load_checkpoint(mismatched)
    assert "\n" not in str(err.value)
    payload["kind"] = "rollout"
    torch.save(payload, wrong := tmp_path / "wrong.pt")
    with pytest.raises(FormatError, match="kind is 'rollout'"):
        load_checkpoint(wrong)


class _Opaque:
    pass


@pytest.fixture(scope="module")
def onnx_file(tmp_path_factory, trained):
    from k2p.imitation.onnx_export import export_onnx

    folder = tmp_path_factory.mktemp("onnx")
    export_onnx(trained.net, folder / "kick.onnx")
    return folder / "kick.onnx"


def test_a_broken_onnx_file_is_one_line_that_says_why(tmp_path):
    from k2p.imitation.onnx_export import onnx_config
    from k2p.imitation.policy import onnx_evaluator

    bad = tmp_path / "bad.onnx"
    bad.write_bytes(b"not a protobuf at all")
    for read in (onnx_config, onnx_evaluator):
        with pytest.raises(FormatError) as err:
            read(bad)
        text = str(err.value)
        assert text.startswith(f"{bad}: ") and "\n" not in text
        reason = text.split("(", 1)[1].split(")")[0]
        assert ": " in reason, text  # the library's own message, not only its exception type


def test_onnx_matches_torch_on_1000_inputs_with_a_dynamic_batch(onnx_file, trained):
    import onnx
    import onnxruntime as ort

    from k2p.imitation.onnx_export import INPUT_NAME, onnx_config

    assert [p.name for p in onnx_file.parent.iterdir()] == ["kick.onnx"]  # no side file with the weights
    model = onnx.load(str(onnx_file))
    assert model.graph.input[0].type.tensor_type.shape.dim[0].dim_param  # symbolic batch
    assert onnx_config(onnx_file) == trained.net.config
    session = ort.InferenceSession(str(onnx_file), providers=["CPUExecutionProvider"])
    rng = np.random.default_rng(0)
    x = rng.uniform(-0.2, trained.net.config.duration_s + 0.2, (1000, 1)).astype(np.float32)
    with torch.no_grad():
        expected = trained.net(torch.from_numpy(x)).numpy()
    got = session.run(None, {INPUT_NAME: x})[0]
    assert got.shape == (1000, 23)
    np.testing.assert_allclose(got, expected, atol=1e-5, rtol=0)
    one = session.run(None, {INPUT_NAME: x[:1]})[0]
    np.testing.assert_allclose(one, expected[:1], atol=1e-5, rtol=0)


def _kinematic_run(policy: ClonePolicy, q0: np.ndarray, steps: int) -> np.ndarray:
    """Joint angles under the server's actuation (one-cycle delay, speed clamp, stops) with
    ideal servos: the world's timing without its dynamics."""
    from k2p.motion.world.actuation import Actuation

    act = Actuation(policy.robot_type)
    lo, hi = limits_rad(policy.robot_type)
    q = q0.copy()
    zeros3 = np.zeros(3)
    out = [q.copy()]
    qd = np.zeros_like(q)
    for n in range(steps):
        obs = Observation(n * CYCLE_S, n, q.copy(), qd.copy(), zeros3, np.array([1.0, 0, 0, 0]), zeros3, zeros3, zeros3)
        if n == 0:
            policy.reset(obs)
        action = policy.act(obs)
        v = act.advance(action.joint_velocity_rad_s, q)
        q_new = np.clip(q + v * CYCLE_S, lo, hi)
        qd = (q_new - q) / CYCLE_S
        q = q_new
        out.append(q.copy())
    return np.array(out)


def test_cloned_policy_reproduces_the_kick_under_the_servers_timing(trained, kick_samples):
    policy = ClonePolicy(trained.net.config, torch_evaluator(trained.net))
    t = kick_samples.x[:, 0]
    q_run = _kinematic_run(policy, kick_samples.q_rad[0], len(t) - 1)
    err = np.abs(q_run[: len(t)] - kick_samples.q_rad)
    assert err.mean() < 3 * trained.mae_rad
    commands = np.diff(q_run, axis=0) / CYCLE_S
    assert np.all(np.abs(commands) <= max_speed_rad_s(0) + 1e-9)


def test_the_flag_ends_the_motion(trained):
    policy = ClonePolicy(trained.net.config, torch_evaluator(trained.net))
    duration = trained.net.config.duration_s
    zeros3 = np.zeros(3)

    def done_at(t: float) -> bool:
        obs = Observation(
            t, round(t / CYCLE_S), np.zeros(22), np.zeros(22), zeros3, np.array([1.0, 0, 0, 0]), zeros3, zeros3, zeros3
        )
        return policy.act(obs).done

    assert not done_at(0.0) and not done_at(duration / 2)
    grid = sample_on_grid(trained.net)
    assert grid.time_s[-1] == pytest.approx(duration, abs=CYCLE_S + 1e-9)
    assert done_at(duration + 2 * CYCLE_S)


def _commands(policy, q0: np.ndarray, steps: int) -> np.ndarray:
    """The commands a policy sends in the kinematic loop of ``_kinematic_run``."""
    sent = []

    class Spy:
        robot_type, joint_names = policy.robot_type, policy.joint_names

        def reset(self, obs):
            policy.reset(obs)

        def act(self, obs):
            action = policy.act(obs)
            sent.append((action.joint_velocity_rad_s, action.done))
            return action

    _kinematic_run(Spy(), q0, steps)
    return sent


def test_keyframe_export_replays_the_network(tmp_path, trained, kick_samples):
    from k2p.imitation.keyframe_export import clone_to_motion
    from k2p.motion.formats import load_motion, save_motion
    from k2p.motion.player import KeyframePlayer

    motion = clone_to_motion(trained.net, name="clone")
    grid = sample_on_grid(trained.net)
    assert len(motion.frames) == grid.end_index - 1
    assert all(f.duration_s == CYCLE_S for f in motion.frames)
    path = tmp_path / "clone.kf.toml"
    save_motion(motion, path)
    loaded = load_motion(path)
    assert loaded.execution == motion.execution and loaded.robot_type == 0
    table = loaded.target_table_rad(np.zeros(22))
    lo, hi = limits_rad(0)
    np.testing.assert_allclose(table, np.clip(grid.q_rad[2:], lo, hi), atol=1e-9)
    # Played by the keyframe player, the file sends the network's commands, cycle for cycle,
    # through the motion and the hold after it.
    steps = len(motion.frames) + 10
    q0 = kick_samples.q_rad[0]
    from_net = _commands(ClonePolicy(trained.net.config, torch_evaluator(trained.net)), q0, steps)
    from_file = _commands(KeyframePlayer(loaded), q0, steps)
    for (v_net, done_net), (v_file, done_file) in zip(from_net, from_file, strict=True):
        assert done_net == done_file
        np.testing.assert_allclose(v_net, v_file, atol=1e-4)  # float32 net: ~1e-7 rad / 0.02 s
    assert from_net[len(motion.frames)][1] and not from_net[len(motion.frames) - 1][1]


@pytest.fixture(scope="module")
def dataset_file(tmp_path_factory):
    from k2p.motion.dataset import build_dataset, save_dataset
    from k2p.motion.interpolate import interpolate

    path = tmp_path_factory.mktemp("data") / "apollo.npz"
    save_dataset(build_dataset(interpolate(apollo_motion(), method="executed"), source_path=APOLLO), path)
    return path


@pytest.fixture(scope="module")
def cli_clone(tmp_path_factory, dataset_file):
    import contextlib
    import io
    import json

    from k2p.cli import main

    ckpt = tmp_path_factory.mktemp("clone") / "clone.pt"
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(
            [
                "clone",
                str(dataset_file),
                "-o",
                str(ckpt),
                "--seed",
                "1",
                "--target-mae",
                "0.006",
                "--target-max-error",
                "0",
                "--fast-weight",
                "0",
                "--targets",
                "dataset",
                "--json",
            ]
        )
    assert code == 0
    return ckpt, json.loads(out.getvalue())


def test_clone_command(cli_clone, dataset_file):
    ckpt, figures = cli_clone
    assert figures["parameters"] == 5123 and figures["architecture"] == "type 0, input time, 1-75-50-23"
    assert figures["reached_target"] and figures["mae_rad"] <= 0.006 and figures["wall_s"] > 0
    assert figures["seed"] == 1 and figures["threads"] == 1 and figures["targets"] == "dataset"
    clone = load_checkpoint(ckpt)
    assert clone.meta["training"]["mae_rad"] == figures["mae_rad"]
    assert clone.config.source == str(dataset_file)


def test_info_describes_a_checkpoint(cli_clone, capsys):
    import json

    from k2p.cli import main

    ckpt, figures = cli_clone
    assert main(["info", str(ckpt), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["kind"] == "checkpoint" and info["parameters"] == 5123 and info["mae_rad"] == figures["mae_rad"]


def test_export_command(tmp_path, cli_clone, capsys):
    import json

    from k2p.cli import main

    ckpt, _ = cli_clone
    onnx_path = tmp_path / "kick.onnx"
    assert main(["export", str(ckpt), "-o", str(onnx_path)]) == 0
    out = capsys.readouterr().out
    assert onnx_path.is_file() and out.count("\n") == 1 and "one file" in out
    kf = tmp_path / "kick.kf.toml"
    assert main(["export", str(ckpt), "-o", str(kf), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["frames"] == sample_on_grid(load_checkpoint(ckpt).net).end_index - 1 and kf.is_file()

    bad = tmp_path / "bad.pt"
    bad.write_text("not a checkpoint")
    assert main(["export", str(bad), "-o", str(tmp_path / "x.onnx")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("k2p export: error: ") and "bad.pt" in err and "\n" not in err


def test_checkpoint_onnx_and_keyframes_kick_alike_in_the_world(tmp_path, trained, onnx_file):
    """The three forms of one clone, loaded as ``k2p eval`` loads them, drive the MuJoCo world
    along the same joint path (a fall amplifies float32 differences, so the path is compared,
    not the ball's chaotic end)."""
    from k2p.imitation.keyframe_export import clone_to_motion
    from k2p.motion.episode import run_episode
    from k2p.motion.formats import save_motion
    from k2p.motion.sources import load_source
    from k2p.motion.world.kick_world import KickWorld

    ckpt = tmp_path / "clone.pt"
    save_checkpoint(ckpt, trained.net)
    save_motion(clone_to_motion(trained.net), tmp_path / "kick.kf.toml")
    world = KickWorld()
    paths = []
    for path in (ckpt, onnx_file, tmp_path / "kick.kf.toml"):
        source = load_source(path)
        make_policy, robot_type = source.make_policy, source.robot_type
        assert robot_type == 0
        paths.append(run_episode(world, make_policy(), max_time_s=2.0, ball_offset_m=(0.0, 0.0)).q_rad)
    assert np.abs(paths[0][-1] - paths[0][0]).max() > 0.5  # it moved
    for other in paths[1:]:
        assert np.abs(other - paths[0]).max() < 1e-3


def test_state_samples_look_two_cycles_ahead_and_noise_only_the_state():
    from k2p.imitation.data import augment_state

    t, phase, q, qd, end = kick_arrays()
    s = samples_from_arrays(t, phase, q, qd, end, input="state")
    assert s.x.shape == (len(t), 45)
    np.testing.assert_allclose(s.q_rad[:-2], q[2:])  # the pose a command sent at t reaches
    np.testing.assert_allclose(s.x[:, 1:23], q)
    aug = augment_state(s, copies=3, seed=1)
    assert aug.n == 4 * s.n
    np.testing.assert_array_equal(aug.x[:, 0], np.tile(s.x[:, 0], 4))  # time is not perturbed
    np.testing.assert_array_equal(aug.q_rad, np.tile(s.q_rad, (4, 1)))  # nor the targets
    noise = aug.x[s.n :, 1:23] - np.tile(s.x[:, 1:23], (3, 1))
    assert 0.15 < noise.std() < 0.25  # 0.2 rad by default


def test_world_command_path_reproduces_the_keyframe_players_commands():
    """Replayed with the clone's law (as one-cycle reach frames), the world-command path makes
    the same commands as the keyframe player in the nominal world trial, so the same motion."""
    from k2p.imitation.targets import training_arrays, world_command_arrays
    from k2p.motion.episode import run_episode
    from k2p.motion.formats import load_motion
    from k2p.motion.keyframe import Execution, Keyframe
    from k2p.motion.player import KeyframePlayer
    from k2p.motion.world.kick_world import KickWorld

    motion = load_motion(SHARED / "external-keyframes" / "fcportugal" / "slot" / "r0" / "Kick_Motion.xml")
    arrays = world_command_arrays(motion)
    end = int(np.flatnonzero(arrays.end_flag > 0.5)[0])
    assert end == KeyframePlayer(motion).total_cycles + 1 and arrays.targets == "world"
    frames = tuple(
        Keyframe(CYCLE_S, dict(zip(motion.joint_names, row, strict=True))) for row in arrays.q_rad[2 : end + 1]
    )
    replay = KeyframeMotion(frames, robot_type=0, execution=Execution.REACH)
    world = KickWorld()
    steps = (end + 10) * CYCLE_S
    a = run_episode(world, KeyframePlayer(motion), max_time_s=steps, ball_offset_m=(0.0, 0.0))
    b = run_episode(world, KeyframePlayer(replay), max_time_s=steps, ball_offset_m=(0.0, 0.0))
    # Until the motion's end; afterwards the player holds its last frame's target and the clone
    # the pose of its last command (docs/cloning.md).
    active = end - 1
    np.testing.assert_allclose(b.joint_velocity_cmd_rad_s[:active], a.joint_velocity_cmd_rad_s[:active], atol=1e-9)
    np.testing.assert_allclose(b.q_rad[: active + 1], a.q_rad[: active + 1], atol=1e-9)
    # The kinematic dataset path, replayed the same way, moves differently in the world.
    from k2p.motion.dataset import build_dataset
    from k2p.motion.interpolate import interpolate

    dataset = build_dataset(interpolate(motion))
    kin = training_arrays(dataset, "dataset").q_rad
    frames = tuple(Keyframe(CYCLE_S, dict(zip(motion.joint_names, row, strict=True))) for row in kin[2 : end + 1])
    c = run_episode(
        world,
        KeyframePlayer(KeyframeMotion(frames, robot_type=0, execution=Execution.REACH)),
        max_time_s=steps,
        ball_offset_m=(0.0, 0.0),
    )
    assert np.abs(c.q_rad[: active + 1] - a.q_rad[: active + 1]).max() > 0.01


@pytest.mark.slow
def test_the_clone_of_the_default_kick_kicks_like_it():
    """docs/cloning.md, "Results": over the 100-kick protocol (same seeds), the clones of the
    default kick (default recipe, weight seeds 0-2, one thread) kick at 100 % like the keyframes,
    without a fall, 85-92 % as far (measured: 88.2-89.3 %: the clone follows the kick's kinematic
    path, which, like its 20 ms replay, meets the ball later than the keyframe player). Every run
    trains all 20,000 epochs and ends with the mean error at its 0.0001 rad target (0.00004,
    0.00003 and 0.000102 rad) and the largest above the 0.005 target (0.0080, 0.0080 and 0.0096 rad
    on the machine of docs/cloning.md; the largest error depends on the CPU's rounding)."""
    from k2p.imitation.data import samples_from_training_arrays
    from k2p.imitation.policy import ClonePolicy
    from k2p.imitation.targets import training_arrays
    from k2p.motion.dataset import build_dataset
    from k2p.motion.evaluate import evaluate as run_protocol
    from k2p.motion.formats import load_motion
    from k2p.motion.interpolate import interpolate
    from k2p.motion.player import KeyframePlayer

    path = Path(__file__).resolve().parents[1] / "keyframes" / "k2p_kick_right.kf.toml"
    motion = load_motion(path)
    samples = samples_from_training_arrays(training_arrays(build_dataset(interpolate(motion), source_path=path)))
    assert samples.n > 100
    keyframe = run_protocol(lambda: KeyframePlayer(motion), trials=100, seed=0, workers=2)
    for seed in (0, 1, 2):
        config = TrainConfig(seed=seed)
        result = fit(samples, motion.robot_type, config)
        assert not result.reached_target, (seed, result.epochs, result.max_error_rad)
        assert result.reached_target or result.epochs == config.epochs
        assert result.mae_rad <= 1.1 * config.target_mae_rad, (seed, result.mae_rad)
        # above the 0.005 target, of the order docs/cloning.md gives; the figure itself follows the
        # CPU's float rounding over 20,000 epochs (seed 2: 0.0096 rad on one machine, 0.0058 on another)
        assert 0.005 < result.max_error_rad < 0.012, (seed, result.max_error_rad)
        net = result.net.eval()
        clone = run_protocol(
            lambda net=net: ClonePolicy(net.config, torch_evaluator(net)), trials=100, seed=0, workers=2
        )
        assert clone.accuracy == keyframe.accuracy == 1.0 and clone.fall_rate == 0.0, (seed, clone.summary_line())
        share = clone.distance_mean_m / keyframe.distance_mean_m
        assert 0.85 <= share <= 0.92, (seed, share)  # docs/cloning.md: 88.2–89.3 %
