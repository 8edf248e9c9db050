"""Monitor logs as the server writes them, from our rollouts (the ground truth of the importer).

`write_log(rollout, path)` turns a Rollout into a SimSpark monitor log: one message per line,
a full ``(RSG 0 1)`` scene first and again once more than ``full_every_s`` of game time has
passed (MonitorLogger's 3 s), ``(RDS 0 1)`` deltas otherwise. As the server does
(sparkmonitor.cpp, reference/simspark-logs.md §2): transforms are ``(SLT m0..m15)`` column-major
in the parent's frame, printed with 6 significant digits; a transform goes into a delta only if
one of its 16 entries moved more than ``threshold`` (0.005) from the value last sent; nodes come
in the rsg order (lights, field, ball, then the agent root with its 23 or 25 part transforms,
each with its visual: ``naobody<T>.obj``, ``[lr]upperarm<T>.obj``, spheres for the small joint
bodies ...), and the robot carries ``matLeft``/``matRight`` and ``matNum<N>``.

Body poses come from MuJoCo's kinematics of the rollout's qpos on the robot's own model
(`k2p.motion.robot.mujoco_model`), turned into the server's part frames (X right, Y forward).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from ..errors import ConfigError
from ..fileio import atomic_path
from ..joints import nao_type
from ..robot import mujoco_model
from ..rollout import Rollout
from ..simspark.wire import parse_sexp
from .bodies import SIDES, ss_part_order
from .recover import SS_TO_OURS

PLAY_MODES_073: tuple[str, ...] = (
    "BeforeKickOff",
    "KickOff_Left",
    "KickOff_Right",
    "PlayOn",
    "KickIn_Left",
    "KickIn_Right",
    "corner_kick_left",
    "corner_kick_right",
    "goal_kick_left",
    "goal_kick_right",
    "offside_left",
    "offside_right",
    "GameOver",
    "Goal_Left",
    "Goal_Right",
    "free_kick_left",
    "free_kick_right",
    "direct_free_kick_left",
    "direct_free_kick_right",
    "pass_left",
    "pass_right",
)
_FIELD_073 = (
    "(FieldLength 30)(FieldWidth 20)(FieldHeight 40)(GoalWidth 2.1)(GoalDepth 0.6)(GoalHeight 0.8)"
    "(BorderSize 0)(FreeKickDistance 2)(WaitBeforeKickOff 30)(AgentRadius 0.4)(BallRadius 0.042)"
    "(BallMass 0.026)(RuleGoalPauseTime 3)(RuleKickInPauseTime 1)(RuleHalfTime 300)"
)
_FIXED_ROT = "-1 0 0 0 0 0 1 0 0 1 0 0 0 0 0 1"  # setLocalRotation -90 0 180, the body and head mesh frame


@dataclass(frozen=True)
class LogWriteConfig:
    """How a rollout becomes a log. ``step_s``: the logger step, a whole number of rollout cycles."""

    step_s: float = 0.02
    threshold: float = 0.005
    full_every_s: float = 3.0
    team: str = "k2p"
    side: str = "left"
    unum: int = 9

    def __post_init__(self) -> None:
        if not (math.isfinite(self.step_s) and self.step_s > 0):
            raise ConfigError(f"log step_s must be > 0 s, got {self.step_s!r}")
        if not (math.isfinite(self.threshold) and self.threshold >= 0):
            raise ConfigError(f"log threshold must be >= 0, got {self.threshold!r}")
        if not (math.isfinite(self.full_every_s) and self.full_every_s > 0):
            raise ConfigError(f"log full_every_s must be > 0 s, got {self.full_every_s!r}")
        if self.side not in SIDES:
            raise ConfigError(f"log side {self.side!r}; valid: {', '.join(SIDES)}")
        if not (1 <= self.unum <= 11):
            raise ConfigError(f"log unum must be 1-11, got {self.unum!r}")
        if not self.team or any(c.isspace() or c in "()" for c in self.team):
            raise ConfigError(f"log team {self.team!r} must be one word without brackets")


def _g(x: float) -> str:
    return f"{x:g}"


def slt_text(m: np.ndarray) -> str:
    """``(SLT ...)`` of a 4x4 matrix: column-major, 6 significant digits, as the server prints."""
    return "(SLT " + " ".join(_g(v) for v in np.asarray(m, dtype=float).T.reshape(16)) + ")"


class _Tree:
    """The static part of the scene: per node its RSG text pieces; moving transforms by index."""

    def __init__(self, robot_type: int, side: str, unum: int) -> None:
        t = robot_type
        side_mat = "matLeft" if side == "left" else "matRight"
        body_mats = f"matNum{unum} {side_mat}" + (f" matType{t}" if t < 4 else "") + " naowhite"

        def mesh(name: str, scale: str, mats: str) -> str:
            return f"(nd StaticMesh (setVisible 1) (load models/{name}) (sSc {scale})(resetMaterials {mats}))"

        def smn(load: str, scale: str, mat: str) -> str:
            return f"(nd SMN (setVisible 1) (load {load}) (sSc {scale}) (sMat {mat}))"

        sphere = lambda mat: smn("StdUnitSphere", "0.01 0.01 0.01", mat)
        visuals: dict[str, list[str]] = {
            "torso": [
                f"(nd TRF (SLT {_FIXED_ROT}){mesh(f'naobody{t}.obj', '0.1 0.1 0.1', body_mats)})",
                "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1)(nd SMN (setVisible 0) (setTransparent) "
                "(load StdUnitCylinder 1 1) (sSc 0.2 0.2 0.02) (sMat matSelect)))",
            ],
            "neck": [smn("StdCapsule 0.015 0.08", "1 1 1", "matDarkGrey")],
            "head": [
                f"(nd TRF (SLT {_FIXED_ROT})"
                f"{mesh('naohead.obj', '0.1 0.1 0.1', f'{side_mat} naoblack naogrey naowhite')})"
            ],
        }
        for s in "lr":
            visuals[f"{s}shoulder"] = [sphere("matYellow")]
            visuals[f"{s}upperarm"] = [mesh(f"{s}upperarm{t}.obj", "0.07 0.07 0.07", f"{side_mat} matType{t} naowhite")]
            visuals[f"{s}elbow"] = [sphere("matYellow")]
            visuals[f"{s}lowerarm"] = [mesh(f"{s}lowerarm.obj", "0.05 0.05 0.05", f"{side_mat} naowhite")]
            visuals[f"{s}hip1"] = [sphere("matYellow")]
            visuals[f"{s}hip2"] = [sphere("matYellow")]
            thigh_mats = (f"matNum{unum} " if s == "r" else "") + f"{side_mat} naowhite"
            visuals[f"{s}thigh"] = [mesh(f"{s}thigh.obj", "0.07 0.07 0.07", thigh_mats)]
            visuals[f"{s}shank"] = [mesh(f"{s}shank{t}.obj", "0.08 0.08 0.08", f"{side_mat} naoblack naowhite")]
            visuals[f"{s}ankle"] = [sphere("matRed")]
            foot_scale = "0.08 0.0622 0.08" if t == 4 else "0.08 0.08 0.08"
            visuals[f"{s}foot"] = [mesh(f"{s}foot.obj", foot_scale, f"{side_mat} naowhite")]
            visuals[f"{s}toe"] = [mesh(f"{s}foot.obj", "0.08 0.0228 0.04", f"{side_mat} naowhite")]
        self.parts = ss_part_order(t)
        self.visuals = [visuals[b] for b in self.parts]

        self.visual_deltas = ["".join(delta_text(v) for v in vis) for vis in self.visuals]


def delta_text(rsg: str) -> str:
    """The RDS form of a static RSG node text: transforms as ``(nd...)``, meshes ``(nd StaticMesh)``."""

    def walk(expr: list) -> str:
        kind = expr[1] if len(expr) > 1 and isinstance(expr[1], str) else "TRF"
        head = "(nd StaticMesh" if kind == "StaticMesh" else "(nd SMN" if kind == "SMN" else "(nd"
        return head + "".join(walk(c) for c in expr[1:] if isinstance(c, list) and c and c[0] == "nd") + ")"

    return "".join(walk(e) for e in parse_sexp(rsg) if isinstance(e, list))


_STATIC_TOP_RSG = (
    "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 -20 20 30 1)(nd Light (setDiffuse 1 1 1 1) (setAmbient 0 0 0 1) "
    "(setSpecular 0.1 0.1 0.1 1)))"
    "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 20 -20 30 1)(nd Light (setDiffuse 1 1 1 1) (setAmbient 0 0 0 1) "
    "(setSpecular 0.1 0.1 0.1 1)))"
    "(nd TRF (SLT -1 0 0 0 0 0 1 0 0 1 0 0 0 0 0 1)(nd StaticMesh (setVisible 1) (load models/naosoccerfield.obj) "
    "(sSc 2.5 1 2.5)(resetMaterials None_rcs-naofield.png None_rcs-naofield-lines.png)))"
)
_STATIC_TOP_RDS = delta_text(_STATIC_TOP_RSG)
_AGENT_ROOT = "(nd TRF (SLT 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1)"  # AgentAspect<id>: identity in every sample
_BALL_MESH_RSG = (
    "(nd StaticMesh (setVisible 1) (load models/soccerball.obj) (sSc 0.042 0.042 0.042)"
    "(resetMaterials soccerball_rcs-soccerball.png))"
)


def part_transforms_ss(robot_type: int, qpos_robot: np.ndarray) -> np.ndarray:
    """(T, P, 4, 4) world transforms of the server's part frames for robot qpos rows (T, 7 + J)."""
    model = mujoco_model(robot_type)
    data = mujoco.MjData(model)
    ids = [model.body(b).id for b in ss_part_order(robot_type)]
    out = np.zeros((len(qpos_robot), len(ids), 4, 4))
    out[:, :, 3, 3] = 1.0
    for k, q in enumerate(qpos_robot):
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        out[k, :, :3, :3] = data.xmat[ids].reshape(-1, 3, 3) @ SS_TO_OURS  # R_ss = R_ours A
        out[k, :, :3, 3] = data.xpos[ids]
    return out


def _robot_frames(rollout: Rollout, config: LogWriteConfig, rows: np.ndarray) -> np.ndarray:
    """(T, P, 4, 4) world part transforms of ``rollout`` at ``rows`` on ``config``'s side."""
    qpos = np.asarray(rollout.qpos)[rows, : 7 + len(rollout.joint_names)]
    return _side_turn(config) @ part_transforms_ss(nao_type(rollout.robot_type, "a SimSpark log"), qpos)


def _side_turn(config: LogWriteConfig) -> np.ndarray:
    """The right team plays towards -x: its world is ours turned half a turn about z."""
    return np.diag([-1.0, -1.0, 1.0, 1.0]) if config.side == "right" else np.eye(4)


def log_lines(
    rollout: Rollout,
    config: LogWriteConfig = LogWriteConfig(),
    others: Sequence[tuple[Rollout, LogWriteConfig]] = (),
) -> Iterator[str]:
    """The lines of the log of ``rollout`` (without newlines): its robot and ball, plus the robots
    of ``others`` (each with its own side, number and team; the step, threshold and full-scene
    period are ``config``'s), connected after it, as many lines as the shortest rollout."""
    every = config.step_s / rollout.dt_s
    if abs(every - round(every)) > 1e-6 or round(every) < 1:
        raise ConfigError(f"log step {config.step_s} s is not a whole number of rollout cycles ({rollout.dt_s} s)")
    keys = [(c.side, c.unum) for c in (config, *(c for _, c in others))]
    if len(set(keys)) != len(keys):
        raise ConfigError(f"two robots of the log have the same side and number: {keys}")
    steps = min([rollout.steps] + [r.steps for r, _ in others])
    rows = np.arange(0, steps, int(round(every)))
    robots = [
        (_robot_frames(r, c, rows), _Tree(nao_type(r.robot_type, "a SimSpark log"), c.side, c.unum))
        for r, c in ((rollout, config), *others)
    ]
    ball = np.tile(np.eye(4), (len(rows), 1, 1))
    ball[:, :3, 3] = np.asarray(rollout.ball_pos_world)[rows]
    ball = _side_turn(config) @ ball
    teams = {c.side: c.team for c in (config, *(c for _, c in others))}
    header_teams = "".join(f"(team_{side} {teams[side]})" for side in SIDES if side in teams)
    sent: list[np.ndarray] = []
    last_full = -math.inf
    for k, row in enumerate(rows):
        time_s = float(rollout.time_s[row])
        moving = [ball[k]] + [m for parts, _ in robots for m in parts[k]]
        if time_s - last_full > config.full_every_s:
            last_full = time_s
            sent = [m.copy() for m in moving]
            state = (
                f"({_FIELD_073}(play_modes {' '.join(PLAY_MODES_073)})(time {_g(time_s)}){header_teams}"
                f"(half 1)(score_left 0)(score_right 0)(play_mode 3))"
            )
            nodes = [_STATIC_TOP_RSG, f"(nd TRF {slt_text(ball[k])}{_BALL_MESH_RSG})"]
            for parts, tree in robots:
                nodes.append(_AGENT_ROOT)
                nodes += [
                    f"(nd TRF {slt_text(m)}{''.join(vis)})" for m, vis in zip(parts[k], tree.visuals, strict=False)
                ]
                nodes.append(")")
            yield f"{state}(RSG 0 1)({''.join(nodes)})"
            continue
        texts = []
        for i, m in enumerate(moving):
            if np.max(np.abs(m - sent[i])) > config.threshold:
                sent[i] = m.copy()
                texts.append(slt_text(m))
            else:
                texts.append("")
        nodes = [_STATIC_TOP_RDS, f"(nd {texts[0]}(nd StaticMesh))" if texts[0] else "(nd(nd StaticMesh))"]
        i = 1
        for _, tree in robots:
            nodes.append("(nd")
            for delta in tree.visual_deltas:
                nodes.append(f"(nd {texts[i]}{delta})" if texts[i] else f"(nd{delta})")
                i += 1
            nodes.append(")")
        yield f"((time {_g(time_s)}))(RDS 0 1)({''.join(nodes)})"


def write_log(
    rollout: Rollout,
    path: str | Path,
    config: LogWriteConfig = LogWriteConfig(),
    others: Sequence[tuple[Rollout, LogWriteConfig]] = (),
) -> dict:
    """Write `log_lines` to ``path`` atomically (gzip if the name ends in .gz)."""
    import gzip

    path = Path(path)
    lines = full = 0
    with atomic_path(path) as tmp:
        opener = gzip.open if path.name.endswith(".gz") else open
        with opener(tmp, "wt", encoding="ascii", newline="\n") as f:
            for line in log_lines(rollout, config, others):
                f.write(line + "\n")
                lines += 1
                full += "(RSG 0 1)" in line
    return {
        "output": str(path),
        "lines": lines,
        "full_messages": full,
        "step_s": config.step_s,
        "robot_type": rollout.robot_type,
        "side": config.side,
        "team": config.team,
        "unum": config.unum,
        "threshold": config.threshold,
    }
