"""``run_demo``: the searched default kick -> dataset -> clone -> fine-tuned kick, evaluated beside
the default kick it was searched from under the same protocol and trial seeds, compared in a
table and pictures.

Stages and their outputs in the demo folder (each reused when its stamp matches, stages.py):

    dataset      kick.npz                       the kick executed by its runtime, 20 ms samples
    clone        clone.pt                       the 75-50-23 clone (imitation.train)
    finetune     finetune/checkpoint.pt         PPO from the clone (finetune.runner); a killed run resumes
    polish<i>    polish<i>/checkpoint.pt        with a server: PPO from the run before (DemoConfig.polish)
    eval.*       eval/<source>.<sim>.json       the protocol's report with every trial
    rollout.*    rollouts/<source>.npz          trial 0 in the kick world (``k2p view`` shows it)
    (always)     report.md, report.json, learning_curve.png, landing.png, joints.png
"""

from __future__ import annotations

import json
import shutil
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from k2p.finetune.config import FinetuneConfig
from k2p.motion.dataset import file_sha256
from k2p.motion.errors import ConfigError
from k2p.motion.evaluate import Protocol
from k2p.motion.fileio import write_atomic
from k2p.motion.report import KickReport
from k2p.motion.world import WorldConfig

from . import plots
from .config import DemoConfig
from .report import comparison_rows, markdown_table, report_from_dict, rows_as_json
from .stages import Stages, stage_key

SIMS: tuple[str, ...] = ("mujoco", "simspark")
SIM_LABELS: dict[str, str] = {"mujoco": "kick world", "simspark": "SimSpark"}
TRAINING_WORLDS: dict[str, str] = {
    "mujoco": "the kick world",
    "simspark": "SimSpark",
    "mujoco+simspark": "the kick world and SimSpark",
}
"""Where a fine-tuning run's envs kicked (``FinetuneConfig.sim``), in the report's words."""
SIMSPARK_CHOICES: tuple[str, ...] = ("auto", "on", "off")
"""``auto``: a SimSpark column when a server is found; ``on``: required; ``off``: never."""

Bar = Callable[[str, int, str], Any]
"""``bar(description, total, unit)`` -> a context manager with ``update(n)`` (tqdm fits)."""


class _NullBar:
    def __enter__(self) -> _NullBar:
        return self

    def __exit__(self, *exc: object) -> None:
        pass

    def update(self, n: int = 1) -> None:
        pass


@dataclass(frozen=True)
class DemoResult:
    folder: Path
    sources: dict[str, Path]
    """Label -> the file of each kick source (keyframes, searched when the kick was searched from
    them, clone, fine-tuned)."""
    reports: dict[str, dict[str, KickReport]]
    """Simulator -> label -> report."""
    markdown: str
    summary: dict
    """What report.json holds."""


class Demo:
    """One demo folder under one config; ``run()`` runs or reuses every stage."""

    def __init__(
        self,
        config: DemoConfig,
        folder: str | Path,
        *,
        simspark: str = "auto",
        bar: Bar | None = None,
        say: Callable[[str], None] = lambda text: None,
    ) -> None:
        if simspark not in SIMSPARK_CHOICES:
            raise ConfigError(f"simspark {simspark!r}; valid: {', '.join(SIMSPARK_CHOICES)}")
        for kick in (config.kick, config.baseline):
            if kick is not None and not kick.is_file():
                raise ConfigError(f"{kick}: no such kick file")
        self.config = config
        self.folder = Path(folder)
        self.stages = Stages(self.folder)
        self.simspark = simspark
        self.bar = bar or (lambda desc, total, unit: _NullBar())
        self.say = say
        self.simspark_note = ""
        """Why the table has no SimSpark column (empty when it has one)."""
        self.log: dict[str, dict] = {}
        """Stage -> {"reused": bool, "wall_s": float}, in the order they ran."""

    # -- the stages ---------------------------------------------------------------------------

    @contextmanager
    def _stage(self, name: str, key: str, outputs: list[Path]) -> Iterator[bool]:
        """Yields True when the stage must run; stamps it after a clean exit."""
        if self.stages.reusable(name, key):
            self.log[name] = {"reused": True, "wall_s": self.stages.wall_s(name)}
            self.say(f"{name}: reused ({', '.join(str(p.relative_to(self.folder)) for p in outputs)} unchanged)")
            yield False
            return
        self.stages.forget(name)
        t0 = time.perf_counter()
        yield True
        wall = time.perf_counter() - t0
        self.stages.finish(name, key, outputs, wall)
        self.log[name] = {"reused": False, "wall_s": wall}

    def dataset(self) -> Path:
        out = self.folder / "kick.npz"
        key = stage_key(
            {
                "kick": file_sha256(self.config.kick),
                "name": self.config.kick.name,
                "hold_s": self.config.dataset_hold_s,
            }
        )
        with self._stage("dataset", key, [out]) as run:
            if run:
                from k2p.motion.dataset import build_dataset, save_dataset
                from k2p.motion.formats import load_motion
                from k2p.motion.interpolate import interpolate

                motion = load_motion(self.config.kick)
                trajectory = interpolate(motion, method="executed")
                save_dataset(
                    build_dataset(trajectory, hold_s=self.config.dataset_hold_s, source_path=self.config.kick), out
                )
        return out

    def clone(self, dataset: Path) -> Path:
        out = self.folder / "clone.pt"
        key = stage_key({"dataset": file_sha256(dataset), "train": asdict(self.config.clone)})
        with self._stage("clone", key, [out]) as run:
            if run:
                from k2p.imitation.train import clone_dataset
                from k2p.motion.dataset import load_dataset

                config = self.config.clone
                with self.bar("clone", config.epochs, "epoch") as bar:
                    done = [0]

                    def progress(epoch: int, loss: float, mae: float) -> None:
                        bar.update(epoch - done[0])
                        done[0] = epoch

                    figures = clone_dataset(
                        load_dataset(dataset), out, config=config, dataset_path=str(dataset), progress=progress
                    )
                self.say(
                    f"clone: {figures['epochs']} epochs, mean |joint error| {figures['mae_rad']:.5f} rad "
                    f"(max {figures['max_error_rad']:.4f})"
                )
        return out

    def finetune(
        self, clone_path: Path, name: str = "finetune", config: FinetuneConfig | None = None, init: Path | None = None
    ) -> Path:
        """PPO from the clone in ``DIR/<name>`` (``config``: the demo's ``finetune``), from the
        weights of the run ``init`` when given (a polish)."""
        from k2p.finetune.reference import clone_reference, default_steps_per_env
        from k2p.finetune.runner import CHECKPOINT, Runner
        from k2p.imitation.checkpoint import load_checkpoint

        run_dir = self.folder / name
        out = run_dir / CHECKPOINT
        clone = load_checkpoint(clone_path)
        config = (config or self.config.finetune).with_(world=WorldConfig(robot_type=clone.config.robot_type))
        if self.config.kicks_per_update:
            steps = default_steps_per_env(clone_reference(clone.net), self.config.kicks_per_update)
            config = config.with_(steps_per_env=steps)
        inputs = {"clone": file_sha256(clone_path), "finetune": json.loads(config.to_json())}
        if init is not None:  # the weights it starts from, not where they lie
            inputs["init"] = file_sha256(init)
            config = config.with_(init_from=str(init.resolve()))
        key = stage_key(inputs)
        with self._stage(name, key, [out]) as run:
            if run:
                if self.stages.started_with(name) != key and run_dir.exists():
                    shutil.rmtree(run_dir)  # another clone or config: its checkpoint cannot be resumed
                self.stages.start(name, key)
                runner = Runner(config, clone.net, run_dir, resume=True)
                if runner.reference.kick_cycles > config.steps_per_env:
                    raise ConfigError(
                        f"the clone's kick lasts {runner.reference.kick_cycles} cycles, more than the "
                        f"{config.steps_per_env} cycles per env and update: no episode would end"
                    )
                if runner.ckpt.update:
                    self.say(f"{name}: resuming at update {runner.ckpt.update} of {config.updates}")
                total = config.updates * config.samples_per_update
                where = f" ({TRAINING_WORLDS[config.sim]})" if init is not None else ""
                with self.bar(f"{name}{where}", total, "sample") as bar:
                    bar.update(runner.ckpt.samples)
                    runner.train(lambda figures: bar.update(figures["samples"]))
        return out

    def polish(self, clone_path: Path, finetuned: Path) -> list[Path]:
        """The polish runs (``DemoConfig.polish``), each from the one before: their checkpoints."""
        runs = []
        for i, config in enumerate(self.config.polish, 1):
            finetuned = self.finetune(clone_path, f"polish{i}", config, init=finetuned)
            runs.append(finetuned)
        return runs

    def evaluate(self, label: str, path: Path, sim: str) -> KickReport:
        from k2p.motion.evaluate import evaluate, prepare
        from k2p.motion.sources import load_source

        c = self.config
        trials = c.trials if sim == "mujoco" else c.simspark_trials
        protocol = Protocol()
        out = self.folder / "eval" / f"{label}.{sim}.json"
        source = load_source(path)
        world = WorldConfig(robot_type=source.robot_type)
        key = stage_key(
            {
                "source": file_sha256(path),
                "sim": sim,
                "trials": trials,
                "seed": c.seed,
                "world": asdict(world),
                "protocol": asdict(protocol),
            }
        )
        with self._stage(f"eval.{label}.{sim}", key, [out]) as run:
            if run:
                if sim == "mujoco":
                    from k2p.motion.world import KickWorld

                    make_world, workers = KickWorld, c.eval_workers
                else:
                    from k2p.motion.simspark import SimSparkWorld

                    make_world, workers = SimSparkWorld, c.simspark_workers
                setup = prepare(source.make_policy, protocol)
                with self.bar(f"eval {label} ({SIM_LABELS[sim]})", trials, "kick") as bar:
                    report = evaluate(
                        source.make_policy,
                        world,
                        trials=trials,
                        seed=c.seed,
                        progress=bar.update,
                        workers=min(workers, trials),
                        source=label,
                        protocol=protocol,
                        make_world=make_world,
                        setup=setup,
                    )
                write_atomic(out, json.dumps(report.to_dict(with_trials=True), indent=2) + "\n")
                self.say(f"{SIM_LABELS[sim]}: {report.summary_line()}")
        return report_from_dict(json.loads(out.read_text(encoding="utf-8")), str(out))

    def rollout(self, label: str, path: Path):
        from k2p.motion.rollout import Rollout
        from k2p.motion.sources import load_source
        from k2p.motion.viewer.sources import simulate_source

        out = self.folder / "rollouts" / f"{label}.npz"
        key = stage_key({"source": file_sha256(path), "seed": self.config.seed})
        with self._stage(f"rollout.{label}", key, [out]) as run:
            if run:
                source = load_source(path)
                world = WorldConfig(robot_type=source.robot_type)
                simulate_source(label, source.make_policy, world, seed=self.config.seed).rollout.save(out)
        return Rollout.load(out)

    # -- the whole -----------------------------------------------------------------------------

    def use_simspark(self) -> bool:
        if self.simspark == "off":
            self.simspark_note = "SimSpark was left out (`--simspark off`)."
            return False
        from k2p.motion.errors import ServerError
        from k2p.motion.simspark import find_server

        try:
            install = find_server()
        except ServerError:
            if self.simspark == "on":
                raise
            self.simspark_note = (
                "No SimSpark server was found (K2P_SIMSPARK_PREFIX, PATH), so the table has no SimSpark column."
            )
            self.say(self.simspark_note)
            return False
        self.say(f"SimSpark: {install.executable}")
        return True

    def run(self) -> DemoResult:
        t0 = time.perf_counter()
        self.folder.mkdir(parents=True, exist_ok=True)
        with_ss = self.use_simspark()
        dataset = self.dataset()
        clone = self.clone(dataset)
        runs = [self.finetune(clone)]
        if with_ss:  # the server polish needs the server
            runs += self.polish(clone, runs[0])
        finetuned = runs[-1]
        baseline = self.config.searched_from()
        start = (
            {"keyframes": self.config.kick}
            if baseline is None
            else {"keyframes": baseline, "searched": self.config.kick}
        )
        sources = {**start, "clone": clone, "fine-tuned": finetuned}
        reports: dict[str, dict[str, KickReport]] = {"mujoco": {}}
        for label, path in sources.items():
            reports["mujoco"][label] = self.evaluate(label, path, "mujoco")
        rollouts = {label: self.rollout(label, path) for label, path in sources.items()}
        if with_ss:
            self.simspark_note = (
                "The SimSpark kicks had not run when this report was written; the same command with the same "
                "`-o` runs them."
            )
        result = self.write_report(sources, runs, reports, rollouts, time.perf_counter() - t0)
        if with_ss:  # the slow one last: the kick world's table is on disk before it starts
            reports["simspark"] = {label: self.evaluate(label, path, "simspark") for label, path in sources.items()}
            result = self.write_report(sources, runs, reports, rollouts, time.perf_counter() - t0)
        return result

    def write_report(self, sources: dict[str, Path], runs: list[Path], reports, rollouts, wall_s: float) -> DemoResult:
        from k2p.finetune.checkpoint import load_checkpoint
        from k2p.finetune.plot import learning_curve

        rows = comparison_rows(reports["mujoco"], reports.get("simspark"))
        table = markdown_table(rows)
        checkpoints = [load_checkpoint(run) for run in runs]
        history = [h for ckpt in checkpoints for h in ckpt.history]  # the polish after the run it polished
        learning_curve(history, self.folder / "learning_curve.png", title="k2p demo: fine-tuning the clone")
        plots.landing_points(
            {SIM_LABELS[sim]: by_source for sim, by_source in reports.items()}, self.folder / "landing.png"
        )
        foot = reports["mujoco"]["keyframes"].foot
        plots.joint_trajectories(rollouts, foot, self.folder / "joints.png")
        summary = {
            "kind": "k2p-demo",
            "date_utc": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M"),
            "kick": _shown(self.config.kick),
            "kick_sha256": file_sha256(self.config.kick),
            "searched_from": None if (base := self.config.searched_from()) is None else _shown(base),
            "sources": {label: _shown(path) for label, path in sources.items()},
            "simulators": [SIM_LABELS[s] for s in reports],
            "rows": rows_as_json(rows),
            "finetune": _finetune_figures(history),
            "runs": [
                {"stage": run.parent.name, "sim": ckpt.config.sim, **_finetune_figures(ckpt.history)}
                for run, ckpt in zip(runs, checkpoints, strict=True)
            ],
            "stages": self.log,
            "wall_s": wall_s,
            "stages_wall_s": sum(s["wall_s"] or 0.0 for s in self.log.values()),
            "config": self.config.to_dict(),
        }
        markdown = _markdown(self.config, table, summary, self.simspark_note)
        write_atomic(self.folder / "report.json", json.dumps(summary, indent=2) + "\n")
        write_atomic(self.folder / "report.md", markdown)
        return DemoResult(self.folder, sources, reports, markdown, summary)


def _shown(path: Path) -> str:
    """A path as the user would type it: relative to the working folder when inside it."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _finetune_figures(history: list[dict]) -> dict:
    samples = sum(h["samples"] for h in history)
    with_kicks = [h for h in history if "kick/distance_m" in h]
    return {
        "updates": len(history),
        "samples": samples,
        "training_wall_s": sum(h["samples"] / h["perf/samples_per_s"] for h in history),
        "first_update_distance_m": with_kicks[0]["kick/distance_m"] if with_kicks else None,
        "last_update_distance_m": with_kicks[-1]["kick/distance_m"] if with_kicks else None,
    }


def _markdown(config: DemoConfig, table: str, summary: dict, simspark_note: str) -> str:
    ft, c = summary["finetune"], config
    searched = summary["searched_from"]
    runs = [f"{r['samples']:,} samples in {TRAINING_WORLDS[r['sim']]}" for r in summary["runs"]]
    polished = runs[0] + "".join(f", then {run} from those weights" for run in runs[1:])
    start = (
        f"keyframes (`{searched}`) searched by `k2p tune` → searched keyframes (`{summary['kick']}`)"
        if searched
        else "keyframes"
    )
    ss = (
        f" In SimSpark (rcssserver3d 0.7.3), the first {c.simspark_trials} of the same ball spots."
        if "SimSpark" in summary["simulators"]
        else f" {simspark_note}"
    )
    return (
        f"# k2p demo: {'keyframes, searched keyframes' if searched else 'keyframes'}, clone and fine-tuned kick\n\n"
        f"Kick `{summary['kick']}` (sha256 {summary['kick_sha256'][:16]}…), seed {c.seed}, "
        f"{summary['date_utc']} UTC; the stages took {summary['stages_wall_s'] / 60:.1f} min "
        f"(this run {summary['wall_s'] / 60:.1f} min).\n\n"
        f"{start} → dataset (`kick.npz`) → clone (`clone.pt`, the 75-50-23 network) → fine-tuned "
        f"(`{summary['sources']['fine-tuned']}`: PPO from the clone, {polished}; "
        f"{ft['samples']:,} samples in {ft['updates']} updates). "
        f"Each source kicked {c.trials} times in the MuJoCo kick world from the same ball spots "
        f"(± {c.finetune.world.ball_offset_range_m} m, seed {c.seed}).{ss}\n\n"
        f"{table}\n"
        "accuracy: kicks whose ball left faster than 0.5 m/s; distance: ball travel along the kick, mean ± std "
        "over all kicks; max height: the ball's highest point above the ground, mean over kicks; counted kicks: "
        "distance of the counted kicks; lateral: sideways rest offset, + left, its mean and the mean of its "
        "size; falls: robot not upright 1 s after the kick; distance vs keyframes: mean distance over the "
        "keyframe kick's. The protocol: docs/protocol.md.\n\n"
        "Pictures: `learning_curve.png` (fine-tuning), `landing.png` (ball rest points), `joints.png` "
        "(the kicking leg in trial 0). `k2p view` shows the kicks: "
        f"`k2p view {' '.join(summary['sources'].values())}`.\n"
    )


def run_demo(
    config: DemoConfig,
    folder: str | Path,
    *,
    simspark: str = "auto",
    bar: Bar | None = None,
    say: Callable[[str], None] = lambda text: None,
) -> DemoResult:
    """Run (or reuse) every stage of the demo in ``folder``; see the module docstring."""
    return Demo(config, folder, simspark=simspark, bar=bar, say=say).run()
