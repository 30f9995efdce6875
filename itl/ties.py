"""The one tie rule for every decision taken over computed floats (docs/method.md, "Decisions and ties").

Scores that are equal in exact arithmetic (symmetric objects, equal supports, equal costs) come out
of floating-point sums a few ulps apart, in an order that depends on the CPU, the summation order
and the hash seed.  A plain float argmax then lets that noise pick the winner.  Every decision of
the learner goes through here instead:

- two values *tie* iff ``|a − b| ≤ max(RTOL·max(|a|, |b|), ATOL)`` (:func:`tie`);
- the winner of a choice is the canonically-first candidate whose value ties with the best value
  ``m`` (the maximum, or the minimum with ``lowest=True``) — :func:`best_index`, :func:`best`.
  "Canonically first" is the position in the sequence the caller passes, which must be an order
  that does not depend on float values (the protocol's: the act first, then the questions in their
  generated order; objects in scene order);

Ties within a tolerance are not transitive; anchoring every comparison at the best value ``m``
makes the rule well defined and deterministic.

Two test/audit hooks, neither of which touches a recorded value:

- :func:`perturbed` (or env ``ITL_TIE_PERTURB=seed:scale``) multiplies every value *inside the
  comparison* by ``1 + u``, ``u`` uniform in ±scale from a seeded RNG, and scans the candidates in
  reverse order; a decision that survives it does not depend on float noise;
- env ``ITL_TIE_LOG=FILE`` appends one line per decision where the rule's choice differs from the
  plain float argmax (first maximum): the caller's context label, both positions and values.
"""

from __future__ import annotations

import contextlib
import math
import os
from collections.abc import Callable, Iterator, Sequence
from typing import TypeVar

import numpy as np

RTOL = 1e-9  # relative tolerance of a tie
ATOL = 1e-12  # absolute floor near 0 (values are differences of O(1) quantities there)
LOG_ENV = "ITL_TIE_LOG"
PERTURB_ENV = "ITL_TIE_PERTURB"

T = TypeVar("T")

_perturbation: tuple[np.random.Generator, float] | None = None
_perturbation_env: str | None = None
_environment_read = False
_counts = {"decisions": 0, "tied": 0}


def tie(a: float, b: float, *, atol: float = ATOL) -> bool:
    """Whether ``a`` and ``b`` are equal up to the tie tolerance (``atol=0``: relative only, for
    scale-free quantities such as unnormalised probabilities)."""
    if a == b:  # also ±inf against itself
        return True
    if math.isinf(a) or math.isinf(b):
        return False
    return abs(a - b) <= max(RTOL * max(abs(a), abs(b)), atol)


@contextlib.contextmanager
def perturbed(seed: int, scale: float = 1e-13) -> Iterator[None]:
    """Within the block, every comparison of the rule sees its values times ``1 + u`` (u uniform in
    ±``scale``, seeded) and its candidates in reverse order.  Also exported as ``ITL_TIE_PERTURB`` so
    worker processes started inside the block do the same."""
    global _perturbation
    previous, previous_env = _perturbation, os.environ.get(PERTURB_ENV)
    _perturbation = (np.random.default_rng(seed), float(scale))
    os.environ[PERTURB_ENV] = f"{seed}:{scale!r}"
    try:
        yield
    finally:
        _perturbation = previous
        if previous_env is None:
            os.environ.pop(PERTURB_ENV, None)
        else:
            os.environ[PERTURB_ENV] = previous_env


def _active_perturbation() -> tuple[np.random.Generator, float] | None:
    """The hook's noise, if on: set by :func:`perturbed`, or by the environment the process started
    with (read once: a worker process started inside the block; reading the environment on every
    comparison cost a share of each decision)."""
    global _perturbation, _perturbation_env, _environment_read
    if _perturbation is None and not _environment_read:
        _environment_read = True
        env = os.environ.get(PERTURB_ENV)
        if env and env != _perturbation_env:  # a worker process started inside perturbed(...)
            seed, scale = env.split(":")
            _perturbation, _perturbation_env = (np.random.default_rng([int(seed), os.getpid()]), float(scale)), env
    return _perturbation


def perturbation_active() -> bool:
    """Whether the comparisons of the rule are perturbed now (inside :func:`perturbed`, or in a worker process
    started inside it)."""
    return _active_perturbation() is not None


def compared(values: Sequence[float]) -> list[float]:
    """The values as the rule compares them: unchanged, or inside :func:`perturbed` times ``1 + u``
    (fresh noise on every call)."""
    vals = [float(v) for v in values]
    noise = _active_perturbation()
    if noise is None:
        return vals
    rng, scale = noise
    return [v * (1.0 + u) for v, u in zip(vals, rng.uniform(-scale, scale, len(vals)), strict=True)]


def best_index(values: Sequence[float], *, context: str, lowest: bool = False, atol: float = ATOL) -> int:
    """Position of the winner among ``values`` (given in canonical order): the first whose value ties
    with the best one.  ``context`` names the decision for the audit log."""
    vals = [float(v) for v in values]
    if not vals:
        raise ValueError(f"{context}: no candidate to choose from")
    if any(math.isnan(v) for v in vals):
        raise ValueError(f"{context}: a candidate's score is NaN: {vals}")
    seen = compared(vals)
    order = range(len(vals)) if _active_perturbation() is None else range(len(vals) - 1, -1, -1)
    m = min(seen[i] for i in order) if lowest else max(seen[i] for i in order)
    tied = [i for i in order if tie(seen[i], m, atol=atol)]
    winner = min(tied)
    _counts["decisions"] += 1
    _counts["tied"] += len(tied) > 1
    _audit(vals, winner, context, lowest)
    return winner


def counts() -> dict[str, int]:
    """How many decisions this process took by the rule, and how many of them had a tie (a copy)."""
    return dict(_counts)


def _audit(vals: list[float], winner: int, context: str, lowest: bool) -> None:
    path = os.environ.get(LOG_ENV)
    if not path:
        return
    plain = min(range(len(vals)), key=vals.__getitem__) if lowest else max(range(len(vals)), key=vals.__getitem__)
    if plain != winner:
        with open(path, "a", encoding="utf-8") as fh:
            fh.write(f"{context}\t{'min' if lowest else 'max'}\tchosen #{winner} = {vals[winner]!r}\t"
                     f"float arg{'min' if lowest else 'max'} #{plain} = {vals[plain]!r}\t"
                     f"of {len(vals)}\tdiff {abs(vals[winner] - vals[plain]):.3g}\n")


def best(items: Sequence[T], score: Callable[[T], float], *, context: str, lowest: bool = False) -> T:
    """The winning item of ``items`` (canonical order) by ``score``: :func:`best_index` of the scores."""
    return items[best_index([score(x) for x in items], context=context, lowest=lowest)]


def tied_with_best_columns(matrix: np.ndarray, *, lowest: bool = False, atol: float = ATOL) -> np.ndarray | None:
    """:func:`tied_with_best` of every column of ``matrix`` at once, as a boolean mask of the matrix's
    shape (one vectorised pass, the same element-wise comparisons), or None inside :func:`perturbed`,
    where each column must draw its own noise in turn: the caller then asks column by column."""
    if _active_perturbation() is not None:
        return None
    vals = np.asarray(matrix, dtype=np.float64)
    if vals.ndim != 2 or vals.shape[0] == 0:
        raise ValueError(f"tie classes of a {vals.shape} matrix: empty or NaN")
    finite = bool(np.isfinite(vals).all())
    if not finite and np.isnan(vals).any():
        raise ValueError(f"tie classes of a {vals.shape} matrix: empty or NaN")
    m = vals.min(axis=0) if lowest else vals.max(axis=0)
    if finite:  # (the usual case, and the hot one) equality is within the tolerance and the finiteness
        return _close(vals, m, atol)  # terms below are true: the mask is the tolerance test alone
    with np.errstate(invalid="ignore"):  # inf - inf
        close = _close(vals, m, atol)
    return (vals == m) | (close & np.isfinite(vals) & np.isfinite(m))


def _close(vals: np.ndarray, m: np.ndarray | float, atol: float) -> np.ndarray:
    """|v − m| ≤ max(RTOL·max(|v|, |m|), atol), element-wise: the tolerance of :func:`tie`."""
    return np.abs(vals - m) <= np.maximum(RTOL * np.maximum(np.abs(vals), np.abs(m)), atol)


def tied_with_best(values: Sequence[float] | np.ndarray, *, lowest: bool = False, atol: float = ATOL) -> np.ndarray:
    """Positions (ascending: canonical order) of every value that ties with the best one — for a
    decision that draws among the ties itself.  Vectorised; the perturbation hook applies."""
    vals = np.asarray(values, dtype=np.float64)
    if vals.size == 0 or np.isnan(vals).any():
        raise ValueError(f"tie class of {vals.size} values: empty or NaN")
    noise = _active_perturbation()
    if noise is not None:
        rng, scale = noise
        vals = vals * (1.0 + rng.uniform(-scale, scale, vals.size))
    m = vals.min() if lowest else vals.max()
    with np.errstate(invalid="ignore"):  # inf - inf
        close = _close(vals, m, atol)
    return np.flatnonzero((vals == m) | (close & np.isfinite(vals) & bool(np.isfinite(m))))
