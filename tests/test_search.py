"""k2p tune: fitness maths, parameter application (UT and native), optimiser wiring and seeded
repeats on a synthetic objective, the journal's resume after SIGKILL, and the CLI's errors."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from _cli_errors import cli_error
from _formats_files import external, ut_params
from _search_synthetic import run as synthetic_run

from k2p.finetune.search.fitness import FitnessConfig, fitness, trial_score
from k2p.finetune.search.optimizers import OPTIMIZERS, BudgetSpent, OptimizerConfig, optimize
from k2p.finetune.search.space import FrameSpace, UtSpace, parse_spec, space_for
from k2p.motion.errors import ConfigError
from k2p.motion.formats import load_motion
from k2p.motion.report import TrialResult
from k2p.motion.sources import SourceOptions

REPO = Path(__file__).resolve().parents[1]
KICK_SKL = "utaustinvilla/skills/kick.skl"
NATIVE = REPO / "keyframes" / "k2p_kick_right.kf.toml"


def _trial(d, lat=0.0, counted=True, fell=False):
    return TrialResult(d, lat, 0.1, 3.0, counted, fell)


# ---- fitness ------------------------------------------------------------------------------


def test_fitness_by_hand():
    # kappa 0.5, P 5, lambda 0.5: scores 4 - 0.1 = 3.9, 6 - 0.2 = 5.8, and -5 (missed), -5 (fell)
    results = [_trial(4.0, 0.2), _trial(6.0, -0.4), _trial(5.0, counted=False), _trial(7.0, fell=True)]
    f = fitness(results, FitnessConfig(trials=4))
    # mean = (3.9 + 5.8 - 10) / 4 = -0.075; deviations 3.975, 5.875, -4.925, -4.925
    var = (3.975**2 + 5.875**2 + 2 * 4.925**2) / 4  # (15.800625 + 34.515625 + 48.51125) / 4 = 24.706875
    assert f.score_mean == pytest.approx(-0.075)
    assert f.score_std == pytest.approx(math.sqrt(var))
    assert f.value == pytest.approx(-0.075 - 0.5 * 4.9706011, abs=1e-6)  # sqrt(24.706875) = 4.9706011
    assert f.failures == 2 and f.trials == 4
    assert f.distance_mean_m == pytest.approx(5.5)


def test_trial_score_and_weights():
    config = FitnessConfig(failure_penalty_m=8.0, lateral_weight=2.0, std_weight=0.0)
    assert trial_score(_trial(3.0, -0.5), config) == pytest.approx(2.0)
    assert trial_score(_trial(3.0, counted=False), config) == -8.0
    same = fitness([_trial(2.0), _trial(2.0)], config)
    assert same.value == pytest.approx(2.0) and same.score_std == 0.0


@pytest.mark.parametrize("bad", [{"trials": 0}, {"std_weight": -1.0}, {"failure_penalty_m": float("nan")}])
def test_fitness_config_is_validated(bad):
    with pytest.raises(ConfigError):
        FitnessConfig(**bad)


# ---- parameters applied to motions -------------------------------------------------------


@pytest.fixture(scope="module")
def ut_space():
    return UtSpace(external(KICK_SKL), tuple(ut_params(0)), "SKILL_KICK_RIGHT_LEG", ("kick_p1", "kick_p13=-8:0"))


def test_ut_base_values_give_the_file_motion(ut_space):
    base = load_motion(external(KICK_SKL), params=ut_params(0), skill="SKILL_KICK_RIGHT_LEG")
    assert ut_space.motion(ut_space.base) == base
    assert ut_space.names == ("kick_p1", "kick_p13")
    p1 = -19.557993714343954
    assert ut_space.parameters[0].low == pytest.approx(p1 - abs(p1) / 2)
    assert (ut_space.parameters[1].low, ut_space.parameters[1].high) == (-8.0, 0.0)


def test_ut_parameter_changes_the_targets_it_names(ut_space):
    base = ut_space.motion(ut_space.base)
    moved = ut_space.motion(np.array([-10.0, -2.0]))
    # state 14: settar EFF_LL3 ( 50 + $kick_p1 ), reflected onto the right hip pitch
    k = next(
        i
        for i, f in enumerate(base.frames)
        if f.targets_rad.get("rlj3") == pytest.approx(math.radians(50 - 19.557993714343954))
    )
    assert moved.frames[k].targets_rad["rlj3"] == pytest.approx(math.radians(40.0))
    # state 9: EFF_LL2 ( 12 + $kick_p13 ), mirrored: the right leg's hip roll is −(12 + p13)
    j = next(
        i
        for i, f in enumerate(moved.frames)
        if "rlj2" in f.targets_rad and f.targets_rad["rlj2"] == pytest.approx(math.radians(-10.0))
    )
    assert base.frames[j].targets_rad["rlj2"] == pytest.approx(math.radians(-(12 - 4.139927460294173)))
    changed = [i for i, (a, b) in enumerate(zip(base.frames, moved.frames, strict=True)) if a != b]
    assert changed == sorted({k, j})


def test_ut_written_parameter_file_reproduces_the_motion(ut_space, tmp_path):
    values = np.array([-12.5, -1.25])
    out = tmp_path / "tuned.txt"
    ut_space.save(values, out, "a test")
    again = load_motion(external(KICK_SKL), params=[*ut_params(0), out], skill="SKILL_KICK_RIGHT_LEG")
    assert again == ut_space.motion(values)


def test_ut_unknown_parameter_is_named():
    with pytest.raises(ConfigError, match=r"does not use \$kick_p99; it uses .*kick_p1"):
        UtSpace(external(KICK_SKL), tuple(ut_params(0)), None, ("kick_p99",))


def test_native_offsets_and_durations(tmp_path):
    motion = load_motion(NATIVE)
    space = FrameSpace(motion, ("3.rlj3", "3.duration_s", "1.rlj4=-5:5", "4.rlj5=-200:200"))
    assert space.motion(space.base) == motion
    new = space.motion(np.array([5.0, 0.26, -3.0, -150.0]))
    f1, f3, f4 = new.frames[0], new.frames[2], new.frames[3]
    assert f3.targets_rad["rlj3"] == pytest.approx(motion.frames[2].targets_rad["rlj3"] + math.radians(5.0))
    assert f3.duration_s == pytest.approx(0.26)
    # an offset adds to the frame's target, or to the standing -40 deg carried over where it sets none
    knee_rad = motion.frames[0].targets_rad.get("rlj4", math.radians(-40.0))
    assert f1.targets_rad["rlj4"] == pytest.approx(knee_rad - math.radians(3.0))
    assert f4.targets_rad["rlj5"] == pytest.approx(math.radians(-45.0))  # clamped to the ankle's range
    assert space.motion(np.array([0.0, 0.27, 0.0, 0.0])).frames[2].duration_s == pytest.approx(0.28)
    out = tmp_path / "tuned.kf.toml"
    space.save(np.array([5.0, 0.26, -3.0, 0.0]), out, "tuned in a test")
    assert load_motion(out) == space.motion(np.array([5.0, 0.26, -3.0, 0.0]))


@pytest.mark.parametrize(
    "spec, message",
    [
        ("12.rlj3", "frame F in 1..10"),
        ("2.xyz", "not on a type-0 Nao"),
        ("3.rlj3=1:0", "LOW < HIGH"),
        ("3.rlj3=a:b", "two numbers"),
        ("3.duration_s=0.5:0.9", "outside the bounds"),
    ],
)
def test_native_bad_specs(spec, message):
    with pytest.raises(ConfigError, match=message):
        FrameSpace(load_motion(NATIVE), (spec,))


def test_parse_spec():
    assert parse_spec("kick_p1") == ("kick_p1", None)
    assert parse_spec("kick_p1=-3:4.5") == ("kick_p1", (-3.0, 4.5))


# ---- optimisers on a cheap synthetic objective -------------------------------------------


def _quadratic_run(name: str, seed: int, budget: int = 40):
    seen: list[np.ndarray] = []
    centre = np.array([0.2, 0.7, 0.4])

    def loss(units):
        out = []
        for u in units:
            if len(seen) >= budget:
                raise BudgetSpent
            seen.append(np.array(u))
            out.append(float(np.sum((u - centre) ** 2)))
        return np.array(out)

    optimize(loss, np.full(3, 0.5), OptimizerConfig(name, budget, seed))
    return np.array(seen), centre


@pytest.mark.parametrize("name", OPTIMIZERS)
def test_optimizer_seeded_repeat_and_progress(name):
    a, centre = _quadratic_run(name, 3)
    b, _ = _quadratic_run(name, 3)
    c, _ = _quadratic_run(name, 4)
    assert len(a) == 40 and np.array_equal(a, b)
    assert not np.array_equal(a, c)
    start = float(np.sum((0.5 - centre) ** 2))  # 0.14
    assert min(float(np.sum((u - centre) ** 2)) for u in a) < 0.5 * start
    assert np.all((a >= 0) & (a <= 1))


@pytest.mark.parametrize("name", OPTIMIZERS)
def test_tune_loop_budget_best_and_journal(name, tmp_path):
    result = synthetic_run(tmp_path / "h.json", tmp_path / "best.txt", name, 12)
    data = json.loads((tmp_path / "h.json").read_text())
    assert result.evaluations == 12 and len(data["evaluations"]) == 13 and data["done"]
    assert data["evaluations"][0]["role"] == "base"
    best = max(data["evaluations"], key=lambda e: e["fitness"]["value"])
    assert result.best == best and best["fitness"]["value"] >= result.base["fitness"]["value"]
    written = [float(v) for v in (tmp_path / "best.txt").read_text().split()]
    assert written == pytest.approx(list(best["values"].values()))
    again = synthetic_run(tmp_path / "h2.json", tmp_path / "best2.txt", name, 12)
    assert again.best == result.best


def test_resume_of_a_finished_run_replays_everything(tmp_path):
    first = synthetic_run(tmp_path / "h.json", tmp_path / "o.txt", "cma", 10)
    again = synthetic_run(tmp_path / "h.json", tmp_path / "o.txt", "cma", 10, resume=True)
    assert again.replayed == 11 and again.best == first.best


def test_resume_refuses_another_run(tmp_path):
    synthetic_run(tmp_path / "h.json", tmp_path / "o.txt", "cma", 4)
    with pytest.raises(ConfigError, match="other settings .*optimizer"):
        synthetic_run(tmp_path / "h.json", tmp_path / "o.txt", "sa", 4, resume=True)


@pytest.mark.parametrize(
    "name", ["cma", pytest.param("ga", marks=pytest.mark.slow), pytest.param("sa", marks=pytest.mark.slow)]
)
def test_resume_after_sigkill_ends_where_an_uninterrupted_run_does(name, tmp_path):
    """Kill the search with SIGKILL part-way, resume it, and compare with a run never killed."""
    budget = 16
    synthetic_run(tmp_path / "whole.json", tmp_path / "whole.txt", name, budget)
    script = Path(__file__).with_name("_search_synthetic.py")
    history = tmp_path / "killed.json"
    env = {**os.environ, "PYTHONPATH": str(script.parent)}
    proc = subprocess.Popen(
        [sys.executable, str(script), str(history), str(tmp_path / "killed.txt"), name, str(budget), "0.05"], env=env
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if history.exists() and len(json.loads(history.read_text())["evaluations"]) >= 6:
            break
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    partial = json.loads(history.read_text())
    assert 6 <= len(partial["evaluations"]) < budget + 1 and "done" not in partial
    subprocess.run(
        [sys.executable, str(script), str(history), str(tmp_path / "killed.txt"), name, str(budget)],
        env=env,
        check=True,
    )
    whole = json.loads((tmp_path / "whole.json").read_text())
    resumed = json.loads(history.read_text())
    strip = lambda d: [{k: v for k, v in e.items()} for e in d["evaluations"]]
    assert strip(resumed) == strip(whole)
    assert resumed["best"] == whole["best"]
    assert (tmp_path / "killed.txt").read_text() == (tmp_path / "whole.txt").read_text()


# ---- the command line --------------------------------------------------------------------


def test_cli_errors_are_one_line(tmp_path, capsys):
    skl = str(external(KICK_SKL))
    params = [str(p) for p in ut_params(0)]
    assert "does not use $kick_p99" in cli_error(
        ["tune", skl, "--params", *params, "--search", "kick_p99", "-o", str(tmp_path / "o.txt")], capsys
    )
    assert "--search: name the frame parameters" in cli_error(
        ["tune", str(NATIVE), "-o", str(tmp_path / "o.kf.toml")], capsys
    ).replace("--params", "--search")
    assert "budget must be" in cli_error(
        ["tune", str(NATIVE), "--search", "2.rlj3", "--budget", "0", "-o", str(tmp_path / "o.kf.toml")], capsys
    )
    assert "no such file" in cli_error(["tune", str(tmp_path / "none.skl"), "-o", str(tmp_path / "o")], capsys)


def test_tune_reads_its_source_with_the_shared_options(tmp_path, capsys):
    """--strict, --from and --robot-type mean what they mean for every command that reads a keyframe file."""
    skl = str(external(KICK_SKL))
    params, out = [str(p) for p in ut_params(0)], str(tmp_path / "o")
    assert "outside its range" in cli_error(["tune", skl, "--params", *params, "--strict", "-o", out], capsys)
    assert "bad XML" in cli_error(["tune", str(NATIVE), "--from", "fcp", "--search", "2.rlj3", "-o", out], capsys)
    renamed = tmp_path / "kick.txt"
    renamed.write_bytes(Path(skl).read_bytes())
    options = SourceOptions(fmt="ut", params=tuple(ut_params(0)), skill="SKILL_KICK_RIGHT_LEG", robot_type=2)
    space = space_for(renamed, (), options)
    assert isinstance(space, UtSpace) and space.robot_type == 2 and "kick_p1" in space.names


def test_tune_cli_end_to_end_small(tmp_path, capsys):
    """A real (tiny) search in the kick world: 2 candidates of 1 kick each plus the base."""
    from k2p.cli import main

    out = tmp_path / "tuned.kf.toml"
    assert (
        main(
            [
                "tune",
                str(NATIVE),
                "--search",
                "4.rlj3=-3:3",
                "--optimizer",
                "sa",
                "--budget",
                "2",
                "--trials-per-eval",
                "1",
                "--workers",
                "1",
                "-o",
                str(out),
                "--json",
            ]
        )
        == 0
    )
    summary = json.loads(capsys.readouterr().out)
    assert summary["evaluations"] == 2 and summary["base"]["distance_mean_m"] > 1.0
    assert load_motion(out).robot_type == 0
    history = json.loads(Path(f"{out}.history.json").read_text())
    assert len(history["evaluations"]) == 3


@pytest.mark.simspark
def test_tune_in_simspark_smallest(simspark_install, tmp_path, capsys):
    """The same search loop in the league's server: the base and one candidate, one kick each."""
    from k2p.cli import main

    out = tmp_path / "tuned.txt"
    argv = [
        "tune",
        str(external(KICK_SKL)),
        "--params",
        *map(str, ut_params(0)),
        "--skill",
        "SKILL_KICK_RIGHT_LEG",
        "--search",
        "kick_p1",
        "--optimizer",
        "sa",
        "--budget",
        "1",
        "--trials-per-eval",
        "1",
        "--workers",
        "1",
        "--sim",
        "simspark",
        "-o",
        str(out),
        "--json",
    ]
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["evaluations"] == 1 and summary["base"]["distance_mean_m"] > 2.0
    assert json.loads(Path(f"{out}.history.json").read_text())["header"]["sim"] == "simspark"


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


@pytest.mark.slow
def test_cli_resume_after_sigkill_with_worker_processes(tmp_path):
    """The real command with 2 worker processes, killed and resumed, against an unkilled run;
    the killed run's workers go away with it."""
    base = [
        sys.executable,
        "-m",
        "k2p.cli",
        "tune",
        str(NATIVE),
        "--search",
        "4.rlj3=-4:4",
        "4.rlj5=-6:6",
        "--optimizer",
        "cma",
        "--popsize",
        "4",
        "--budget",
        "8",
        "--trials-per-eval",
        "2",
        "--workers",
        "2",
    ]
    subprocess.run([*base, "-o", str(tmp_path / "whole.kf.toml")], check=True, capture_output=True)
    out = tmp_path / "killed.kf.toml"
    history = Path(f"{out}.history.json")
    proc = subprocess.Popen([*base, "-o", str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and not (
        history.exists() and len(json.loads(history.read_text())["evaluations"]) >= 5
    ):
        time.sleep(0.05)
    workers = _children(proc.pid)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert len(json.loads(history.read_text())["evaluations"]) < 9
    subprocess.run([*base, "-o", str(out), "--resume"], check=True, capture_output=True)
    whole = json.loads((tmp_path / "whole.kf.toml.history.json").read_text())
    resumed = json.loads(history.read_text())
    assert resumed["evaluations"] == whole["evaluations"]
    assert out.read_text() == (tmp_path / "whole.kf.toml").read_text()
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and any(Path(f"/proc/{w}").exists() for w in workers):
        time.sleep(0.1)
    assert not any(Path(f"/proc/{w}").exists() for w in workers)
