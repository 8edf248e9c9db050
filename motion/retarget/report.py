"""RetargetReport: how well a retarget kept what it promised, and RetargetResult."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from ..trajectory import Trajectory

GOALS: dict[str, float] = {
    "path_error_reachable_max_mm": 5.0,
    "support_slide_max_mm": 2.0,
    "penetration_max_mm": 1.0,
    "limit_violations": 0,
    "speed_violations": 0,
}
"""The issue's goals: path error <= 5 mm where reachable, slide <= 2 mm, penetration <= 1 mm,
no limit or speed violation."""


@dataclass(frozen=True)
class RetargetReport:
    """Figures of one retarget. World frame: the support sole's at the start (z up, on the
    ground); "path" is the kicking sole's centre relative to the support sole."""

    source: str
    target: str
    samples: int
    support_foot: str
    scale: float
    """Target leg length / source leg length (the kick path's scale)."""
    path_error_max_mm: float
    path_error_rms_mm: float
    path_error_reachable_max_mm: float | None
    """Max over the reachable samples (None when there is none). A sample is out of reach when
    the kicking sole ended more than ``reach_tolerance_m`` off its path and one of these held
    the leg back: the speed limit (the joint ranges alone would have allowed a pose outside the
    one-cycle speed box), the ground (the source path went into it), or a leg joint at its range."""
    limited_samples: int
    """Samples out of reach, for any of the three reasons below (counted once)."""
    speed_limited_samples: int
    ground_limited_samples: int
    """The source path went into the ground there (the ground task held the kicking foot)."""
    range_limited_samples: int
    kick_orientation_error_max_deg: float
    torso_orientation_error_max_deg: float
    support_slide_max_mm: float
    """Largest horizontal displacement of a support-foot contact point from its start."""
    support_lift_max_mm: float
    """Largest height of a support-foot contact point above the ground (flatness)."""
    penetration_max_mm: float
    """Deepest contact point (either foot) below the ground."""
    source_penetration_max_mm: float
    """The same figure for the source motion in its own support-foot world."""
    limit_violations: int
    """(sample, joint) pairs outside the joint range."""
    speed_violations: int
    """(sample, joint) pairs moving faster than the joint's speed limit between samples."""
    iterations_mean: float

    @property
    def meets_goals(self) -> bool:
        """Every goal of `GOALS` holds (False when no sample was reachable)."""
        return all(getattr(self, k) is not None and getattr(self, k) <= v for k, v in GOALS.items())

    def as_dict(self) -> dict:
        out = asdict(self)
        out["meets_goals"] = self.meets_goals
        return out


@dataclass(frozen=True)
class RetargetResult:
    trajectory: Trajectory
    report: RetargetReport
