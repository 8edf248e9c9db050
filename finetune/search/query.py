"""Asking a kick table for the kick that puts the ball at a target, by interpolation.

The table's measured rest points are interpolated linearly over (strength, offset) per source
(``scipy.interpolate.RegularGridInterpolator``; exact on a field linear in each axis), and so are
heights and success shares. For a target T (metres, from the ball's start, in the target frame)
and a candidate (source, s, o) with interpolated robot-frame rest point p, the approach angle
that turns p onto T's bearing is a = atan2(T) − atan2(p), clipped to the table's angle range,
and the predicted miss is |R(a)·p − T|. Candidates: a fine grid (``resolution`` points per grid
cell and axis) in every cell whose corners all succeeded in every trial (``success`` = 1). Among
those within ``tolerance_m`` of the smallest predicted miss, the lowest ball wins (``lob``: the
highest); then Nelder-Mead refines (s, o) on the predicted miss inside the candidate's cell.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy.interpolate import RegularGridInterpolator
from scipy.optimize import minimize

from k2p.motion.errors import ConfigError

from .table import KickTable
from .variants import turned


@dataclass(frozen=True)
class KickChoice:
    source: str
    source_index: int
    strength: float
    offset_m: float
    angle_rad: float
    predicted_rest_xy_m: tuple[float, float]
    predicted_miss_m: float
    height_m: float

    def to_dict(self) -> dict:
        out = asdict(self)
        out["angle_deg"] = math.degrees(self.angle_rad)
        return out


class TableQuery:
    def __init__(self, table: KickTable, resolution: int = 8, tolerance_m: float = 0.05) -> None:
        if not any(_good_cells(ok >= 1.0).any() for ok in table.success):
            raise ConfigError("the kick table has no grid cell whose corners all succeeded in every trial")
        self.table = table
        self.tolerance_m = tolerance_m
        axes = (table.strength, table.offset_m)
        self._rest = [RegularGridInterpolator(axes, table.rest_xy_m[i]) for i in range(len(table.sources))]
        self._height = [RegularGridInterpolator(axes, table.height_m[i]) for i in range(len(table.sources))]
        s = _fine(table.strength, resolution)
        o = _fine(table.offset_m, resolution)
        grid = np.stack(np.meshgrid(s, o, indexing="ij"), axis=-1).reshape(-1, 2)
        self._candidates = []
        for i in range(len(table.sources)):
            ok = _good_cells(table.success[i] >= 1.0)
            si = np.clip(np.searchsorted(table.strength, grid[:, 0], side="right") - 1, 0, len(table.strength) - 2)
            oi = np.clip(np.searchsorted(table.offset_m, grid[:, 1], side="right") - 1, 0, len(table.offset_m) - 2)
            keep = ok[si, oi]
            pts = grid[keep]
            self._candidates.append((pts, si[keep], oi[keep], self._rest[i](pts), self._height[i](pts)))

    def angle_for(self, p_xy: np.ndarray, target_xy: np.ndarray) -> np.ndarray:
        lo, hi = self.table.angle_rad
        a = np.arctan2(target_xy[1], target_xy[0]) - np.arctan2(p_xy[..., 1], p_xy[..., 0])
        a = (a + math.pi) % (2 * math.pi) - math.pi
        return np.clip(a, lo, hi)

    def miss(self, p_xy: np.ndarray, target_xy: np.ndarray) -> np.ndarray:
        a = self.angle_for(p_xy, target_xy)
        return np.linalg.norm(turned(p_xy, a) - target_xy, axis=-1)

    def query(self, target_xy: tuple[float, float], lob: bool = False) -> KickChoice:
        target = np.asarray(target_xy, dtype=float)
        if target.shape != (2,) or not np.all(np.isfinite(target)):
            raise ConfigError(f"target must be two finite numbers X Y [m], got {target_xy!r}")
        pool = []
        for i, (pts, si, oi, rest, height) in enumerate(self._candidates):
            miss = self.miss(rest, target)
            pool.append((i, pts, si, oi, miss, height))
        best_miss = min(float(m.min()) for _, _, _, _, m, _ in pool if len(m))
        choice = None
        for i, pts, si, oi, miss, height in pool:
            near = np.flatnonzero(miss <= best_miss + self.tolerance_m)
            if not len(near):
                continue
            k = near[np.argmax(height[near])] if lob else near[np.argmin(height[near])]
            key = -height[k] if lob else height[k]
            if choice is None or key < choice[0]:
                choice = (key, i, pts[k], si[k], oi[k])
        _, i, start, si, oi = choice
        t = self.table
        good = _good_cells(t.success[i] >= 1.0)
        # Refine within the candidate's cell and its neighbours, over good cells only.
        bounds = [
            (t.strength[max(0, si - 1)], t.strength[min(len(t.strength) - 1, si + 2)]),
            (t.offset_m[max(0, oi - 1)], t.offset_m[min(len(t.offset_m) - 1, oi + 2)]),
        ]
        lo, hi = np.array([b[0] for b in bounds]), np.array([b[1] for b in bounds])

        def loss(x: np.ndarray) -> float:
            x = np.clip(x, lo, hi)
            if not _in_good_cell(good, t.strength, t.offset_m, x):
                return 1e6
            return float(self.miss(self._rest[i](x[None, :])[0], target))

        res = minimize(
            loss, start, method="Nelder-Mead", bounds=bounds, options={"xatol": 1e-7, "fatol": 1e-9, "maxiter": 600}
        )
        x = np.clip(res.x, lo, hi) if res.fun <= loss(start) else start
        p = self._rest[i](x[None, :])[0]
        a = float(self.angle_for(p, target))
        rest = turned(p, a)
        return KickChoice(
            t.sources[i],
            i,
            float(x[0]),
            float(x[1]),
            a,
            (float(rest[0]), float(rest[1])),
            float(np.linalg.norm(rest - target)),
            float(self._height[i](x[None, :])[0]),
        )

    def predicted_rest(self, source_index: int, strength: float, offset_m: float, angle_rad: float) -> np.ndarray:
        p = self._rest[source_index](np.array([[strength, offset_m]]))[0]
        return turned(p, angle_rad)

    def good_cells(self, source_index: int) -> np.ndarray:
        return _good_cells(self.table.success[source_index] >= 1.0)


def _fine(axis: np.ndarray, resolution: int) -> np.ndarray:
    parts = [np.linspace(a, b, resolution + 1)[:-1] for a, b in zip(axis[:-1], axis[1:], strict=True)]
    return np.concatenate([*parts, axis[-1:]])


def _in_good_cell(good: np.ndarray, strength: np.ndarray, offset_m: np.ndarray, x: np.ndarray) -> bool:
    """Does (strength, offset) ``x`` lie in a good cell (on a shared edge: in any of them)?"""
    si = [i for i in range(len(strength) - 1) if strength[i] <= x[0] <= strength[i + 1]]
    oi = [j for j in range(len(offset_m) - 1) if offset_m[j] <= x[1] <= offset_m[j + 1]]
    return any(good[i, j] for i in si for j in oi)


def _good_cells(ok: np.ndarray) -> np.ndarray:
    """Cells (n_s − 1, n_o − 1) whose four corners are all good."""
    return ok[:-1, :-1] & ok[1:, :-1] & ok[:-1, 1:] & ok[1:, 1:]
