"""Real-Nao (RoboCup SPL) joint rows -> sim targets: Aldebaran short names, sign flips of R3N
(sim_to_nao.cpp: head/shoulder/hip/knee/ankle pitch negated), the sim joints the real Nao
has; wrists and hands are dropped and reported. The real Nao has one HipYawPitch motor: a file
that names only LHipYawPitch drives both sim hip yaw-pitch joints with it."""

from __future__ import annotations

from pathlib import Path

from .aliases import ALDEBARAN_NAMES, ALDEBARAN_SHORT, ALDEBARAN_WITHOUT_SIM_JOINT, REAL_NAO_NEGATED
from .common import has_joint, target_rad


def real_row_to_targets(
    values_deg: dict[str, float],
    robot_type: int,
    path: Path,
    line: int,
    strict: bool,
    dropped: dict[str, list[int]],
) -> dict[str, float]:
    """Sim targets [rad] from real-Nao angles [deg] by short name (HY, LHYP, ...)."""
    targets: dict[str, float] = {}
    for short, value in values_deg.items():
        full = ALDEBARAN_SHORT[short]
        if full in ALDEBARAN_WITHOUT_SIM_JOINT:
            dropped.setdefault(short, []).append(line)
            continue
        joint = ALDEBARAN_NAMES[full]
        sim = -value if full in REAL_NAO_NEGATED else value
        if has_joint(robot_type, joint):
            targets[joint] = target_rad(joint, sim, robot_type, path, line, strict)
    if "llj1" in targets and "RHYP" not in values_deg:
        targets["rlj1"] = targets["llj1"]
    return targets
