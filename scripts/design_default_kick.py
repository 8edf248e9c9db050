"""Design k2p's own default right-leg kick, ``keyframes/k2p_kick_right.kf.toml``, in the kick world.

The kick is a parametrised keyframe motion (``build_kick``; docs/default_kick.md names the phases
and parameters), played with FCP-style ``reach`` execution (each frame's targets are reached at the
frame's end, at most 7°/cycle). Its parameters are searched with a seeded CMA-ES (``cma_search``)
on a fitness from a fixed set of kicks with ball offsets inside the protocol's ±2 cm box (the four
corners plus random draws from a seed that is not the evaluation seed): forward distance, minus
penalties for lateral error, missed balls, falls and large torso tilts. The best kick is written
atomically (``save_motion``) after every generation that improves it, with a header comment saying
how it was made. At the end the best generation winners are re-ranked on validation kicks (another
seed), the chosen kick is written, and it is run through the 100-trial protocol (``evaluate``, seed
0), which takes no part in any choice.

    .venv/bin/python scripts/design_default_kick.py            # full search (~5 min on a quiet machine, two processes)
    .venv/bin/python scripts/design_default_kick.py --quick    # 3 generations of 6, to check it runs

Everything random takes ``--seed``; the same seed and options give the same kick.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from k2p.motion.evaluate import Protocol, evaluate, run_trial, trial_ball_offset
from k2p.motion.formats import save_motion
from k2p.motion.joints import CYCLE_S, joint_info
from k2p.motion.keyframe import Execution, Keyframe, KeyframeMotion
from k2p.motion.player import KeyframePlayer, execute_kinematic
from k2p.motion.policy import Action, Observation
from k2p.motion.sampled import keyframes_from_trajectory
from k2p.motion.sources import keyframe_source
from k2p.motion.world import WorldConfig
from k2p.motion.world.kick_world import KickWorld, tilt_rad
from k2p.motion.world.stand import standing_pose_rad

REPO = Path(__file__).resolve().parents[1]
DEFAULT_OUT = REPO / "keyframes" / "k2p_kick_right.kf.toml"

STAND_DEG = {"hip": 20.0, "knee": -40.0, "ankle": 20.0}
"""The world's standing start (motion/world/stand.py): hip pitch +20°, knee −40°, ankle +20°."""


@dataclass(frozen=True)
class Param:
    name: str
    low: float
    high: float
    start: float
    unit: str
    meaning: str


PARAMS: tuple[Param, ...] = (
    Param(
        "shift_deg",
        4.0,
        16.0,
        15.3,
        "deg",
        "weight shift: both hip rolls −s, both ankle rolls +s (parallel legs, torso over the left foot)",
    ),
    Param("t_shift_s", 0.30, 0.90, 0.66, "s", "duration of the weight shift"),
    Param(
        "support_ext_deg",
        12.0,
        36.0,
        16.0,
        "deg",
        "knee extension of both legs from −40° during the shift, hip and ankle pitch −ext/2 each "
        "(soles flat, hip higher, less knee and hip torque)",
    ),
    Param(
        "lean_deg",
        -4.0,
        16.0,
        4.0,
        "deg",
        "hip pitch of both legs added from the shift on "
        "(the torso leans forward, the centre of mass ahead of the drawn-back leg)",
    ),
    Param(
        "support_pitch_deg",
        -4.0,
        10.0,
        0.7,
        "deg",
        "support hip pitch added during lift and swing (torso lean against the swing)",
    ),
    Param("back_hip_deg", -25.0, 40.0, 0.0, "deg", "kick hip pitch at the end of the draw-back"),
    Param("back_knee_deg", -125.0, -40.0, -80.0, "deg", "kick knee at the end of the draw-back"),
    Param("back_ankle_deg", -45.0, 75.0, 38.9, "deg", "kick ankle pitch at the end of the draw-back"),
    Param("t_back_s", 0.14, 0.60, 0.3, "s", "duration of the lift and draw-back"),
    Param("swing_hip_deg", 20.0, 95.0, 63.6, "deg", "kick hip pitch target of the swing"),
    Param("swing_knee_deg", -40.0, 0.0, -9.5, "deg", "kick knee target of the swing"),
    Param("swing_ankle_deg", -45.0, 45.0, 16.1, "deg", "kick ankle pitch target of the swing"),
    Param(
        "swing_roll_deg",
        -8.0,
        8.0,
        -1.4,
        "deg",
        "kick hip roll added to the shift during lift and swing (aims the foot sideways)",
    ),
    Param(
        "swing_support_ankle_deg",
        -12.0,
        6.0,
        -2.3,
        "deg",
        "support ankle pitch added during the swing (− tips the body forward into the kick)",
    ),
    Param("t_swing_s", 0.06, 0.50, 0.16, "s", "duration of the swing (3a + 3b together with --design split)"),
    Param("t_follow_s", 0.02, 0.30, 0.06, "s", "follow-through: the swing targets are held"),
    Param("t_return_s", 0.20, 0.80, 0.3, "s", "kick leg back to the standing pose (weight still on the left)"),
    Param("t_unshift_s", 0.30, 1.00, 0.76, "s", "weight back to both feet, all joints to the standing pose"),
)
SPLIT_PARAMS: tuple[Param, ...] = (
    Param("split_frac", 0.2, 0.8, 0.75, "1", "--design split: share of the swing time in its first part (3a)"),
    Param(
        "mid_hip_delta_deg",
        -20.0,
        20.0,
        17.4,
        "deg",
        "--design split: kick hip target of 3a minus the straight-line point",
    ),
    Param(
        "mid_knee_delta_deg",
        -30.0,
        30.0,
        0.0,
        "deg",
        "--design split: kick knee target of 3a minus the straight-line point",
    ),
    Param(
        "mid_ankle_delta_deg",
        -40.0,
        40.0,
        -14.6,
        "deg",
        "--design split: kick ankle target of 3a minus the straight-line point",
    ),
)
WHIP_PARAMS: tuple[Param, ...] = (
    Param("roll_deg", 6.0, 14.0, 10.0, "deg", "weight shift: both hip rolls −r, both ankle rolls +r"),
    Param("t_pose_s", 0.5, 1.2, 0.8, "s", "duration of the weight shift into the kick pose"),
    Param("support_hip_deg", 0.0, 20.0, 5.0, "deg", "support hip pitch of the kick pose"),
    Param("support_knee_deg", -40.0, -4.0, -10.0, "deg", "support knee of the kick pose (near straight)"),
    Param(
        "support_ankle_deg",
        0.0,
        20.0,
        8.0,
        "deg",
        "support ankle pitch of the kick pose (the body leans from the ankle)",
    ),
    Param("pose_hip_deg", -10.0, 20.0, 2.0, "deg", "kick hip pitch of the kick pose"),
    Param("pose_knee_deg", -50.0, -5.0, -20.0, "deg", "kick knee of the kick pose"),
    Param("pose_ankle_deg", 0.0, 40.0, 23.0, "deg", "kick ankle pitch of the kick pose"),
    Param("t_settle_s", 0.1, 1.0, 0.6, "s", "the kick pose held (the body comes to rest over the support foot)"),
    Param("t_lift_s", 0.1, 0.4, 0.2, "s", "duration of the lift"),
    Param("lift_hip_deg", 0.0, 40.0, 18.0, "deg", "kick hip pitch at the end of the lift"),
    Param("lift_knee_deg", -110.0, -40.0, -75.0, "deg", "kick knee at the end of the lift"),
    Param(
        "lift_ankle_deg",
        0.0,
        60.0,
        43.0,
        "deg",
        "kick ankle pitch at the end of the lift (toes up: the sole leaves flat)",
    ),
    Param("t_fold_s", 0.2, 0.8, 0.5, "s", "duration of the fold"),
    Param("fold_hip_deg", 10.0, 50.0, 36.0, "deg", "kick hip pitch, leg folded"),
    Param("fold_knee_deg", -130.0, -80.0, -125.0, "deg", "kick knee, leg folded"),
    Param("fold_ankle_deg", -45.0, 0.0, -44.0, "deg", "kick ankle pitch, leg folded (toes down)"),
    Param("fold_roll_deg", -6.0, 6.0, 0.0, "deg", "kick hip roll added from the fold on (aims the foot sideways)"),
    Param("t_wait_s", 0.02, 0.4, 0.1, "s", "the folded leg held"),
    Param("t_swing_s", 0.04, 0.3, 0.12, "s", "duration of the swing frame (short: every joint at the speed clamp)"),
    Param("swing_hip_deg", 50.0, 100.0, 95.0, "deg", "kick hip pitch target of the swing"),
    Param("swing_knee_deg", -40.0, 0.0, 0.0, "deg", "kick knee target of the swing"),
    Param("swing_ankle_deg", -20.0, 60.0, 45.0, "deg", "kick ankle pitch target of the swing"),
    Param("t_follow_s", 0.02, 0.3, 0.1, "s", "follow-through: the swing targets are held"),
    Param("t_return_s", 0.3, 0.8, 0.5, "s", "kick leg back to the kick pose's support angles"),
    Param("t_unshift_s", 0.4, 1.0, 0.6, "s", "weight back to both feet, all joints to the standing pose"),
)
"""``whip``: the body leans over a near-straight support leg, the kick leg lifts with the sole flat,
folds (heel to the thigh, toes down) and whips through at the speed clamp."""
DESIGNS: dict[str, tuple[Param, ...]] = {"single": PARAMS, "split": PARAMS + SPLIT_PARAMS, "whip": WHIP_PARAMS}
"""``single``: one swing frame; ``split``: the swing in two frames (3a, 3b), so that the hip,
knee and ankle need not move in proportion (e.g. the ankle turns early and is still at contact)."""


class Space:
    """The search box of one design: names, bounds and the hand-designed start."""

    def __init__(self, design: str) -> None:
        if design not in DESIGNS:
            raise SystemExit(f"design {design!r}; valid: {', '.join(DESIGNS)}")
        params = DESIGNS[design]
        self.design = design
        self.names = tuple(p.name for p in params)
        self.low = np.array([p.low for p in params])
        self.high = np.array([p.high for p in params])
        self.start = np.array([p.start for p in params])

    def values(self, u: np.ndarray) -> dict[str, float]:
        """Parameter values for a point of the unit box."""
        return dict(zip(self.names, self.low + np.clip(u, 0.0, 1.0) * (self.high - self.low), strict=True))

    def unit(self, values: dict[str, float]) -> np.ndarray:
        return (np.array([values[n] for n in self.names]) - self.low) / (self.high - self.low)


FINAL_HOLD_S = 0.40


def _cycles_s(t: float) -> float:
    """A duration rounded to whole 20 ms cycles (at least one)."""
    return round(max(1, round(t / CYCLE_S)) * CYCLE_S, 2)


def rounded(values: dict[str, float]) -> dict[str, float]:
    """Parameter values as the kick uses them: angles to 0.1°, durations to whole cycles."""

    def one(k: str, v: float) -> float:
        if k.endswith("_deg"):
            return round(float(v), 1)
        if k.endswith("_s"):
            return _cycles_s(float(v))
        return round(float(v), 2)

    return {k: one(k, v) for k, v in values.items()}


def build_kick(values: dict[str, float], name: str = "k2p_kick_right", source: str = "") -> KeyframeMotion:
    """The kick for one parameter vector (angles rounded to 0.1°, durations to whole cycles, so
    the motion written to the file is the one that was evaluated)."""
    if "t_lift_s" in values:
        return build_whip(values, name, source)
    p = rounded(values)
    s, ext = p["shift_deg"], p["support_ext_deg"]
    hip, knee, ankle = STAND_DEG["hip"], STAND_DEG["knee"], STAND_DEG["ankle"]
    sup_hip = hip - ext / 2 + p["lean_deg"]

    def deg(**targets: float) -> dict[str, float]:
        return {k: math.radians(round(v, 2)) for k, v in targets.items()}

    frames = (
        # 1 weight shift over the left foot; both legs extend (the hip rises, the knees need less torque)
        Keyframe(
            p["t_shift_s"],
            deg(
                llj2=-s,
                rlj2=-s,
                llj6=s,
                rlj6=s,
                llj3=sup_hip,
                llj4=knee + ext,
                llj5=ankle - ext / 2,
                rlj3=sup_hip,
                rlj4=knee + ext,
                rlj5=ankle - ext / 2,
            ),
        ),
        # 2 lift the right foot and draw it back
        Keyframe(
            p["t_back_s"],
            deg(
                rlj3=p["back_hip_deg"],
                rlj4=p["back_knee_deg"],
                rlj5=p["back_ankle_deg"],
                rlj2=-s + p["swing_roll_deg"],
                llj3=sup_hip + p["support_pitch_deg"],
            ),
        ),
        # 3 swing through: hip forward, knee extends, ankle sets the foot's pitch
        *swing_frames(p, llj5=ankle - ext / 2 + p["swing_support_ankle_deg"]),
        # 4 follow-through: hold the swing targets
        Keyframe(p["t_follow_s"], {}),
        # 5 kick leg back to the standing pose, weight still on the left foot
        Keyframe(p["t_return_s"], deg(rlj3=hip, rlj4=knee, rlj5=ankle, rlj2=-s, llj3=sup_hip, llj5=ankle - ext / 2)),
        # 6 weight back to both feet, standing pose
        Keyframe(p["t_unshift_s"], deg(llj2=0.0, rlj2=0.0, llj6=0.0, rlj6=0.0, llj3=hip, llj4=knee, llj5=ankle)),
        # 7 hold the stand
        Keyframe(FINAL_HOLD_S, {}),
    )
    return KeyframeMotion(frames, robot_type=0, execution=Execution.REACH, name=name, source=source)


def build_whip(values: dict[str, float], name: str = "k2p_kick_right", source: str = "") -> KeyframeMotion:
    """The ``whip`` design's kick (its frames are named in docs/default_kick.md)."""
    p = rounded(values)
    r = p["roll_deg"]
    hip, knee, ankle = STAND_DEG["hip"], STAND_DEG["knee"], STAND_DEG["ankle"]

    def deg(**targets: float) -> dict[str, float]:
        return {k: math.radians(round(v, 2)) for k, v in targets.items()}

    support = {"llj3": p["support_hip_deg"], "llj4": p["support_knee_deg"], "llj5": p["support_ankle_deg"]}
    frames = (
        # 1 the kick pose: weight over the left foot, the body leaning over a near-straight support leg
        Keyframe(
            p["t_pose_s"],
            deg(
                llj2=-r,
                rlj2=-r,
                llj6=r,
                rlj6=r,
                **support,
                rlj3=p["pose_hip_deg"],
                rlj4=p["pose_knee_deg"],
                rlj5=p["pose_ankle_deg"],
            ),
        ),
        # 2 held: the body comes to rest over the support foot
        Keyframe(p["t_settle_s"], {}),
        # 3 lift the right foot, the sole flat (toes up: no push-off)
        Keyframe(p["t_lift_s"], deg(rlj3=p["lift_hip_deg"], rlj4=p["lift_knee_deg"], rlj5=p["lift_ankle_deg"])),
        # 4 fold: heel to the thigh, toes down
        Keyframe(
            p["t_fold_s"],
            deg(
                rlj3=p["fold_hip_deg"],
                rlj4=p["fold_knee_deg"],
                rlj5=p["fold_ankle_deg"],
                rlj2=-r + p["fold_roll_deg"],
            ),
        ),
        # 5 held folded
        Keyframe(p["t_wait_s"], {}),
        # 6 the whip: hip forward, knee straight, ankle up, at the speed clamp
        Keyframe(p["t_swing_s"], deg(rlj3=p["swing_hip_deg"], rlj4=p["swing_knee_deg"], rlj5=p["swing_ankle_deg"])),
        # 7 follow-through
        Keyframe(p["t_follow_s"], {}),
        # 8 the kick leg back under the body, weight still on the left
        Keyframe(
            p["t_return_s"],
            deg(rlj3=p["support_hip_deg"], rlj4=p["support_knee_deg"], rlj5=p["support_ankle_deg"], rlj2=-r),
        ),
        # 9 weight back to both feet, standing pose
        Keyframe(
            p["t_unshift_s"],
            deg(
                llj2=0.0, rlj2=0.0, llj6=0.0, rlj6=0.0, llj3=hip, llj4=knee, llj5=ankle, rlj3=hip, rlj4=knee, rlj5=ankle
            ),
        ),
        # 10 hold the stand
        Keyframe(FINAL_HOLD_S, {}),
    )
    return KeyframeMotion(frames, robot_type=0, execution=Execution.REACH, name=name, source=source)


def swing_frames(p: dict[str, float], **support: float) -> tuple[Keyframe, ...]:
    """The swing: one frame, or (``split_frac`` given) two frames whose middle targets are the
    straight line from the draw-back to the swing targets plus the ``mid_*_delta`` offsets."""
    end = {"rlj3": p["swing_hip_deg"], "rlj4": p["swing_knee_deg"], "rlj5": p["swing_ankle_deg"]}
    support_rad = {k: math.radians(round(v, 2)) for k, v in support.items()}
    end_rad = {k: math.radians(round(v, 2)) for k, v in end.items()}
    if "split_frac" not in p:
        return (Keyframe(p["t_swing_s"], {**end_rad, **support_rad}),)
    cycles = max(2, round(p["t_swing_s"] / CYCLE_S))
    a = min(cycles - 1, max(1, round(p["split_frac"] * cycles)))
    frac = a / cycles
    back = {"rlj3": p["back_hip_deg"], "rlj4": p["back_knee_deg"], "rlj5": p["back_ankle_deg"]}
    delta = {"rlj3": p["mid_hip_delta_deg"], "rlj4": p["mid_knee_delta_deg"], "rlj5": p["mid_ankle_delta_deg"]}
    mid = {}
    for j in end:
        info = joint_info(0, j)
        lo, hi = math.degrees(info.min_rad), math.degrees(info.max_rad)
        mid[j] = math.radians(round(min(hi, max(lo, back[j] + frac * (end[j] - back[j]) + delta[j])), 2))
    return (
        Keyframe(round(a * CYCLE_S, 2), {**mid, **support_rad}),
        Keyframe(round((cycles - a) * CYCLE_S, 2), end_rad),
    )


class TiltWatch:
    """Wraps a policy and records the largest torso tilt it observes [deg]."""

    def __init__(self, policy: KeyframePlayer) -> None:
        self.policy = policy
        self.robot_type = policy.robot_type
        self.joint_names = policy.joint_names
        self.max_tilt_deg = 0.0
        self.upright_cycles = 0
        """Cycles observed before the torso first tilted more than 30° (all of them if it never did)."""

    def reset(self, obs: Observation) -> None:
        self.max_tilt_deg = 0.0
        self.upright_cycles = 0
        self.policy.reset(obs)

    def act(self, obs: Observation) -> Action:
        self.max_tilt_deg = max(self.max_tilt_deg, math.degrees(tilt_rad(np.asarray(obs.torso_quat_wxyz))))
        self.upright_cycles += self.max_tilt_deg <= 30.0
        return self.policy.act(obs)


def search_offsets(seed: int, n_random: int, range_m: float = 0.02) -> list[tuple[float, float]]:
    """The fitness kicks' ball offsets: the four corners of the ±range box, the centre, and
    ``n_random`` draws of the protocol's offset law under ``seed`` (not the evaluation seed 0)."""
    corners = [(sx * range_m, sy * range_m) for sx in (-1, 1) for sy in (-1, 1)]
    return corners + [(0.0, 0.0)] + [trial_ball_offset(seed, i, range_m) for i in range(n_random)]


UPRIGHT_CAP_S = 2.0


def trial_score(
    distance_m: float,
    lateral_m: float,
    counted: bool,
    fell: bool,
    max_tilt_deg: float,
    upright_s: float = UPRIGHT_CAP_S,
) -> float:
    """One kick's score: forward distance (capped at 12 m) minus penalties [m-equivalents]; a fall
    costs less the later it comes (``upright_s``: time before the torso first tilted past 30°,
    capped at 2 s), so that a search that starts among falling kicks has a slope to climb."""
    return (
        min(distance_m, 12.0)
        - 1.0 * abs(lateral_m)
        - 3.0 * (not counted)
        - 5.0 * fell
        - 0.05 * max(0.0, max_tilt_deg - 20.0)
        + 1.0 * min(upright_s, UPRIGHT_CAP_S)
    )


_WORLDS: dict[float, KickWorld] = {}


def _world(extra_gap_m: float) -> KickWorld:
    """The kick world of this process, with the ball ``extra_gap_m`` further ahead of the foot."""
    if extra_gap_m not in _WORLDS:
        base = WorldConfig()
        _WORLDS[extra_gap_m] = KickWorld(WorldConfig(ball_gap_m=base.ball_gap_m + extra_gap_m))
    return _WORLDS[extra_gap_m]


def replayed(motion: KeyframeMotion) -> KeyframeMotion:
    """The kick as retargeting and cloning replay it: its kinematic execution, one ``reach`` frame
    per 20 ms sample (``keyframes_from_trajectory``)."""
    return keyframes_from_trajectory(execute_kinematic(motion, standing_pose_rad(0), hold_s=0.0), name=motion.name)


def fitness(
    values: dict[str, float],
    offsets: list[tuple[float, float]],
    replay_kicks: int = 0,
    far_kicks: int = 0,
    far_gap_m: float = 0.0,
) -> tuple[float, dict]:
    """Mean trial score plus 0.3 × the worst (reliability first), over the offsets played from the
    file, the first ``replay_kicks`` offsets played as the 20 ms replay, and the first ``far_kicks``
    offsets with the ball ``far_gap_m`` further ahead (the server's support leg gives way more, so
    its toe reaches less far: a kick that only grazes the ball here misses it there); and the raw
    figures."""
    motion = build_kick(values)
    runs = [(motion, off, 0.0) for off in offsets]
    runs += [(replayed(motion), off, 0.0) for off in offsets[:replay_kicks]]
    runs += [(motion, off, far_gap_m) for off in offsets[:far_kicks]]
    scores, dist, falls, miss = [], [], 0, 0
    for played, off, gap in runs:
        watch = TiltWatch(KeyframePlayer(played))
        r = run_trial(_world(gap), watch, off, Protocol())
        scores.append(
            trial_score(
                r.distance_m, r.lateral_m, r.counted, r.fell, watch.max_tilt_deg, watch.upright_cycles * CYCLE_S
            )
        )
        dist.append(r.distance_m)
        falls += r.fell
        miss += not r.counted
    f = float(np.mean(scores) + 0.3 * np.min(scores))
    return f, {"distance_mean_m": round(float(np.mean(dist)), 3), "falls": falls, "misses": miss}


def _fitness_job(args: tuple) -> tuple[float, dict]:
    return fitness(*args)


def cma_search(f_batch, x0: np.ndarray, sigma0: float, generations: int, popsize: int, seed: int, on_generation=None):
    """A plain CMA-ES (Hansen's tutorial, rank-one + rank-mu updates) maximising ``f_batch``
    over the unit box [0, 1]^n (candidates are clipped into it)."""
    rng = np.random.default_rng(seed)
    n = len(x0)
    mu = popsize // 2
    w = np.log(mu + 0.5) - np.log(np.arange(1, mu + 1))
    w /= w.sum()
    mueff = 1.0 / np.sum(w**2)
    cc = (4 + mueff / n) / (n + 4 + 2 * mueff / n)
    cs = (mueff + 2) / (n + mueff + 5)
    c1 = 2 / ((n + 1.3) ** 2 + mueff)
    cmu = min(1 - c1, 2 * (mueff - 2 + 1 / mueff) / ((n + 2) ** 2 + mueff))
    damps = 1 + 2 * max(0.0, math.sqrt((mueff - 1) / (n + 1)) - 1) + cs
    chin = math.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n * n))
    mean, sigma = np.array(x0, float), sigma0
    C, pc, ps = np.eye(n), np.zeros(n), np.zeros(n)
    best_x, best_f = mean.copy(), -math.inf
    for g in range(generations):
        eigval, B = np.linalg.eigh(C)
        D = np.sqrt(np.maximum(eigval, 1e-20))
        z = rng.standard_normal((popsize, n))
        y = (z * D) @ B.T
        x = np.clip(mean + sigma * y, 0.0, 1.0)
        y = (x - mean) / sigma  # the step actually taken (boundary clipping)
        fs, infos = f_batch(x)
        order = np.argsort(fs)[::-1]
        if fs[order[0]] > best_f:
            best_f, best_x = float(fs[order[0]]), x[order[0]].copy()
        y_sel = y[order[:mu]]
        y_w = w @ y_sel
        mean = mean + sigma * y_w
        C_inv_sqrt = B @ np.diag(1 / D) @ B.T
        ps = (1 - cs) * ps + math.sqrt(cs * (2 - cs) * mueff) * (C_inv_sqrt @ y_w)
        hsig = np.linalg.norm(ps) / math.sqrt(1 - (1 - cs) ** (2 * (g + 1))) / chin < 1.4 + 2 / (n + 1)
        pc = (1 - cc) * pc + hsig * math.sqrt(cc * (2 - cc) * mueff) * y_w
        C = (1 - c1 - cmu) * C + c1 * (np.outer(pc, pc) + (1 - hsig) * cc * (2 - cc) * C) + cmu * (y_sel.T * w) @ y_sel
        C = (C + C.T) / 2
        sigma *= math.exp((cs / damps) * (np.linalg.norm(ps) / chin - 1))
        sigma = min(sigma, 0.5)
        if on_generation is not None:
            on_generation(g, best_x, best_f, x[order[0]], fs[order[0]], infos[order[0]], sigma)
    return best_x, best_f


def describe(values: dict[str, float]) -> str:
    return ", ".join(f"{n}={v:g}" for n, v in rounded(values).items())


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--design", choices=tuple(DESIGNS), default="whip", help="parameter set (default whip)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the search (default 0)")
    ap.add_argument("--generations", type=int, default=36, help="CMA-ES generations (0: write the start values)")
    ap.add_argument("--popsize", type=int, default=10)
    ap.add_argument("--sigma", type=float, default=0.2, help="initial CMA step in the unit box")
    ap.add_argument("--random-offsets", type=int, default=1, help="random fitness kicks besides corners and centre")
    ap.add_argument("--offset-seed", type=int, default=1000, help="seed of the random fitness kicks (not 0)")
    ap.add_argument(
        "--validate-top",
        type=int,
        default=4,
        help="re-rank this many of the best generation winners on the validation kicks (default 4)",
    )
    ap.add_argument(
        "--validation-offsets", type=int, default=5, help="random validation kicks besides corners and centre"
    )
    ap.add_argument("--validation-seed", type=int, default=2000, help="seed of the random validation kicks (not 0)")
    ap.add_argument(
        "--replay-kicks",
        type=int,
        default=2,
        help="of the fitness kicks, this many are also played as the 20 ms replay (default 2)",
    )
    ap.add_argument(
        "--far-kicks",
        type=int,
        default=3,
        help="of the fitness kicks, this many are also played with the ball --far-gap-m further ahead (default 3)",
    )
    ap.add_argument("--far-gap-m", type=float, default=0.04, help="extra ball gap of the far kicks [m] (default 0.04)")
    ap.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    ap.add_argument("--start", type=str, default="", help="start values, name=value,... (default: the hand design)")
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    ap.add_argument("--final-trials", type=int, default=20)
    ap.add_argument(
        "--finalists",
        type=Path,
        default=None,
        help="also write the validated candidates here as top1.kf.toml, ... (best first), to check in SimSpark",
    )
    ap.add_argument("--quick", action="store_true", help="3 generations of 6, 10 final trials")
    args = ap.parse_args(argv)
    if args.quick:
        args.generations, args.popsize, args.random_offsets, args.final_trials = 3, 6, 1, 10
        args.validate_top, args.validation_offsets = 2, 2
    space = Space(args.design)
    x0 = dict(zip(space.names, space.start, strict=True))
    for item in filter(None, args.start.split(",")):
        key, value = item.split("=")
        if key.strip() not in x0:
            raise SystemExit(f"--start: unknown parameter {key.strip()!r}; valid: {', '.join(space.names)}")
        x0[key.strip()] = float(value)
    offsets = search_offsets(args.offset_seed, args.random_offsets)
    name = args.out.name.removesuffix(".kf.toml")  # the motion's name: its file's
    kick_mix = (args.replay_kicks, args.far_kicks, args.far_gap_m)
    pool = ProcessPoolExecutor(args.workers) if args.workers > 1 else None
    t0 = time.time()

    def f_batch(units: np.ndarray):
        jobs = [(space.values(u), offsets, *kick_mix) for u in units]
        results = list(pool.map(_fitness_job, jobs)) if pool else [_fitness_job(j) for j in jobs]
        return np.array([r[0] for r in results]), [r[1] for r in results]

    state = {"best": -math.inf}
    winners: list[tuple[float, int, np.ndarray]] = []

    def header(values: dict[str, float], how: str) -> str:
        return (
            f"k2p's own right-leg kick, designed in the k2p kick world by scripts/design_default_kick.py "
            f"(design {args.design}, seed {args.seed}, CMA-ES popsize {args.popsize}, {args.generations} generations, "
            f"{len(offsets)} fitness kicks per candidate, offset seed {args.offset_seed}; {how}; "
            f"see docs/default_kick.md). Parameters: {describe(values)}"
        )

    def on_generation(g, best_u, best_f, gen_u, gen_f, gen_info, sigma):
        print(
            f"gen {g + 1:3d}/{args.generations} best {best_f:7.3f} this gen {gen_f:7.3f} {gen_info} "
            f"sigma {sigma:.3f} {time.time() - t0:6.0f}s",
            file=sys.stderr,
            flush=True,
        )
        winners.append((float(gen_f), g, np.array(gen_u)))
        if best_f > state["best"]:  # a usable kick on disk at every moment of the search
            state["best"] = best_f
            values = space.values(best_u)
            how = f"search best so far, generation {g + 1}, fitness {best_f:.3f}"
            save_motion(build_kick(values, name, source=header(values, how)), args.out)

    def finish(values: dict[str, float], how: str) -> int:
        """Write the chosen kick and run it through the protocol (seed 0, which chose nothing)."""
        motion = build_kick(values, name, source=header(values, how))
        save_motion(motion, args.out)
        print(f"wrote {args.out}: {how}")
        print(f"parameters: {describe(values)}")
        print(f"wall time {time.time() - t0:.0f} s")
        report = evaluate(
            keyframe_source(motion), WorldConfig(), trials=args.final_trials, seed=0, workers=1, source=str(args.out)
        )
        print(report.summary_line())
        return 0

    f0, info0 = fitness(x0, offsets, *kick_mix)
    print(f"start fitness {f0:.3f} {info0}", file=sys.stderr)
    if args.generations == 0:  # no search: the start values as they are
        if pool:
            pool.shutdown()
        return finish(x0, f"no search: the start values, fitness {f0:.3f}")
    best_u, best_f = cma_search(
        f_batch, space.unit(x0), args.sigma, args.generations, args.popsize, args.seed, on_generation
    )
    print(f"search best fitness {best_f:.3f}: {describe(space.values(best_u))}", file=sys.stderr)
    print(f"search wall time {time.time() - t0:.0f} s", file=sys.stderr)
    # Re-rank the best generation winners on kicks the search never saw (not the evaluation seed).
    top = sorted(winners, key=lambda w: -w[0])[: args.validate_top]
    validation = search_offsets(args.validation_seed, args.validation_offsets)
    jobs = [(space.values(u), validation, *kick_mix) for _, _, u in top]
    checked = list(pool.map(_fitness_job, jobs)) if pool else [_fitness_job(j) for j in jobs]
    if pool:
        pool.shutdown()
    for (f, g, _), (fv, info) in zip(top, checked, strict=True):
        print(
            f"validation: generation {g + 1} search fitness {f:.3f} validation fitness {fv:.3f} {info}", file=sys.stderr
        )
    pick = int(np.argmax([c[0] for c in checked]))
    if args.finalists is not None:
        for rank, i in enumerate(np.argsort([-c[0] for c in checked]), 1):
            f, g, u = top[i]
            how = f"finalist {rank}: generation {g + 1} winner, validation fitness {checked[i][0]:.3f}"
            save_motion(
                build_kick(space.values(u), source=header(space.values(u), how)), args.finalists / f"top{rank}.kf.toml"
            )
    f_search, g_pick, u_pick = top[pick]
    values = space.values(u_pick)
    how = (
        f"chosen: generation {g_pick + 1} winner (search fitness {f_search:.3f}), best of the top {len(top)} on "
        f"{len(validation)} validation kicks (seed {args.validation_seed}, fitness {checked[pick][0]:.3f})"
    )
    return finish(values, how)


if __name__ == "__main__":
    raise SystemExit(main())
