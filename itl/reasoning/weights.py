"""Weights of named atoms as one immutable vector.

A belief grounds every atom of its scene at each update, hypothetical ones included (a decision makes
dozens), and the engine turns those probabilities into log weights by variable.  Kept as a vector —
``names``, a tuple every update of a scene shares, and ``values`` in that order — the engine looks the
variables of a names tuple up once and then loads the values by position; as a dict it would look each
name up again at every update.  It is a read-only :class:`~collections.abc.Mapping`, so wherever weights
are read by name (``w["red(o1)"]``, ``dict(w)``) it is one.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence

import numpy as np


class WeightVector(Mapping[str, float]):
    """Probabilities of ``names`` (distinct), in that order, each in [0, 1]."""

    __slots__ = ("names", "values", "_index")

    def __init__(self, names: Sequence[str], values: Sequence[float]):
        names, values = tuple(names), [float(v) for v in values]
        if len(names) != len(values):
            raise ValueError(f"{len(names)} names for {len(values)} weights")
        if len(set(names)) != len(names):
            raise ValueError("the names of a weight vector must be distinct")
        for name, w in zip(names, values, strict=True):
            if not 0.0 <= w <= 1.0:  # NaN too
                raise ValueError(f"weight of {name} must be a probability, got {w}")
        self.names, self.values = names, values
        self._index: dict[str, int] | None = None

    @classmethod
    def from_array(cls, names: tuple[str, ...], array: np.ndarray) -> WeightVector:
        """The weights of distinct ``names`` from a float array of as many entries (any shape, read in C
        order): one check of the whole array instead of one per weight."""
        flat = np.asarray(array, dtype=np.float64).ravel()
        if len(names) != flat.size:
            raise ValueError(f"{len(names)} names for {flat.size} weights")
        ok = (flat >= 0.0) & (flat <= 1.0)  # NaN is not
        if not np.logical_and.reduce(ok, axis=None):
            bad = int(np.flatnonzero(~ok)[0])
            raise ValueError(f"weight of {names[bad]} must be a probability, got {flat[bad]}")
        out = cls.__new__(cls)
        out.names, out.values, out._index = names, flat.tolist(), None
        return out

    def __getitem__(self, name: str) -> float:
        index = self._index
        if index is None:
            index = self._index = {n: i for i, n in enumerate(self.names)}
        return self.values[index[name]]

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

    def __len__(self) -> int:
        return len(self.names)

    def __repr__(self) -> str:
        return f"WeightVector({dict(zip(self.names, self.values, strict=True))!r})"
