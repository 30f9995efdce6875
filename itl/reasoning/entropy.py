"""Binary entropy in nats, H(y) = −y ln y − (1−y) ln(1−y) (docs/method.md, Inference), vectorised.

Exact at the ends: H(0) = H(1) = 0 (no 0·log 0 warnings), and values outside (0, 1) — rounding
of a marginal — count as certain.  Inside (0, 1) it is the plain formula, term by term, so results
are bit-for-bit those of the textbook expression.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def binary_entropy(y: np.ndarray | Sequence[float] | float) -> np.ndarray:
    """H(y) elementwise (a 0-d array for a scalar)."""
    y = np.asarray(y, dtype=np.float64)
    inside = (y > 0.0) & (y < 1.0)
    # the updates' hot path: no value to guard (a scalar stays 0-d; the ufunc's own reduction, as .all() runs it)
    every = bool(y.ndim and np.logical_and.reduce(inside, axis=None))
    safe = y if every else np.where(inside, y, 0.5)
    h = -safe * np.log(safe) + -(1.0 - safe) * np.log(1.0 - safe)
    return h if every else np.where(inside, h, 0.0)
