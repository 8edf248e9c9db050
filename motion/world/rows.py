"""Row-wise vector algebra on (n, 3) arrays, for the per-cycle work of the kick world.

``np.cross`` spends most of its time on axis handling (moveaxis, normalize_axis_tuple): on the
world's few rows it cost more than MuJoCo's step. ``cross_rows`` does the same products and
differences in the same order, so its results are bit for bit numpy's.
"""

from __future__ import annotations

import numpy as np


def cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The cross product of each row of ``a`` with the same row of ``b`` ((n, 3) each)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out
