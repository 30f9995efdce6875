"""Weighted prototypes z⁺_p, z⁻_p from the support memory (docs/method.md, Update step 3).

z⁺_p = mean over S⁺_p of y_p·x and z⁻_p = mean over S⁻_p of (1 − y_p)·x, where
S⁺_p = {y_p > 0.5, H(y_p) ≤ τ} and S⁻_p = {y_p < 0.5, H(y_p) ≤ τ}.  An empty support set falls back
to the single entry with the largest (+) / smallest (−) y_p, weighted the same way; ties (within the
tolerance of docs/method.md (Decisions and ties)) are broken by a
:class:`~itl.grounding.fallback.SupportFallback`: the first entry in memory order (earlier scenes first,
then object order; the default) or a seeded uniform draw.

Sums over the frozen past of the memory are cached per τ, so recomputing prototypes after an update
(or a hypothetical one) touches only the current scene's entries; :func:`prototypes_of_labels` computes them
for many labellings of the scene at once (a decision's hypothetical updates), bit for bit as one by one.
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
class PrototypeStack:
    """The prototypes of H labellings of one memory's scene (:func:`prototypes_of_labels`): (H, |V|, d)
    stacks, and the fallback entries per h; ``stack[h]`` is the :class:`Prototypes` of labelling h."""

    symbols: tuple[str, ...]
    positive: np.ndarray
    negative: np.ndarray
    pos_fallback: list[list[int]]
    neg_fallback: list[list[int]]

    def __len__(self) -> int:
        return len(self.positive)

    def __getitem__(self, h: int) -> Prototypes:
        return Prototypes(self.symbols, self.positive[h], self.negative[h], tuple(self.pos_fallback[h]),
                          tuple(self.neg_fallback[h]))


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
    return _PastSums(np.matmul(wp.T, x), pos.sum(axis=0), np.matmul(wn.T, x), neg.sum(axis=0))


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
    return prototypes_of_labels(memory, memory.scene_y[None], tau, fallback, draw)[0]


def prototypes_of_labels(memory: SupportMemory, labels: np.ndarray, tau: float, fallback: SupportFallback = FIRST,
                         draw: int = 0) -> PrototypeStack:
    """``compute_prototypes(memory.with_scene_labels(labels[h]), …)`` for every h of an (H, n, |V|) stack of
    scene labels, bit for bit, in one vectorised pass: a decision's hypothetical updates differ in the
    scene's labels only, and their cost was numpy's per-call overhead on small arrays.

    Every step is element-wise, a comparison or a max/min (exact whatever the array's shape), except the
    weighted sums over the scene's entries, which stay one matrix product per h of the same shape and
    layout as a single scene's."""
    if len(memory) == 0:
        raise ValueError("cannot compute prototypes from an empty support memory")
    y = np.asarray(labels, dtype=np.float64)
    if y.ndim != 3 or y.shape[1:] != memory.scene_y.shape:
        raise ValueError(f"scene labels have shape {y.shape[1:]}, expected {memory.scene_y.shape}")
    past, x = _past_sums(memory, tau), memory.scene_x
    pos, neg = support_masks(y, tau)
    wp = np.where(pos, y, 0.0)
    wn = np.where(neg, 1.0 - y, 0.0)
    pos_sum = np.empty((len(y), *past.pos_sum.shape))
    neg_sum = np.empty_like(pos_sum)
    for h in range(len(y)):  # (each h a C-ordered (n, |V|) slice, as a single scene's array)
        pos_sum[h] = past.pos_sum + np.matmul(wp[h].T, x)
        neg_sum[h] = past.neg_sum + np.matmul(wn[h].T, x)
    pos_cnt = past.pos_cnt + np.add.reduce(pos, axis=1)
    neg_cnt = past.neg_cnt + np.add.reduce(neg, axis=1)
    # an empty set's row is replaced by its fallback below: dividing it by 1 instead of 0 spares the warning
    positive = np.divide(pos_sum, np.maximum(pos_cnt, 1)[..., None], out=pos_sum)
    negative = np.divide(neg_sum, np.maximum(neg_cnt, 1)[..., None], out=neg_sum)
    used = (np.full(pos_cnt.shape, -1), np.full(neg_cnt.shape, -1))
    need = (np.nonzero(pos_cnt == 0), np.nonzero(neg_cnt == 0))
    if len(need[0][0]) or len(need[1][0]):
        _fill_fallbacks(memory, y, (positive, negative), used, need, fallback, draw)
    positive.setflags(write=False)
    negative.setflags(write=False)
    return PrototypeStack(memory.symbols, positive, negative, used[0].tolist(), used[1].tolist())


def _fill_fallbacks(memory: SupportMemory, labels: np.ndarray, protos: tuple[np.ndarray, np.ndarray],
                    used: tuple[np.ndarray, np.ndarray], need: tuple[tuple[np.ndarray, np.ndarray], ...],
                    rule: SupportFallback, draw: int) -> None:
    """Replace the rows (h, j) with an empty S⁺ (S⁻) by their fallback entry: the extreme label's tie class
    per column (one vectorised pass), then ``rule`` among the ties.

    Every (h, symbol, side) needing one is a column of entries (the past's, then the scene's of h), gathered
    and compared at once: the − side's labels are negated, so its lowest label is the highest of the negated
    column, and negation is exact, so every comparison of the tie rule is the one it makes on the labels."""
    (hp, jp), (hn, jn) = need
    n_pos = len(hp)
    hs, js = np.concatenate([hp, hn]), np.concatenate([jp, jn])
    past_n = memory.past_x.shape[0]
    scene = labels[hs, :, js].T  # (entries of the scene, columns)
    y = np.concatenate([memory.past_y[:, js], scene]) if past_n else scene
    positive = np.arange(len(js)) < n_pos
    signed = y * np.where(positive, 1.0, -1.0)  # multiplying by ±1 is exact: -y on the − side
    mask = tied_with_best_columns(signed)
    if mask is None:  # inside perturbed(): each column draws its own noise, per h in symbol order (+ before −)
        mask = np.zeros(y.shape, dtype=bool)
        for c in sorted(range(len(js)), key=lambda c: (int(hs[c]), int(js[c]), c >= n_pos)):
            mask[fallback_ties(y[:, c], c < n_pos), c] = True
    idx = mask.argmax(axis=0)  # the first tied entry: the choice of ``first`` and of a single tie
    if rule.rule != "first":
        for c, j in enumerate(js):
            tied = np.flatnonzero(mask[:, c])
            if len(tied) > 1:
                idx[c] = rule.choose(tied, memory.symbols[j], c < n_pos, memory.scene, draw)
    w = y[idx, np.arange(len(js))]
    if past_n:
        past = idx < past_n
        x = np.empty((len(idx), memory.dim))
        x[past] = memory.past_x[idx[past]]
        x[~past] = memory.scene_x[idx[~past] - past_n]
    else:
        x = memory.scene_x[idx]
    rows = np.where(positive, w, 1.0 - w)[:, None] * x  # w·x on the + side, (1 − w)·x on the − side
    protos[0][hp, jp] = rows[:n_pos]
    protos[1][hn, jn] = rows[n_pos:]
    used[0][hp, jp] = idx[:n_pos]
    used[1][hn, jn] = idx[n_pos:]
