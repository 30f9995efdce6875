"""Weighted prototypes z⁺_p, z⁻_p from the support memory (docs/method.md, Update step 3).

z⁺_p = mean over S⁺_p of y_p·x and z⁻_p = mean over S⁻_p of (1 − y_p)·x, where
S⁺_p = {y_p > 0.5, H(y_p) ≤ τ} and S⁻_p = {y_p < 0.5, H(y_p) ≤ τ}.  An empty support set falls back
to the single entry with the largest (+) / smallest (−) y_p, weighted the same way; ties (within the
tolerance of docs/method.md (Decisions and ties)) are broken by a
:class:`~itl.grounding.fallback.SupportFallback`: the first entry in memory order (earlier scenes first,
then object order; the default) or a seeded uniform draw.

Sums over the frozen past of the memory are cached per τ, so recomputing prototypes after an update
(or a hypothetical one) touches only the current scene's entries.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from itl.grounding.fallback import SupportFallback
from itl.grounding.support import SupportMemory, support_masks
from itl.ties import tied_with_best, tied_with_best_columns


@dataclass(frozen=True, eq=False)
class Prototypes:
    """Prototype vectors per symbol (rows follow ``symbols``) and how each was obtained.

    ``pos_fallback[j]`` is the entry index used when S⁺ of symbol j was empty, else -1 (same for neg).
    """

    symbols: tuple[str, ...]
    positive: np.ndarray
    negative: np.ndarray
    pos_fallback: tuple[int, ...]
    neg_fallback: tuple[int, ...]

    def of(self, symbol: str) -> tuple[np.ndarray, np.ndarray]:
        j = self.symbols.index(symbol)
        return self.positive[j], self.negative[j]


@dataclass(frozen=True, eq=False)
class _PastSums:
    pos_sum: np.ndarray  # (V, d)
    pos_cnt: np.ndarray  # (V,)
    neg_sum: np.ndarray
    neg_cnt: np.ndarray


def _sums(x: np.ndarray, y: np.ndarray, tau: float) -> _PastSums:
    pos, neg = support_masks(y, tau)
    wp = np.where(pos, y, 0.0)
    wn = np.where(neg, 1.0 - y, 0.0)
    return _PastSums(wp.T @ x, pos.sum(axis=0), wn.T @ x, neg.sum(axis=0))


def _past_sums(memory: SupportMemory, tau: float) -> _PastSums:
    key = ("prototype-sums", float(tau))
    cached = memory._cache.get(key)
    if cached is None:
        cached = _sums(memory.past_x, memory.past_y, tau)
        memory._cache[key] = cached
    return cached


FIRST = SupportFallback()


def fallback_ties(labels: np.ndarray, positive: bool) -> np.ndarray:
    """Entry indices (memory order) whose label ties the largest (+) / smallest (−) one, by the one tie
    rule (docs/method.md, Decisions and ties)."""
    return tied_with_best(labels, lowest=not positive)


def compute_prototypes(memory: SupportMemory, tau: float, fallback: SupportFallback = FIRST,
                       draw: int = 0) -> Prototypes:
    """All prototypes of ``memory`` under threshold ``tau`` (nats).

    ``draw`` numbers the update within the current scene (the belief passes |Δ|); with a ``random``
    fallback it selects the draw, so the same update point always makes the same choice."""
    if len(memory) == 0:
        raise ValueError("cannot compute prototypes from an empty support memory")
    past = _past_sums(memory, tau)
    cur = _sums(memory.scene_x, memory.scene_y, tau)
    pos_sum, pos_cnt = past.pos_sum + cur.pos_sum, past.pos_cnt + cur.pos_cnt
    neg_sum, neg_cnt = past.neg_sum + cur.neg_sum, past.neg_cnt + cur.neg_cnt
    # an empty set's row is replaced by its fallback below: dividing it by 1 instead of 0 spares the warning
    positive = pos_sum / np.maximum(pos_cnt, 1)[:, None]
    negative = neg_sum / np.maximum(neg_cnt, 1)[:, None]
    pfb, nfb = np.full(len(memory.symbols), -1), np.full(len(memory.symbols), -1)
    need_pos, need_neg = np.flatnonzero(pos_cnt == 0), np.flatnonzero(neg_cnt == 0)
    if len(need_pos) or len(need_neg):
        _fill_fallbacks(memory, (positive, negative), (pfb, nfb), (need_pos, need_neg), fallback, draw)
    positive.setflags(write=False)
    negative.setflags(write=False)
    return Prototypes(memory.symbols, positive, negative, tuple(pfb.tolist()), tuple(nfb.tolist()))


def _fill_fallbacks(memory: SupportMemory, protos: tuple[np.ndarray, np.ndarray], used: tuple[np.ndarray, np.ndarray],
                    need: tuple[np.ndarray, np.ndarray], rule: SupportFallback, draw: int) -> None:
    """Replace the rows of the symbols with an empty S⁺ (S⁻) by their fallback entry: the extreme label's
    tie class per column (one vectorised pass), then ``rule`` among the ties.

    Both sides are gathered and compared at once (this runs for every hypothetical update of a
    decision): the − side's labels are negated, so its lowest label is the highest of the negated
    column, and negation is exact, so every comparison of the tie rule is the one it makes on the labels."""
    n_pos = len(need[0])
    cols = np.concatenate(need)
    past_n = memory.past_x.shape[0]
    y = np.concatenate([memory.past_y[:, cols], memory.scene_y[:, cols]]) if past_n else memory.scene_y[:, cols]
    positive = np.arange(len(cols)) < n_pos
    signed = y * np.where(positive, 1.0, -1.0)  # multiplying by ±1 is exact: -y on the − side
    mask = tied_with_best_columns(signed)
    if mask is None:  # inside perturbed(): each column draws its own noise, in symbol order
        mask = np.zeros(y.shape, dtype=bool)
        for _, c in sorted((int(j), c) for c, j in enumerate(cols)):
            mask[fallback_ties(y[:, c], c < n_pos), c] = True
    idx = mask.argmax(axis=0)  # the first tied entry: the choice of ``first`` and of a single tie
    if rule.rule != "first":
        for c, j in enumerate(cols):
            tied = np.flatnonzero(mask[:, c])
            if len(tied) > 1:
                idx[c] = rule.choose(tied, memory.symbols[j], c < n_pos, memory.scene, draw)
    w = y[idx, np.arange(len(cols))]
    if past_n:
        past = idx < past_n
        x = np.empty((len(idx), memory.dim))
        x[past] = memory.past_x[idx[past]]
        x[~past] = memory.scene_x[idx[~past] - past_n]
    else:
        x = memory.scene_x[idx]
    rows = np.where(positive, w, 1.0 - w)[:, None] * x  # w·x on the + side, (1 − w)·x on the − side
    protos[0][cols[:n_pos]] = rows[:n_pos]
    protos[1][cols[n_pos:]] = rows[n_pos:]
    used[0][cols[:n_pos]] = idx[:n_pos]
    used[1][cols[n_pos:]] = idx[n_pos:]
