"""The shared kicks of the paired experiments: other teams' keyframe files (read from
``../shared/external-keyframes`` beside the repository, from ``$K2P_SHARED/external-keyframes``,
or wherever ``--keyframes`` points) and k2p's default kick, each run like ``k2p eval`` does
(docs/fidelity.md gives the commands)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from ..evaluate import Protocol
from ..formats import load_motion
from ..player import KeyframePlayer
from ..simulator import trial_ball_offset
from ..world.config import WorldConfig

REPO_ROOT = Path(__file__).resolve().parents[2]
SHARED_ENV = "K2P_SHARED"


def shared_folder() -> Path:
    """The folder of other teams' files (never copied into the repository): ``$K2P_SHARED``, else
    ``shared/`` beside the checkout."""
    return Path(os.environ.get(SHARED_ENV) or REPO_ROOT.parent / "shared")


DEFAULT_EXTERNAL = shared_folder() / "external-keyframes"
COUNTED_SPEED_M_S: float = Protocol().counted_speed_m_s
"""The launch elevation is averaged over the trials whose ball left faster than this."""
UT_PARAMS = ("utaustinvilla/paramfiles/defaultParams.txt", "utaustinvilla/paramfiles/defaultParams_t{t}.txt")


@dataclass(frozen=True)
class SharedKick:
    label: str
    path: str
    """Relative to the external keyframe folder, or ``k2p:`` + a path relative to the repository."""
    robot_type: int = 0
    params: tuple[str, ...] = ()
    skill: str | None = None

    def resolve(self, external: Path) -> Path:
        if self.path.startswith("k2p:"):
            return REPO_ROOT / self.path[4:]
        return external / self.path

    def make_policy(self, external: Path):
        path = self.resolve(external)
        if not path.is_file():
            raise ConfigError(
                f"shared kick {self.label}: {path} not found (set --keyframes to the external keyframe folder)"
            )
        params = tuple(external / p for p in self.params)
        motion = load_motion(path, robot_type=self.robot_type, params=params, skill=self.skill)
        return lambda: KeyframePlayer(motion)


def _ut(t: int) -> SharedKick:
    return SharedKick(
        f"UT t{t}", "utaustinvilla/skills/kick.skl", t, tuple(p.format(t=t) for p in UT_PARAMS), "SKILL_KICK_RIGHT_LEG"
    )


SHARED_KICKS: tuple[SharedKick, ...] = (
    *(_ut(t) for t in range(5)),
    SharedKick("FCP r0", "fcportugal/slot/r0/Kick_Motion.xml", 0),
    SharedKick("FCP r4", "fcportugal/slot/r4/Kick_Motion.xml", 4),
    SharedKick("DreamWing", "dreamwing3d/Apollo_Open_Motion/Kick_15M_t0_Right.txt", 0),
    SharedKick("Miracle3D dajiao", "miracle3d/skills/dajiao_master.skl", 4, (), "SKILL_DAJIAO_RIGHT_LEG"),
    SharedKick("RoboNewbie", "robonewbie/kick_Rijeka2013.txt", 0),
    SharedKick("k2p default", "k2p:keyframes/k2p_kick_right.kf.toml", 0),
)
KICK_LABELS: tuple[str, ...] = tuple(k.label for k in SHARED_KICKS)


def select_kicks(labels: str | None) -> tuple[SharedKick, ...]:
    """Comma-separated labels (case-insensitive), ``all`` or None for every kick, ``none`` for none."""
    if labels is None or labels.strip().lower() == "all":
        return SHARED_KICKS
    if labels.strip().lower() == "none":
        return ()
    by_label = {k.label.lower(): k for k in SHARED_KICKS}
    out = []
    for want in labels.split(","):
        key = want.strip().lower()
        if key not in by_label:
            raise ConfigError(f"kick {want.strip()!r}; valid: {', '.join(KICK_LABELS)}, all, none")
        out.append(by_label[key])
    return tuple(out)


def kick_figures(sim, kick: SharedKick, trials: int, external: Path = DEFAULT_EXTERNAL, seed: int = 0):
    """(name, unit, rule, bound, value) of ``trials`` kicks with the protocol's ball offsets
    (``k2p eval --seed 0``): the first trial of seed 0 and on."""
    make_policy = kick.make_policy(external)
    r = WorldConfig().ball_offset_range_m
    runs = [sim.kick(make_policy, kick.robot_type, trial_ball_offset(seed, i, r)) for i in range(trials)]
    res = [k.result for k in runs]
    v = np.array([k.launch_vel_world for k in runs])
    speed = np.linalg.norm(v, axis=1)
    kicked = speed > COUNTED_SPEED_M_S
    elevation = np.degrees(np.arctan2(v[kicked, 2], np.linalg.norm(v[kicked, :2], axis=1)))
    return [
        ("distance", "m", "relative", 0.15, float(np.mean([x.distance_m for x in res]))),
        ("lateral", "m", "sign", 0.0, float(np.mean([x.lateral_m for x in res]))),
        ("peak height", "m", "report", 0.0, float(np.mean([x.height_max_m for x in res]))),
        ("launch speed", "m/s", "report", 0.0, float(speed.mean())),
        ("launch elevation", "deg", "report", 0.0, float(elevation.mean()) if elevation.size else math.nan),
        ("falls", "fraction", "outcome", 0.0, float(np.mean([x.fell for x in res]))),
    ]
