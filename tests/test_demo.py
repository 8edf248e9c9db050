"""``k2p demo``: the comparison table's figures, the content-checked stage stamps, the pipeline on
tiny budgets (reuse, reruns after an edit, a changed fine-tuning config), and the real
``k2p demo --quick --no-view`` end to end (slow), killed and resumed (slow), with SimSpark."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from k2p.finetune.config import FinetuneConfig, PPOConfig
from k2p.finetune.demo import DemoConfig, demo_config, run_demo
from k2p.finetune.demo.config import DEFAULT_KICK, FINETUNE, FULL, QUICK, SEARCHED_KICK
from k2p.finetune.demo.report import comparison_rows, markdown_table, report_from_dict, rows_as_json
from k2p.finetune.demo.stages import Stages, stage_key
from k2p.imitation.train import TrainConfig
from k2p.motion.errors import ConfigError
from k2p.motion.report import KickReport, TrialResult

ROOT = Path(__file__).resolve().parents[1]


def _report(name: str, distances, laterals, counted, fell, heights=None, seed: int = 0) -> KickReport:
    heights = heights or [0.1] * len(distances)
    trials = [
        TrialResult(d, lat, h, 3.0 if c else 0.2, c, f, (0.01 * i, -0.01 * i))
        for i, (d, lat, c, f, h) in enumerate(zip(distances, laterals, counted, fell, heights, strict=True))
    ]
    return KickReport.from_results(name, 0, seed, trials)


# ---- the table --------------------------------------------------------------------------------


def test_rows_hold_the_protocols_figures_and_the_share_of_the_keyframe_distance():
    kf = _report("keyframes", [2.0, 4.0], [0.1, -0.3], [True, True], [False, False], [0.2, 0.4])
    # counted: only the 6 m kick; the 0 m one is a miss and a fall
    ft = _report("fine-tuned", [6.0, 0.0], [0.2, 0.0], [True, False], [False, True])
    rows = comparison_rows({"keyframes": kf, "fine-tuned": ft})
    assert [r.source for r in rows] == ["keyframes", "fine-tuned"]
    k, f = rows[0].kick_world, rows[1].kick_world
    assert (k.accuracy, k.distance_mean_m, k.distance_std_m) == (1.0, 3.0, 1.0)
    assert k.height_max_mean_m == pytest.approx(0.3)
    assert (k.lateral_mean_m, k.lateral_abs_mean_m) == (pytest.approx(-0.1), pytest.approx(0.2))
    assert (f.accuracy, f.distance_mean_m, f.distance_std_m, f.fall_rate) == (0.5, 3.0, 3.0, 0.5)
    assert (f.counted_mean_m, f.counted_std_m) == (6.0, 0.0)
    assert rows[0].share_of_baseline == 1.0 and rows[1].share_of_baseline == 1.0
    assert rows[0].simspark is None


def test_share_is_none_without_a_keyframe_row_or_a_positive_keyframe_distance():
    back = _report("keyframes", [-0.5, -0.5], [0, 0], [True, True], [False, False])
    clone = _report("clone", [3.0, 3.0], [0, 0], [True, True], [False, False])
    assert comparison_rows({"keyframes": back, "clone": clone})[1].share_of_baseline is None
    assert comparison_rows({"clone": clone})[0].share_of_baseline is None


def test_markdown_table_cells_and_the_simspark_column_only_when_it_ran():
    kf = _report("keyframes", [2.0, 4.0], [0.1, -0.3], [True, True], [False, False], [0.2, 0.4], seed=7)
    clone = _report("clone", [3.3, 3.3, 3.3, 3.3], [0.05] * 4, [True, True, True, False], [False] * 4, seed=7)
    plain = markdown_table(comparison_rows({"keyframes": kf, "clone": clone}))
    lines = plain.splitlines()
    assert len(lines) == 4 and "SimSpark" not in plain
    assert lines[2] == "| keyframes | 100 % | 3.00 ± 1.00 | 0.30 | 3.00 ± 1.00 | -0.10 / 0.20 | 0 % | 7 | 100 % |"
    assert lines[3] == "| clone | 75 % | 3.30 ± 0.00 | 0.10 | 3.30 ± 0.00 | +0.05 / 0.05 | 0 % | 7 | 110 % |"
    ss = _report("keyframes", [1.0, 2.0, 3.0], [0.0] * 3, [True, True, False], [False, False, True])
    both = markdown_table(comparison_rows({"keyframes": kf, "clone": clone}, {"keyframes": ss}))
    lines = both.splitlines()
    assert lines[0].endswith("| SimSpark (3 kicks) |")
    assert lines[2].endswith("| 67 %, 2.00 ± 0.82 m, falls 33 % |")
    assert lines[3].endswith("| – |")  # the clone did not run in the server
    assert all(line.count("|") == lines[0].count("|") for line in lines)


def test_reports_and_rows_survive_json():
    kf = _report("keyframes", [2.0, 4.0, 3.5], [0.1, -0.3, 0.0], [True, True, False], [False, True, False])
    again = report_from_dict(json.loads(json.dumps(kf.to_dict(with_trials=True))))
    assert again == kf and again.results == kf.results
    rows = comparison_rows({"keyframes": kf}, {"keyframes": kf})
    assert json.loads(json.dumps(rows_as_json(rows)))[0]["simspark"]["accuracy"] == pytest.approx(2 / 3)


def test_a_broken_report_file_is_a_one_line_error():
    from k2p.motion.errors import FormatError

    with pytest.raises(FormatError, match="x.json: not a k2p evaluation report"):
        report_from_dict({"source": "a", "accuracy": 1.0}, "x.json")


# ---- stamps and configs ---------------------------------------------------------------------------


def test_a_stage_is_reused_only_with_its_key_and_its_unchanged_outputs(tmp_path):
    stages = Stages(tmp_path)
    out = tmp_path / "a.txt"
    out.write_text("one")
    key = stage_key({"b": 1, "a": [2, 3]})
    assert key == stage_key({"a": [2, 3], "b": 1}) != stage_key({"a": [2, 3], "b": 2})
    assert not stages.reusable("s", key)
    stages.finish("s", key, [out], wall_s=1.5)
    assert stages.reusable("s", key) and stages.wall_s("s") == 1.5
    assert not stages.reusable("s", stage_key({"b": 2}))
    out.write_text("two")  # same size, other content
    assert not stages.reusable("s", key)
    out.write_text("one")
    assert stages.reusable("s", key)
    out.unlink()
    assert not stages.reusable("s", key)
    (tmp_path / ".stages" / "s.json").write_text("{not json")
    assert not stages.reusable("s", key)


def test_full_and_quick_share_the_finetune_settings_and_differ_in_budgets():
    assert FULL.finetune is FINETUNE
    budgets = {k: getattr(FINETUNE, k) for k in ("samples", "envs_per_worker", "checkpoint_every")}
    assert QUICK.finetune.with_(**budgets) == FINETUNE  # the budgets: samples, worlds per worker, checkpoints
    for quick, full in zip(QUICK.polish, FULL.polish, strict=True):
        assert quick.with_(**{k: getattr(full, k) for k in budgets}) == full
    assert [p.sim for p in FULL.polish] == ["mujoco+simspark"]
    assert QUICK.finetune.samples < FULL.finetune.samples and QUICK.simspark_trials < FULL.simspark_trials
    assert QUICK.trials < FULL.trials == 100
    seeded = demo_config(True, seed=3)
    assert (seeded.seed, seeded.clone.seed, seeded.finetune.seed) == (3, 3, 3)
    # the demo clones the searched kick and compares every kick with the default it was searched from
    assert FULL.kick == SEARCHED_KICK and FULL.searched_from() == DEFAULT_KICK and DEFAULT_KICK.is_file()
    assert replace(FULL, kick=DEFAULT_KICK).searched_from() is None  # the kick itself is no second row
    assert replace(FULL, baseline=None).searched_from() is None
    with pytest.raises(ConfigError, match="trials must be an integer >= 1"):
        DemoConfig(trials=0)


# ---- the pipeline on tiny budgets ---------------------------------------------------------------


def _tiny(kick: Path) -> DemoConfig:
    return DemoConfig(
        kick=kick,
        clone=TrainConfig(epochs=100, target_mae_rad=0.0),
        finetune=FinetuneConfig(
            ppo=PPOConfig(update_epochs=1, minibatches=1),
            samples=210,
            workers=1,
            envs_per_worker=1,
            steps_per_env=210,
            init_std=0.001,
        ),
        kicks_per_update=0,
        trials=2,
        eval_workers=1,
    )


def _stage_log(result) -> dict[str, bool]:
    return {name: entry["reused"] for name, entry in result.summary["stages"].items()}


def test_tiny_demo_writes_everything_and_reruns_only_what_changed(tmp_path):
    out = tmp_path / "demo"
    tiny = _tiny(SEARCHED_KICK)
    first = run_demo(tiny, out, simspark="off")
    for name in ("report.md", "report.json", "learning_curve.png", "landing.png", "joints.png"):
        assert (out / name).stat().st_size > 500, name
    summary = json.loads((out / "report.json").read_text())
    assert [r["source"] for r in summary["rows"]] == ["keyframes", "searched", "clone", "fine-tuned"]
    assert summary["searched_from"].endswith("k2p_kick_right.kf.toml") and "searched by `k2p tune`" in first.markdown
    keyframes, searched = (r["kick_world"]["distance_mean_m"] for r in summary["rows"][:2])
    assert summary["rows"][1]["share_of_baseline"] == pytest.approx(searched / keyframes)
    assert all(r["kick_world"]["trials"] == 2 and r["simspark"] is None for r in summary["rows"])
    assert summary["finetune"]["samples"] == 210 and summary["finetune"]["last_update_distance_m"] is not None
    assert [r["stage"] for r in summary["runs"]] == ["finetune"]  # no server: no polish
    assert not any(_stage_log(first).values())
    assert "| fine-tuned |" in first.markdown and "`--simspark off`" in first.markdown

    again = run_demo(tiny, out, simspark="off")
    assert all(_stage_log(again).values())
    assert again.summary["rows"] == first.summary["rows"]

    (out / "clone.pt").write_bytes((out / "clone.pt").read_bytes() + b"\0")  # a damaged output
    mended = _stage_log(run_demo(tiny, out, simspark="off"))
    assert mended["dataset"] and mended["eval.keyframes.mujoco"] and mended["eval.searched.mujoco"]
    assert not mended["clone"]

    # another fine-tuning seed: the old run's checkpoint is not resumed (its config differs)
    other = replace(tiny, finetune=tiny.finetune.with_(seed=1))
    changed = _stage_log(run_demo(other, out, simspark="off"))
    assert changed["clone"] and not changed["finetune"] and changed["eval.keyframes.mujoco"]
    from k2p.finetune.checkpoint import load_checkpoint

    assert load_checkpoint(out / "finetune" / "checkpoint.pt").config.seed == 1


def test_bad_demo_inputs_are_one_line_errors(tmp_path):
    with pytest.raises(ConfigError, match="no such kick file"):
        run_demo(replace(FULL, kick=tmp_path / "none.kf.toml"), tmp_path / "d")
    with pytest.raises(ConfigError, match="base.kf.toml: no such kick file"):
        run_demo(replace(FULL, baseline=tmp_path / "base.kf.toml"), tmp_path / "d")
    with pytest.raises(ConfigError, match="simspark 'maybe'; valid: auto, on, off"):
        run_demo(FULL, tmp_path / "d", simspark="maybe")
    result = subprocess.run(
        [sys.executable, "-m", "k2p.cli", "demo", "--no-view", "--kick", str(tmp_path / "none.txt")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert result.returncode == 2 and result.stderr.strip().splitlines() == [
        f"k2p demo: error: {tmp_path / 'none.txt'}: no such kick file"
    ]


# ---- the real quick demo ------------------------------------------------------------------------

QUICK_ARGS = [sys.executable, "-m", "k2p.cli", "demo", "--quick", "--no-view", "--simspark", "off"]


@pytest.fixture(scope="module")
def quick_demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo") / "quick"
    result = subprocess.run([*QUICK_ARGS, "-o", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 0, result.stderr[-2000:]
    return out, result


@pytest.mark.slow
def test_quick_demo_end_to_end(quick_demo):
    out, result = quick_demo
    summary = json.loads((out / "report.json").read_text())
    rows = {r["source"]: r for r in summary["rows"]}
    assert list(rows) == ["keyframes", "searched", "clone", "fine-tuned"]
    assert "| keyframes | 100 % |" in result.stdout and result.stdout.count("\n| ") == 5
    kf = rows["keyframes"]["kick_world"]
    # docs/cloning.md: every kick of the keyframes counts, the clone kicks 88-89 % as far, neither falls
    assert (
        kf["trials"] == QUICK.trials
        and kf["accuracy"] == 1.0
        and kf["fall_rate"] == 0.0
        and kf["distance_mean_m"] > 4.0
    )
    # docs/demo.md: the searched keyframes at 127 % of the keyframes' distance, their clone at 97 %, and
    # after the quick demo's 3 updates of the actor the fine-tuned kick at 142 % (it falls in 20 %)
    bounds = {"searched": (1.15, 1.4, 0.0), "clone": (0.8, 1.1, 0.0), "fine-tuned": (1.0, 1.6, 0.4)}
    for name, (low, high, falls) in bounds.items():
        figures = rows[name]["kick_world"]
        assert figures["accuracy"] >= 0.95 and figures["fall_rate"] <= falls, name
        assert low <= rows[name]["share_of_baseline"] <= high, name
    assert summary["finetune"]["updates"] == 8 and summary["finetune"]["samples"] >= QUICK.finetune.samples
    assert np.isfinite(summary["finetune"]["last_update_distance_m"])
    again = subprocess.run([*QUICK_ARGS, "-o", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert again.returncode == 0
    assert again.stderr.count(": reused (") == 11  # dataset, clone, finetune, 4 evals, 4 rollouts


@pytest.mark.slow
def test_quick_demo_killed_in_finetuning_resumes_to_the_same_table(quick_demo, tmp_path):
    whole, _ = quick_demo
    out = tmp_path / "killed"
    proc = subprocess.Popen(
        [*QUICK_ARGS, "-o", str(out)], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    checkpoint = out / "finetune" / "checkpoint.pt"
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline and proc.poll() is None and not checkpoint.exists():
        time.sleep(0.05)
    killed_mid_run = proc.poll() is None
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert killed_mid_run
    resumed = subprocess.run([*QUICK_ARGS, "-o", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    assert "dataset: reused" in resumed.stderr and "clone: reused" in resumed.stderr
    assert "finetune: resuming at update" in resumed.stderr
    rows = json.loads((out / "report.json").read_text())["rows"]
    assert rows == json.loads((whole / "report.json").read_text())["rows"]


@pytest.mark.slow
@pytest.mark.simspark
def test_quick_demo_with_the_server_has_a_simspark_column(tmp_path):
    args = [sys.executable, "-m", "k2p.cli", "demo", "--quick", "--no-view", "--simspark", "on"]
    result = subprocess.run([*args, "-o", str(tmp_path / "d")], capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 0, result.stderr[-2000:]
    summary = json.loads((tmp_path / "d" / "report.json").read_text())
    rows = summary["rows"]
    assert "SimSpark (4 kicks)" in result.stdout
    # the fine-tuned kick is polished in both worlds at once
    assert [(r["stage"], r["sim"]) for r in summary["runs"]] == [("finetune", "mujoco"), ("polish1", "mujoco+simspark")]
    assert summary["sources"]["fine-tuned"].endswith("polish1/checkpoint.pt")
    assert [r["updates"] for r in summary["runs"]] == [8, 1]  # QUICK's budgets in updates of the clone's kick
    assert summary["finetune"]["samples"] == sum(r["samples"] for r in summary["runs"])
    for row in rows:
        ss = row["simspark"]
        # docs/simspark.md: the default kick and its clone count every kick in the server, about 5 m
        assert ss["trials"] == 4 and ss["accuracy"] == 1.0 and 3.5 < ss["distance_mean_m"] < 6.5, row["source"]
