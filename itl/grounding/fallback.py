"""Which entry stands in for an empty support set (docs/method.md, Update step 3; Readings ``support-fallback``).

When S⁺_p (S⁻_p) is empty the prototype is built from one entry with the largest (smallest) y_p.  Several
entries often tie exactly — every object the learner has heard nothing about sits at its base weight — and
the choice among them decides the prototype:

* ``first`` — the first tied entry in memory order (earlier scenes first, then object order);
* ``random`` — one tied entry drawn uniformly, as the thesis does (§4.3.2), seeded.

The random draw is a pure function of (seed, symbol, polarity, scene index, update index within the
scene, number of ties): no RNG state is shared or advanced.  So a run gives the same draws whatever the
number of worker processes, and the dialogue policy's hypothetical updates — which compute prototypes
exactly as a real update at the same point would — cannot change what later real updates draw.  The
same update point gives the same draw, so a hypothetical Update(b, φ) predicts the real one exactly.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from typing import Literal

import numpy as np

from itl.errors import ItlError

FallbackRule = Literal["random", "first"]
FALLBACK_RULES: tuple[str, ...] = ("random", "first")


@dataclass(frozen=True)
class SupportFallback:
    """The tie rule of an empty support set and, for ``random``, its seed."""

    rule: str = "first"
    seed: int = 0

    def __post_init__(self) -> None:
        if self.rule not in FALLBACK_RULES:
            raise ItlError(f"support fallback must be one of {', '.join(FALLBACK_RULES)}, got {self.rule!r}")
        if not isinstance(self.seed, int) or isinstance(self.seed, bool) or self.seed < 0:
            raise ItlError(f"support fallback seed must be a non-negative integer, got {self.seed!r}")

    def choose(self, ties: np.ndarray, symbol: str, positive: bool, scene: int, draw: int) -> int:
        """One entry index out of ``ties`` (entry indices in memory order, non-empty)."""
        if len(ties) == 0:
            raise ValueError("no candidate entries to choose from")
        if self.rule == "first" or len(ties) == 1:
            return int(ties[0])
        return int(ties[tie_draw(self.seed, symbol, positive, scene, draw, len(ties))])


def tie_draw(seed: int, symbol: str, positive: bool, scene: int, draw: int, n: int) -> int:
    """Uniform index in range(n), determined by its arguments alone (crc32 keeps symbols stable across
    processes, unlike the salted built-in ``hash``)."""
    key = [seed, zlib.crc32(symbol.encode("utf-8")), int(positive), scene, draw]
    return int(np.random.default_rng(key).integers(n))


def derive_seed(*parts: int) -> int:
    """A 63-bit seed from integers (e.g. experiment seed and run index), for :class:`SupportFallback`."""
    return int(np.random.SeedSequence([*parts, 0x5F5F]).generate_state(1, np.uint64)[0]) >> 1
