"""Support memory S: the learner's lifelong store of (embedding x, semantic vector y) pairs.

docs/method.md, Update: every object ever seen contributes one entry; y_p(o) is the learner's base-weight belief
CON_{w_b}(p(o) | b) that o is a p.  Entries of earlier scenes are frozen (their labels no longer
change: Δ was reset); entries of the current scene are replaced at every update.  The memory is a
*value*: every operation returns a new memory and shares the frozen part, so hypothetical updates of
the dialogue policy cost O(|current scene|), never a copy of the lifelong store.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from itl.errors import ItlError
from itl.reasoning.entropy import binary_entropy

# Labels come out of floating-point model counting: 0.5 may arrive as 0.49999999999999994.  The
# thresholds of the support rules (y > 0.5, H(y) <= tau) use this slack so a rounding error can never
# move an entry in or out of a support set; ties between extremes follow itl.ties (docs/method.md).
LABEL_EPS = 1e-9


class EmbeddingError(ItlError, ValueError):
    """An embedding that cannot be grounded: wrong shape, zero vector, NaN or infinite entries."""


def check_embeddings(x: Any, *, names: Sequence[str] | None = None, dim: int | None = None) -> np.ndarray:
    """Validate and return embeddings as a read-only float64 (n, d) array.

    Cosine similarity is undefined for a zero vector and NaN poisons every prototype it touches, so
    both are rejected here, at the boundary, with the offending object named.
    """
    try:
        arr = np.array(x, dtype=np.float64, copy=True)
    except (ValueError, TypeError) as exc:  # ragged rows, strings, objects
        why = "rows of different lengths" if "inhomogeneous" in str(exc) else str(exc)
        raise EmbeddingError(f"embeddings must be a numeric 2-D array (objects x features): {why}") from None
    if arr.ndim == 1 and names is not None and len(names) == 1:
        arr = arr[None, :]
    if arr.ndim != 2:
        raise EmbeddingError(f"embeddings must be a 2-D array (objects x features), got shape {arr.shape}")
    if names is not None and arr.shape[0] != len(names):
        raise EmbeddingError(f"{len(names)} objects but {arr.shape[0]} embeddings")
    if arr.shape[1] == 0:
        raise EmbeddingError("embeddings have no features (dimension 0)")
    if dim is not None and arr.shape[1] != dim:
        raise EmbeddingError(f"embedding dimension {arr.shape[1]} does not match the memory's dimension {dim}")
    label = (lambda i: f"object {names[i]!r}") if names is not None else (lambda i: f"row {i}")
    bad = ~np.isfinite(arr).all(axis=1)
    if bad.any():
        raise EmbeddingError(f"embedding of {label(int(np.flatnonzero(bad)[0]))} contains NaN or infinite values")
    zero = ~np.any(arr != 0.0, axis=1)
    if zero.any():
        raise EmbeddingError(f"embedding of {label(int(np.flatnonzero(zero)[0]))} is the zero vector "
                             "(cosine similarity is undefined)")
    arr.setflags(write=False)
    return arr


def support_masks(y: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray]:
    """Boolean masks of positive / negative support (docs/method.md, Update step 3) for a label array."""
    confident = binary_entropy(y) <= tau + LABEL_EPS
    return (y > 0.5 + LABEL_EPS) & confident, (y < 0.5 - LABEL_EPS) & confident


def _frozen(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class SupportMemory:
    """S = frozen entries of earlier scenes + replaceable entries of the current scene.

    ``symbols`` orders the columns of every label matrix.  ``past_x``/``past_y`` hold the frozen
    entries (oldest first), ``past_ids`` their ``(scene, object)`` provenance; ``scene_*`` the current
    scene.  Entry order (past, then the scene in object order) is the "first object" of the tie rule.
    """

    symbols: tuple[str, ...]
    dim: int
    past_x: np.ndarray
    past_y: np.ndarray
    past_ids: tuple[tuple[int, str], ...]
    scene: int
    scene_objects: tuple[str, ...]
    scene_x: np.ndarray
    scene_y: np.ndarray
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False, compare=False)

    # ---- construction -------------------------------------------------------------------------
    @classmethod
    def empty(cls, dim: int, symbols: Sequence[str] = ()) -> SupportMemory:
        if dim <= 0:
            raise EmbeddingError(f"embedding dimension must be positive, got {dim}")
        v = len(symbols)
        return cls(tuple(symbols), dim, _frozen(np.zeros((0, dim))), _frozen(np.zeros((0, v))), (), 0, (),
                   _frozen(np.zeros((0, dim))), _frozen(np.zeros((0, v))))

    def start_scene(self, objects: Sequence[str], x: Any, priors: Mapping[str, float]) -> SupportMemory:
        """Freeze the current scene into the past and open a new scene labelled with the priors."""
        xs = check_embeddings(x, names=list(objects), dim=self.dim)
        if len(set(objects)) != len(objects):
            raise ItlError(f"duplicate object ids in scene: {list(objects)}")
        y = np.array([[priors[s] for s in self.symbols] for _ in objects], dtype=np.float64).reshape(len(objects),
                                                                                                  len(self.symbols))
        if len(self.scene_objects):
            past_x = np.concatenate([self.past_x, self.scene_x])
            past_y = np.concatenate([self.past_y, self.scene_y])
            past_ids = self.past_ids + tuple((self.scene, o) for o in self.scene_objects)
            scene = self.scene + 1
        else:  # nothing seen in the current scene yet: reuse its index
            past_x, past_y, past_ids, scene = self.past_x, self.past_y, self.past_ids, self.scene
        return SupportMemory(self.symbols, self.dim, _frozen(past_x), _frozen(past_y), past_ids, scene,
                             tuple(objects), xs, _frozen(y))

    def with_scene_labels(self, y: np.ndarray) -> SupportMemory:
        """Replace the current scene's labels (step 2 of Update); the frozen past is shared."""
        y = np.array(y, dtype=np.float64)
        if y.shape != self.scene_y.shape:
            raise ValueError(f"scene labels have shape {y.shape}, expected {self.scene_y.shape}")
        return SupportMemory(self.symbols, self.dim, self.past_x, self.past_y, self.past_ids, self.scene,
                             self.scene_objects, self.scene_x, _frozen(y), self._cache_for_past())

    def with_symbol(self, symbol: str, prior: float) -> SupportMemory:
        """Grow the hypothesis space: every entry gets the new symbol at its base weight."""
        if symbol in self.symbols:
            return self
        col_p = np.full((self.past_y.shape[0], 1), prior)
        col_s = np.full((self.scene_y.shape[0], 1), prior)
        return SupportMemory(self.symbols + (symbol,), self.dim, self.past_x,
                             _frozen(np.concatenate([self.past_y, col_p], axis=1)), self.past_ids, self.scene,
                             self.scene_objects, self.scene_x, _frozen(np.concatenate([self.scene_y, col_s], axis=1)))

    def _cache_for_past(self) -> dict[Any, Any]:
        """Aggregates over the frozen past, and anything of the scene's embeddings alone, stay valid when
        only the scene labels change."""
        return self._cache

    # ---- views --------------------------------------------------------------------------------
    def __len__(self) -> int:
        return self.past_x.shape[0] + self.scene_x.shape[0]

    @property
    def ids(self) -> tuple[tuple[int, str], ...]:
        """Provenance ``(scene, object)`` of every entry, in entry order."""
        return self.past_ids + tuple((self.scene, o) for o in self.scene_objects)

    def all_x(self) -> np.ndarray:
        """All embeddings (copies; for inspection and brute-force checks, not the hot path)."""
        return np.concatenate([self.past_x, self.scene_x])

    def all_y(self) -> np.ndarray:
        return np.concatenate([self.past_y, self.scene_y])

    def labels(self, symbol: str) -> np.ndarray:
        j = self.symbols.index(symbol)
        return np.concatenate([self.past_y[:, j], self.scene_y[:, j]])

    def support(self, symbol: str, tau: float) -> tuple[np.ndarray, np.ndarray]:
        """Entry indices of S⁺_p and S⁻_p (before any empty-set fallback)."""
        pos, neg = support_masks(self.labels(symbol), tau)
        return np.flatnonzero(pos), np.flatnonzero(neg)

    # ---- (de)serialisation --------------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        def rows(ids: Sequence[tuple[int, str]], x: np.ndarray, y: np.ndarray) -> list[dict[str, Any]]:
            return [{"scene": int(s), "object": o, "x": [float(v) for v in x[i]],
                     "y": [float(v) for v in y[i]]} for i, (s, o) in enumerate(ids)]

        return {"symbols": list(self.symbols), "dim": self.dim, "scene": self.scene,
                "past": rows(self.past_ids, self.past_x, self.past_y),
                "current": rows([(self.scene, o) for o in self.scene_objects], self.scene_x, self.scene_y)}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SupportMemory:
        """Inverse of :meth:`to_dict`; raises ``ValueError``/``KeyError``/``TypeError`` on bad data."""
        symbols = tuple(data["symbols"])
        if not all(isinstance(s, str) and s for s in symbols) or len(set(symbols)) != len(symbols):
            raise ValueError("'symbols' must be distinct non-empty strings")
        dim = data["dim"]
        if not isinstance(dim, int) or isinstance(dim, bool) or dim <= 0:
            raise ValueError(f"'dim' must be a positive integer, got {dim!r}")
        scene = data["scene"]
        if not isinstance(scene, int) or isinstance(scene, bool) or scene < 0:
            raise ValueError(f"'scene' must be a non-negative integer, got {scene!r}")

        def parse(rows: Any, what: str) -> tuple[tuple[tuple[int, str], ...], np.ndarray, np.ndarray]:
            if not isinstance(rows, list):
                raise TypeError(f"'{what}' must be a list of entries")
            ids, xs, ys = [], [], []
            for k, r in enumerate(rows):
                x, y = r["x"], r["y"]
                if len(x) != dim or len(y) != len(symbols):
                    raise ValueError(f"{what} entry {k}: x has {len(x)} values (expected {dim}), "
                                     f"y has {len(y)} (expected {len(symbols)})")
                if not isinstance(r["object"], str) or not isinstance(r["scene"], int):
                    raise TypeError(f"{what} entry {k}: 'object' must be a string and 'scene' an integer")
                ids.append((r["scene"], r["object"]))
                xs.append([float(v) for v in x])
                ys.append([float(v) for v in y])
            xa = np.array(xs, dtype=np.float64).reshape(len(xs), dim)
            ya = np.array(ys, dtype=np.float64).reshape(len(ys), len(symbols))
            if not (np.isfinite(xa).all() and np.isfinite(ya).all()):
                raise ValueError(f"{what}: non-finite number")
            if ((ya < 0) | (ya > 1)).any():
                raise ValueError(f"{what}: a label lies outside [0, 1]")
            if xa.shape[0] and (~np.any(xa != 0.0, axis=1)).any():
                raise ValueError(f"{what}: a zero embedding")
            return tuple(ids), xa, ya

        past_ids, px, py = parse(data["past"], "past")
        cur_ids, sx, sy = parse(data["current"], "current")
        if any(s != scene for s, _ in cur_ids):
            raise ValueError("'current' entries must belong to the current scene")
        objects = tuple(o for _, o in cur_ids)
        if len(set(objects)) != len(objects):
            raise ValueError("duplicate object in the current scene")
        return cls(symbols, dim, _frozen(px), _frozen(py), past_ids, scene, objects, _frozen(sx), _frozen(sy))

    def same_as(self, other: SupportMemory) -> bool:
        """Exact equality of content (used by tests and persistence checks)."""
        return (self.symbols == other.symbols and self.dim == other.dim and self.scene == other.scene
                and self.past_ids == other.past_ids and self.scene_objects == other.scene_objects
                and np.array_equal(self.past_x, other.past_x) and np.array_equal(self.past_y, other.past_y)
                and np.array_equal(self.scene_x, other.scene_x) and np.array_equal(self.scene_y, other.scene_y))
