"""Generalized quantifiers (docs/method.md, Semantics): identity and symbol spelling.

Truth conditions and referent constructors live in :mod:`itl.logic.semantics`; this module only
says which quantifiers exist and how their symbols (``_the_2_q``, ``_3_of_the_5_q``) are spelt.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

# kind -> whether it takes n, m
KINDS: dict[str, tuple[bool, bool]] = {
    "a": (False, False),
    "every": (False, False),
    "the": (True, False),
    "both": (False, False),
    "exactly": (True, False),
    "at_most": (True, False),
    "at_least": (True, False),
    "all_but": (True, False),
    "of_the": (True, True),  # n of the m
}

_SYMBOL = re.compile(
    r"^_(?:(?P<a>a)|(?P<every>every)|(?P<both>both)|the_(?P<the>\d+)|exactly_(?P<exactly>\d+)"
    r"|at_most_(?P<at_most>\d+)|at_least_(?P<at_least>\d+)|all_but_(?P<all_but>\d+)"
    r"|(?P<ofn>\d+)_of_the_(?P<ofm>\d+))_q$"
)


class UnknownQuantifier(ValueError):
    """A quantifier symbol that is not in the quantifier table (docs/method.md, Semantics)."""


@dataclass(frozen=True, slots=True)
class Quantifier:
    kind: str
    n: int | None = None
    m: int | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise UnknownQuantifier(f"unknown quantifier kind {self.kind!r}")
        needs_n, needs_m = KINDS[self.kind]
        if needs_n != (self.n is not None) or needs_m != (self.m is not None):
            raise UnknownQuantifier(f"quantifier {self.kind!r} takes {'n' if needs_n else 'no n'}"
                                    f"{' and m' if needs_m else ''}")
        for v in (self.n, self.m):
            if v is not None and v < 0:
                raise UnknownQuantifier(f"quantifier {self.kind!r} with negative count {v}")
        if self.kind == "of_the" and self.n is not None and self.m is not None and self.n > self.m:
            raise UnknownQuantifier(f"'{self.n} of the {self.m}': n exceeds m")

    @property
    def symbol(self) -> str:
        if self.kind == "of_the":
            return f"_{self.n}_of_the_{self.m}_q"
        if self.n is not None:
            return f"_{self.kind}_{self.n}_q"
        return f"_{self.kind}_q"

    @classmethod
    def from_symbol(cls, symbol: str) -> Quantifier:
        match = _SYMBOL.match(symbol)
        if not match:
            raise UnknownQuantifier(f"unknown quantifier {symbol!r}")
        g = match.groupdict()
        if g["a"]:
            return cls("a")
        if g["every"]:
            return cls("every")
        if g["both"]:
            return cls("both")
        if g["ofn"] is not None:
            return cls("of_the", int(g["ofn"]), int(g["ofm"]))
        for kind in ("the", "exactly", "at_most", "at_least", "all_but"):
            if g[kind] is not None:
                return cls(kind, int(g[kind]))
        raise UnknownQuantifier(f"unknown quantifier {symbol!r}")  # pragma: no cover

    @property
    def has_consequences(self) -> bool:
        """Whether full semantic analysis adds facts about non-designated objects (docs/method.md, Analyses)."""
        return self.kind in ("the", "both", "every", "all_but", "of_the")

    def __str__(self) -> str:
        return self.symbol
