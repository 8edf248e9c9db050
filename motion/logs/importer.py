"""`import_log`: a SimSpark monitor log -> every robot's root pose and joint angles, and the ball.

One pass over the log, one line in memory at a time (`reader.read_lines`): the scene graph is
rebuilt from each full RSG and updated in place by each RDS (`scene`); after every message the
robots' part transforms become joint angles at once (`recover`), so what is kept per robot and
frame is its ~30 numbers, not the scene. Robots are told apart by side and uniform number
(`bodies`); a robot that leaves and comes back is one track with a gap.

Bad input: a first message that is not a monitor message is an error; a later bad line
(truncated, garbage, an unknown node kind, an RDS that does not fit the scene) is skipped with a
warning that names its line, and the scene waits for the next full message where it must.

The log step (the time between lines) is read from the log: the most common advance of game
time between consecutive lines; while game time stands still (before kick-off), from the period
of the full messages (the server sends one after more than 3 s); else 0.2 s, the server's
default ``$monitorLoggerStep``, with a warning.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError, FormatError
from ..joints import CYCLE_S
from .bodies import RobotNode, SceneIndex, index_scene
from .reader import parse_line, read_lines
from .recover import joint_map, recover_frame
from .scene import NODE_KINDS, Node, SceneError, SceneShapeError, apply_delta, build_scene, unknown_kinds
from .tracks import BallTrack, LogContent, RobotTrack

DEFAULT_STEP_S = 0.2
FULL_PERIOD_S = 3.0
MAX_WARNINGS = 50
GEOMETRY_TOLERANCE_M = 0.01
DELTA_THRESHOLD = 0.005
"""The server's delta threshold (sparkmonitor.cpp): a transform is resent once an entry moved more."""


@dataclass(frozen=True)
class ImportOptions:
    """``step_s``: override the log step; ``side``/``unum``/``team``: keep only matching robots."""

    step_s: float | None = None
    delta_threshold: float = DELTA_THRESHOLD
    side: str | None = None
    unum: int | None = None
    team: str | None = None

    def __post_init__(self) -> None:
        if self.step_s is not None and not (math.isfinite(self.step_s) and self.step_s > 0):
            raise ConfigError(f"log step must be > 0 s, got {self.step_s!r}")
        if self.side not in (None, "left", "right"):
            raise ConfigError(f"side {self.side!r}; valid: left, right")


class _Accumulator:
    """One robot's frames. A delta resends a part only once it has moved more than the threshold
    (0.005 per matrix entry), so a part that was not resent lags its true pose by up to that
    much. Its next resent pose is the truth at that later frame, so the frames in between are
    held back and the part's pose in them interpolated (entry by entry) between the two poses
    that were sent, never further from the first than the threshold. Every full scene resends
    everything, so at most ~3 s of frames wait; a robot that leaves, or the log's end, flushes
    them as read."""

    def __init__(self, robot: RobotNode, threshold: float) -> None:
        self.threshold = threshold
        self.robot_type = robot.robot_type
        self.type_source = robot.type_source
        self.side, self.unum = robot.side, robot.unum
        self.rows: dict[str, list] = {k: [] for k in ("frame", "pos", "quat", "q", "feet", "exact")}
        self.residual = 0.0
        self.gap = 0.0
        self.pending: list[tuple[int, np.ndarray, np.ndarray, bool]] = []
        n = len(robot.parts)
        self.last_frame = np.full(n, -1)
        self.last_world = np.zeros((n, 4, 4))

    def add(self, frame: int, robot: RobotNode, full: bool) -> None:
        if self.pending and frame != self.pending[-1][0] + 1:
            self.flush()
        world = np.array([robot.root.local @ p.local for p in robot.parts])
        fresh = np.array([p.fresh for p in robot.parts])
        self.pending.append((frame, world, fresh, full))
        for p in np.flatnonzero(fresh):
            f0 = self.last_frame[p]
            waiting = [e for e in self.pending if f0 >= 0 and f0 < e[0] < frame and not e[2][p]]
            for e in waiting:
                e[1][p] = _between(self.last_world[p], world[p], (e[0] - f0) / (frame - f0), self.threshold)
            self.last_frame[p] = frame
            self.last_world[p] = world[p]
        while self.pending and np.all(self.last_frame >= self.pending[0][0]):
            self._record(*self.pending.pop(0))

    def flush(self) -> None:
        for e in self.pending:
            self._record(*e)
        self.pending = []

    def _record(self, frame: int, world: np.ndarray, fresh: np.ndarray, full: bool) -> None:
        rec = recover_frame(self.robot_type, world)
        jm = joint_map(self.robot_type)
        exact = fresh[jm.parent] & fresh[jm.child]
        r = self.rows
        r["frame"].append(frame)
        r["pos"].append(rec.root_pos_world)
        r["quat"].append(rec.root_quat_wxyz)
        r["q"].append(rec.q_rad)
        r["feet"].append(rec.feet_pos_world)
        r["exact"].append(exact)
        if exact.any():
            self.residual = max(self.residual, float(rec.residual_rad[exact].max()))
        if full:
            self.gap = max(self.gap, float(rec.anchor_gap_m.max()))

    def track(self, step_s: float, team: str) -> RobotTrack:
        self.flush()
        r = self.rows
        frame = np.array(r["frame"], dtype=float)
        jm = joint_map(self.robot_type)
        return RobotTrack(
            side=self.side,
            team=team,
            unum=self.unum,
            robot_type=self.robot_type,
            type_source=self.type_source,
            frame=frame,
            time_s=frame * step_s,
            root_pos_world=np.array(r["pos"]).reshape(-1, 3),
            root_quat_wxyz=np.array(r["quat"]).reshape(-1, 4),
            q_rad=np.array(r["q"]).reshape(len(frame), -1),
            feet_pos_world=np.array(r["feet"]).reshape(len(frame), -1, 3),
            feet_side=jm.foot_side,
            exact=np.array(r["exact"], dtype=bool).reshape(len(frame), -1),
            residual_max_rad=self.residual,
            anchor_gap_max_m=self.gap,
        )


def _between(a: np.ndarray, b: np.ndarray, t: float, threshold: float) -> np.ndarray:
    """The pose a fraction ``t`` of the way from 4x4 ``a`` to ``b``, but never further from ``a``
    than ``threshold`` in any entry: the part was not resent, so it had moved less than that
    (a part that waited and then moved fast is held, not dragged along)."""
    spread = float(np.max(np.abs(b - a)))
    if spread > threshold:
        t = min(t, threshold / spread)
    # Entry by entry: the result is within the threshold of ``a`` (or ``a`` and ``b`` are that
    # close), so it is a rotation to O(threshold²) = 3e-5, far below what the lag costs.
    return a + t * (b - a)


class _Notes:
    def __init__(self) -> None:
        self.items: list[str] = []
        self.dropped = 0

    def add(self, text: str) -> None:
        if text in self.items:
            return
        if len(self.items) < MAX_WARNINGS:
            self.items.append(text)
        else:
            self.dropped += 1

    def result(self) -> tuple[str, ...]:
        return tuple(self.items) + ((f"... and {self.dropped} more",) if self.dropped else ())


def _selected(robot: RobotNode, options: ImportOptions, teams: dict) -> bool:
    if options.side is not None and robot.side != options.side:
        return False
    if options.unum is not None and robot.unum != options.unum:
        return False
    if options.team is not None and options.team not in (robot.side, teams.get(robot.side)):
        return False
    return True


def import_log(path: str | Path, options: ImportOptions = ImportOptions()) -> LogContent:
    """Read the whole log (see the module docstring)."""
    path = Path(path)
    run = _Import(path, options)
    for number, text in read_lines(path):
        run.line(number, text)
    return run.finish()


class _Import:
    """The state of one pass over a log: the scene, the robots' frames, the ball, the notes."""

    def __init__(self, path: Path, options: ImportOptions) -> None:
        self.path, self.options = path, options
        self.notes = _Notes()
        self.teams: dict[str, str] = {}
        self.acc: dict[tuple[str, int], _Accumulator] = {}
        self.ball_frames: list[int] = []
        self.ball_pos: list[np.ndarray] = []
        self.game_time: dict[int, float] = {}
        self.full_frames: list[int] = []
        self.scene: Node | None = None
        self.index: SceneIndex | None = None
        self.frame = -1
        self.lines = self.skipped = self.orphans = 0
        self.first_orphan: int | None = None

    def line(self, number: int, text: str) -> None:
        self.lines += 1
        try:
            msg = parse_line(text, self.path, number)
        except FormatError as exc:
            if self.frame < 0:
                raise
            self.notes.add(f"line {number}: skipped: {exc.message}")
            self.frame += 1  # the logger wrote a line for this step; keep the clock right
            self.skipped += 1
            return
        self.frame += 1
        self._state(msg, number)
        if msg.kind is None:
            return
        self._scene(msg, number)
        if self.scene is None or self.index is None:
            if msg.kind == "RDS":
                self.skipped += 1
                self.orphans += 1
                self.first_orphan = self.first_orphan or number
            return
        self._record(msg.kind == "RSG", number)

    def _state(self, msg, number: int) -> None:
        for side in ("left", "right"):
            name = msg.state.get(f"team_{side}")
            if name and isinstance(name[0], str):
                self.teams[side] = name[0]
        if msg.state.get("time"):
            try:
                self.game_time[self.frame] = float(msg.state["time"][0])
            except (TypeError, ValueError):
                self.notes.add(f"line {number}: game time {_atom(msg.state['time'][0])} is not a number")

    def _scene(self, msg, number: int) -> None:
        """Rebuild the scene from an RSG or apply an RDS; a misfit leaves no scene until the next RSG."""
        try:
            if msg.kind == "RSG":
                self.full_frames.append(self.frame)
                self.scene, self.index = None, None
                if msg.nodes:
                    self.scene = build_scene(msg.nodes)
                    self.index = index_scene(self.scene)
                    for kind in unknown_kinds(self.scene):
                        self.notes.add(
                            f"line {number}: unknown node kind {kind!r} (known: {', '.join(NODE_KINDS)}): "
                            "kept as a plain node, not drawn or used"
                        )
                    for p in self.index.problems:
                        self.notes.add(f"line {number}: {p}")
            elif self.scene is not None:
                apply_delta(self.scene, msg.nodes)
        except SceneShapeError as exc:
            self.notes.add(
                f"line {number}: the delta does not fit the scene ({exc}): frames skipped until the next full scene"
            )
            self.scene, self.index = None, None
        except SceneError as exc:
            self.notes.add(f"line {number}: {exc}: frames skipped until the next full scene")
            self.scene, self.index = None, None

    def _record(self, full: bool, number: int) -> None:
        assert self.index is not None
        for robot in self.index.robots:
            if not _selected(robot, self.options, self.teams):
                continue
            a = self.acc.get(robot.key)
            if a is None or a.robot_type != robot.robot_type:
                if a is not None:
                    self.notes.add(
                        f"line {number}: {robot.side} #{robot.unum} came back as type {robot.robot_type}; "
                        "the earlier frames are dropped"
                    )
                a = self.acc[robot.key] = _Accumulator(robot, self.options.delta_threshold)
            a.add(self.frame, robot, full)
        if self.index.ball_path:
            m = np.eye(4)
            for node in self.index.ball_path:
                m = m @ node.local
            self.ball_frames.append(self.frame)
            self.ball_pos.append(m[:3, 3].copy())

    def finish(self) -> LogContent:
        notes = self.notes
        if self.lines == 0:
            raise FormatError(self.path, None, "empty file", "a SimSpark monitor log")
        if self.first_orphan is not None:
            notes.add(
                f"{self.orphans} line(s) skipped: a scene delta with no full scene to apply it to "
                f"(first: line {self.first_orphan})"
            )
        step, source = _log_step(self.game_time, self.full_frames, self.options.step_s)
        if source == "default":
            notes.add(
                f"the log does not say its step (game time stands still, too few full scenes): "
                f"assumed {DEFAULT_STEP_S} s, the server's default; set it with --step"
            )
        if step > CYCLE_S + 1e-9:
            notes.add(
                f"log step {step:g} s is coarser than the 20 ms cycle: motions cut from it are resampled to "
                f"50 Hz (linear between the log's samples; what happened in between is not in the log)"
            )
        for a in self.acc.values():
            if a.gap > GEOMETRY_TOLERANCE_M:
                notes.add(
                    f"{a.side} #{a.unum}: its joints sit up to {1000 * a.gap:.0f} mm from where the "
                    f"type-{a.robot_type} Nao has them (another robot model, e.g. the SPL Nao): angles are "
                    "read about the model's axes, positions of our model will differ"
                )
        ordered = sorted(self.acc.items(), key=lambda kv: _order(kv[0]))
        robots = tuple(a.track(step, self.teams.get(a.side, "")) for _, a in ordered)
        bf = np.array(self.ball_frames, dtype=float)
        ball = BallTrack(bf, bf * step, np.array(self.ball_pos).reshape(-1, 3))
        return LogContent(
            str(self.path),
            step,
            source,
            self.lines,
            self.frame + 1,
            len(self.full_frames),
            self.skipped,
            robots,
            ball,
            dict(self.teams),
            notes.result(),
        )


def _atom(value) -> str:
    return repr(value[:20]) if isinstance(value, str) else "(a list)"


def _order(key: tuple[str, int]) -> tuple[int, int]:
    return ({"left": 0, "right": 1}.get(key[0], 2), key[1])


def _log_step(game_time: dict[int, float], full_frames: list[int], option: float | None) -> tuple[float, str]:
    if option is not None:
        return float(option), "option"
    diffs = Counter(
        round(game_time[f + 1] - t, 4) for f, t in game_time.items() if f + 1 in game_time and game_time[f + 1] > t
    )
    if diffs:
        step = max(diffs.items(), key=lambda kv: (kv[1], -kv[0]))[0]
        return float(step), "game time"
    gaps = Counter(b - a for a, b in zip(full_frames, full_frames[1:], strict=False) if b - a >= 3)
    if gaps:
        gap = max(gaps.items(), key=lambda kv: (kv[1], kv[0]))[0]
        if gaps[gap] >= 2:
            step = CYCLE_S * max(1, round(FULL_PERIOD_S / (gap - 0.5) / CYCLE_S))
            return float(step), "full-scene period"
    return DEFAULT_STEP_S, "default"
