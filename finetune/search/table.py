"""Kick look-up tables: a grid over strength × ball offset per kick source, measured under the
protocol, plus the approach-angle range (applied, not measured: see ``variants``).

Grid spec (``--grid``): ``strength=LO:HI:N,offset=LO:HI:N,angle=LO:HI`` — strength without unit,
offset in metres, angle in degrees (an interval: the angle is applied exactly, so it needs no
grid points). Per grid point the table stores the mean rest point of the ball in the robot's
frame over ``trials`` protocol kicks (x forward, y left, from the ball's start) [m], its spread
(RMS distance of the trials from the mean) [m], the mean of the highest ball [m] and the share of
successful trials (counted, robot upright).

File: a k2p ``.npz`` of kind ``kick_table`` (``motion.npz_file``): arrays ``strength`` (n_s,),
``offset_m`` (n_o,), ``rest_xy_m`` (n_src, n_s, n_o, 2), ``spread_m``, ``height_m``, ``success``
(n_src, n_s, n_o); the header names the sources, their kick phases (``kick_frames``: first and
last frame, from 1), the angle range and settings.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from k2p.motion.errors import ConfigError
from k2p.motion.keyframe import KeyframeMotion
from k2p.motion.npz_file import read_npz, write_npz

from .evaluator import TrialRunner
from .variants import kick_frame, scaled_kick

KIND = "kick_table"
SCHEMA_VERSION = 1
_ARRAYS = ("strength", "offset_m", "rest_xy_m", "spread_m", "height_m", "success")


@dataclass(frozen=True)
class GridSpec:
    strength: tuple[float, ...]
    offset_m: tuple[float, ...]
    angle_rad: tuple[float, float]

    @classmethod
    def parse(cls, text: str) -> GridSpec:
        """``strength=LO:HI:N,offset=LO:HI:N,angle=LO:HI`` (module docstring); every axis needed."""
        axes: dict[str, list[float]] = {}
        for item in filter(None, (t.strip() for t in text.split(","))):
            name, _, rest = item.partition("=")
            if name not in ("strength", "offset", "angle"):
                raise ConfigError(f"--grid {item!r}: unknown axis {name!r}; valid: strength, offset, angle")
            try:
                axes[name] = [float(v) for v in rest.split(":")]
            except ValueError:
                raise ConfigError(f"--grid {item!r}: expected numbers separated by ':'") from None
        missing = [a for a in ("strength", "offset", "angle") if a not in axes]
        if missing:
            raise ConfigError(
                f"--grid {text!r}: missing axis {', '.join(missing)}; expected "
                "strength=LO:HI:N,offset=LO:HI:N,angle=LO:HI"
            )

        def line(name: str) -> tuple[float, ...]:
            v = axes[name]
            if len(v) != 3 or not (v[2] >= 2 and v[2] == int(v[2]) and v[0] < v[1]):
                raise ConfigError(
                    f"--grid {name}: expected LO:HI:N with LO < HI and an integer N >= 2, got "
                    f"{':'.join(f'{x:g}' for x in v)}"
                )
            return tuple(float(x) for x in np.linspace(v[0], v[1], int(v[2])))

        angle = axes["angle"]
        if len(angle) != 2 or not angle[0] <= angle[1] or not all(abs(a) <= 180 for a in angle):
            raise ConfigError("--grid angle: expected LO:HI in degrees, -180 <= LO <= HI <= 180")
        strength = line("strength")
        if strength[0] < 0:
            raise ConfigError("--grid strength: must be >= 0")
        return cls(strength, line("offset"), (math.radians(angle[0]), math.radians(angle[1])))


@dataclass(frozen=True)
class KickTable:
    sources: tuple[str, ...]
    strength: np.ndarray
    offset_m: np.ndarray
    angle_rad: tuple[float, float]
    rest_xy_m: np.ndarray
    spread_m: np.ndarray
    height_m: np.ndarray
    success: np.ndarray
    header: dict = dataclasses.field(default_factory=dict)

    def save(self, path: Path) -> None:
        header = {
            **self.header,
            "kind": KIND,
            "schema_version": SCHEMA_VERSION,
            "sources": list(self.sources),
            "angle_rad": list(self.angle_rad),
        }
        write_npz(path, header, {n: getattr(self, n) for n in _ARRAYS})

    @classmethod
    def load(cls, path: Path) -> KickTable:
        header, arrays = read_npz(path, kind=KIND, schema_version=SCHEMA_VERSION, arrays=_ARRAYS)
        return cls(tuple(header["sources"]), angle_rad=tuple(header["angle_rad"]), header=header, **arrays)


def build_table(
    sources: Sequence[tuple[str, KeyframeMotion]],
    grid: GridSpec,
    runner: TrialRunner,
    progress: Callable[[int], None] | None = None,
    header: dict | None = None,
    kick_frames: Sequence[tuple[int, int] | None] | None = None,
) -> KickTable:
    """Measure every (source, strength, offset) of the grid with the runner's trials.
    ``kick_frames[i]``: source i's kick phase (first, last from 0); None: the detected frame."""
    shape = (len(sources), len(grid.strength), len(grid.offset_m))
    motions, configs, frames = [], [], []
    for i, (_, motion) in enumerate(sources):
        phase = kick_frames[i] if kick_frames is not None else None
        first, last = phase if phase is not None else (kick_frame(motion),) * 2
        frames.append([first + 1, last + 1])
        for s in grid.strength:
            for o in grid.offset_m:
                motions.append(scaled_kick(motion, s, first, last))
                configs.append(dataclasses.replace(runner.world_config, ball_lateral_m=o))
    trials = runner.run(motions, progress=progress, configs=configs)
    rest = np.array([[(r.distance_m, r.lateral_m) for r in t] for t in trials])  # (points, trials, 2)
    mean = rest.mean(axis=1)
    spread = np.sqrt(((rest - mean[:, None, :]) ** 2).sum(axis=2).mean(axis=1))
    height = np.array([np.mean([r.height_max_m for r in t]) for t in trials])
    ok = np.array([np.mean([r.counted and not r.fell for r in t]) for t in trials])
    info = {
        **(header or {}),
        "kick_frames": frames,
        "trials": len(runner.offsets),
        "world": dataclasses.asdict(runner.world_config),
        "sim": runner.sim,
    }
    return KickTable(
        tuple(name for name, _ in sources),
        np.array(grid.strength),
        np.array(grid.offset_m),
        grid.angle_rad,
        mean.reshape(*shape, 2),
        spread.reshape(shape),
        height.reshape(shape),
        ok.reshape(shape),
        info,
    )
