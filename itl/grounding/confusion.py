"""Apple confusion: a seeded knob that makes the fruit protocol's apple varieties harder to tell apart.

The offline featurizer separates the simulated varieties far more cleanly than the thesis's real robot
perceived its apples (there π_corr needed about 3 attempts per task; in simulation it needs about 1).
:func:`confuse` pulls each apple's unit embedding towards the scene's mean apple and replaces what it
loses by seeded Gaussian noise of the same size, so κ = 0 leaves perception as rendered and κ = 1 leaves
only noise around one shared apple::

    x'_i = unit(μ + (1 − κ)·(u_i − μ) + κ·s·ε_i),   ε_i ~ N(0, I) seeded by (key, i)

with u_i = unit(x_i), μ the mean of the scene's apples' u_i and s = √(mean_i ‖u_i − μ‖² / d) their
per-coordinate spread (so the noise is as large as the differences it stands in for, whatever the
featurizer).  Rows that are not apples (the basket) are left exactly as they are.

Embeddings alone cannot make the task as hard as the real robot found it: the simulated detector's
``granny_smith`` scores (the apples' base weights) still rank granny smiths high.  :func:`confuse_scores`
treats them the same way, s'_i = clip(m + (1 − κ)·(s_i − m) + κ·σ·ε'_i, 0.4, 0.7) with m, σ the mean and
standard deviation of the scene's apple scores and [0.4, 0.7] the detector's range, so at κ = 1 neither
channel tells the varieties apart.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from itl.errors import ItlError

CONFUSION_STREAM = 0x636F6E66  # separates these draws from every other use of the run's seed
SCORE_STREAM = 1  # the detector scores' draws, apart from the embeddings' (stream 0)
SCORE_RANGE = (0.4, 0.7)  # the simulated detector's scores (sims/fruit.py)


class ConfusionError(ItlError, ValueError):
    """A confusion value outside [0, 1] or rows that do not fit the embeddings."""


def check_confusion(kappa: object) -> list[str]:
    """Problems with a confusion value (a number in [0, 1]), for a config's checks."""
    ok = isinstance(kappa, int | float) and not isinstance(kappa, bool) and math.isfinite(kappa) and 0 <= kappa <= 1
    return [] if ok else [f"confusion {kappa!r} must be a number in [0, 1]"]


def confuse(x: np.ndarray, apples: Sequence[bool], kappa: float, key: Sequence[int]) -> np.ndarray:
    """``x`` with its apple rows (``apples[i]`` true) confused by κ (module docstring); κ = 0 returns ``x``.

    Row i's noise is drawn from (key, i) alone, so a scene's embeddings depend on the key and nothing else."""
    problems = check_confusion(kappa)
    if problems:
        raise ConfusionError(problems[0])
    x = np.asarray(x, dtype=np.float64)
    if len(apples) != len(x):
        raise ConfusionError(f"{len(apples)} apple flags for {len(x)} embeddings")
    rows = [i for i, a in enumerate(apples) if a]
    if kappa == 0 or not rows:
        return x
    u = x[rows] / np.linalg.norm(x[rows], axis=1, keepdims=True)
    mu = u.mean(axis=0)
    spread = math.sqrt(float(np.mean(np.sum((u - mu) ** 2, axis=1))) / x.shape[1])
    eps = np.stack([np.random.default_rng([CONFUSION_STREAM, 0, *map(int, key), i]).standard_normal(x.shape[1])
                    for i in rows])
    v = mu + (1 - kappa) * (u - mu) + kappa * spread * eps
    out = x.copy()
    out[rows] = v / np.linalg.norm(v, axis=1, keepdims=True)
    return out


def confuse_scores(scores: Sequence[float], kappa: float, key: Sequence[int]) -> list[float]:
    """The apples' detector scores confused by κ (module docstring), rounded as the detector's; κ = 0
    returns them unchanged.  Score i's noise is drawn from (key, i) alone."""
    problems = check_confusion(kappa)
    if problems:
        raise ConfusionError(problems[0])
    s = np.asarray(scores, dtype=np.float64)
    if kappa == 0 or len(s) == 0:
        return [float(v) for v in s]
    m, sd = float(s.mean()), float(s.std())
    eps = np.array([np.random.default_rng([CONFUSION_STREAM, SCORE_STREAM, *map(int, key), i]).standard_normal()
                    for i in range(len(s))])
    out = np.clip(m + (1 - kappa) * (s - m) + kappa * sd * eps, *SCORE_RANGE)
    return [round(float(v), 4) for v in out]
