"""Belief hyper-parameters that persist with the memory: τ, the base weights (priors), the support fallback and
how earlier objects are labelled when a symbol enters the vocabulary."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from itl.errors import ItlError
from itl.grounding.fallback import SupportFallback

DEFAULT_TAU = 0.65  # the experiments'; the worked example uses 0.7
NEW_SYMBOL_LABELS = ("prior", "half")  # the label of earlier memory entries for a new symbol: its base weight | 0.5
#: the circuit's variable order: fitted to Δ's groups of related predicates, refitted when an Update joins two
#: (the default), or object-major with each object's predicates alphabetical (docs/method.md, Inference)
CIRCUIT_ORDERS = ("components", "alphabetical")


@dataclass(frozen=True)
class BeliefConfig:
    """Hyper-parameters that persist with the memory: τ (nats), the base weights (priors) and the tie
    rule of an empty support set (``support_fallback`` ``first``, or ``random`` drawn from
    ``fallback_seed``, the thesis's reading (docs/method.md, Readings); see :mod:`itl.grounding.fallback`) and
    ``new_symbol_label``: when a symbol enters the vocabulary every memory entry is labelled with its base
    weight (``prior``, thesis §4.3) or 0.5 (``half``, the authors' code); the current scene's entries are then
    relabelled from Δ as in every Update, so the reading changes only the earlier objects' labels.
    ``circuit_order`` (:data:`CIRCUIT_ORDERS`) changes the circuit's size, never a number beyond float rounding."""

    tau: float = DEFAULT_TAU
    default_prior: float = 0.5
    priors: Mapping[str, float] = field(default_factory=dict)
    support_fallback: str = "first"
    fallback_seed: int = 0
    new_symbol_label: str = "prior"
    circuit_order: str = "components"

    def __post_init__(self) -> None:
        if not (isinstance(self.tau, int | float) and math.isfinite(self.tau) and self.tau >= 0):
            raise ItlError(f"entropy threshold tau must be a non-negative number of nats, got {self.tau!r}")
        for name, w in [("default prior", self.default_prior), *self.priors.items()]:
            if not (isinstance(w, int | float) and 0.0 <= w <= 1.0):
                raise ItlError(f"prior of {name!r} must be a probability in [0, 1], got {w!r}")
        object.__setattr__(self, "priors", dict(self.priors))
        if self.new_symbol_label not in NEW_SYMBOL_LABELS:
            raise ItlError(f"new-symbol-label must be one of {', '.join(NEW_SYMBOL_LABELS)}, "
                           f"not {self.new_symbol_label!r}")
        if self.circuit_order not in CIRCUIT_ORDERS:
            raise ItlError(f"circuit order must be one of {', '.join(CIRCUIT_ORDERS)}, not {self.circuit_order!r}")
        SupportFallback(self.support_fallback, self.fallback_seed)  # validates the rule and its seed

    @property
    def fallback(self) -> SupportFallback:
        return SupportFallback(self.support_fallback, self.fallback_seed)

    def prior(self, symbol: str, obj: str | None = None) -> float:
        """w_b of ``symbol`` — of the atom ``symbol(obj)`` when a per-atom prior (key ``"p(o)"``, e.g. a
        detector's score for this scene's objects) is set, else the symbol's, else the default."""
        if obj is not None:
            w = self.priors.get(f"{symbol}({obj})")
            if w is not None:
                return float(w)
        return float(self.priors.get(symbol, self.default_prior))

    def new_symbol_weight(self, symbol: str) -> float:
        """The label every memory entry gets for ``symbol`` when it enters the vocabulary."""
        return 0.5 if self.new_symbol_label == "half" else self.prior(symbol)
