"""Shared inputs of the log tests: the external SimSpark log and rollouts of UT's kick."""

from __future__ import annotations

import warnings
from functools import cache
from pathlib import Path

from _formats_files import external, ut_params
from _shared import EXTERNAL_LOGS

EXTERNAL_LOG = EXTERNAL_LOGS / "dainamite_course_sparkmonitor.log"


def external_log() -> Path:
    assert EXTERNAL_LOG.is_file(), (
        f"shared log missing: {EXTERNAL_LOG} (the log tests read ../shared beside the repository, or $K2P_SHARED)"
    )
    return EXTERNAL_LOG


@cache
def ut_kick_rollout(robot_type: int, seconds: float = 3.0):
    """A rollout of UT's kick.skl right-leg kick (with its type's parameters) in the kick world."""
    from k2p.motion.episode import run_episode
    from k2p.motion.sources import SourceOptions, load_source
    from k2p.motion.world import WorldConfig
    from k2p.motion.world.kick_world import KickWorld

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        make = load_source(
            external("utaustinvilla/skills/kick.skl"),
            SourceOptions(robot_type=robot_type, params=tuple(ut_params(robot_type)), skill="SKILL_KICK_RIGHT_LEG"),
        ).make_policy
    return run_episode(KickWorld(WorldConfig(robot_type=robot_type)), make(), max_time_s=seconds)
