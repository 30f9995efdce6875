"""Truth-conditional and reference semantics (docs/method.md, Semantics).

The quantifier table is written once here, as functions of sets: ``truth_condition`` on
RSTR = ⟦λx.φ⟧ and BODY = ⟦λx.ψ⟧, and ``referent_sets`` on O' (the objects satisfying φ, i.e. the
model projected onto the restrictor).  A referent is a *set of sets*; Russellian failure ("the one
cube" with two cubes) is the empty set of candidates.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence, Set
from itertools import combinations

from itl.errors import ItlError
from itl.logic.formula import (
    Atom,
    Const,
    Formula,
    Quantified,
    RefExpr,
    Var,
)
from itl.logic.model import Model
from itl.logic.quantifiers import Quantifier
from itl.logic.signature import check_compatible, signature


def truth_condition(q: Quantifier, rstr: Set[str], body: Set[str]) -> bool:
    """Whether ``Q x.(φ, ψ)`` holds given RSTR and BODY extensions (the quantifier table of docs/method.md, Semantics)."""
    r, rb = len(rstr), len(set(rstr) & set(body))
    kind, n, m = q.kind, q.n, q.m
    if kind == "a":
        return rb >= 1
    if kind == "every":
        return rb == r and r >= 1
    if kind == "the":
        return rb == n and r == n
    if kind == "both":
        return rb == 2 and r == 2
    if kind == "exactly":
        return rb == n
    if kind == "at_most":
        return rb <= n  # type: ignore[operator]
    if kind == "at_least":
        return rb >= n  # type: ignore[operator]
    if kind == "all_but":
        return rb == r - n and r > n  # type: ignore[operator]
    if kind == "of_the":
        return rb == n and r == m
    raise ValueError(f"no truth condition for {q.symbol}")  # pragma: no cover


MAX_REFERENTS = 100_000  # referent sets enumerated at most; count_referents has no limit


class ReferentLimit(ItlError):
    """A referent with more sets than the enumeration limit (its size is still known: ``count``)."""

    def __init__(self, q: Quantifier, count: int, limit: int):
        self.count, self.limit = count, limit
        super().__init__(f"the referent of {q.symbol} has {count} sets, more than the limit of {limit} "
                         "to enumerate (count them instead: count_referents, itl refer --count)")


def _subsets(items: Set[str], sizes: range) -> frozenset[frozenset[str]]:
    ordered = sorted(items)
    return frozenset(frozenset(c) for k in sizes for c in combinations(ordered, k))


def referent_sizes(q: Quantifier, size: int) -> range:
    """The sizes of the sets in the referent ``Q`` constructs from |O'| = ``size`` objects (every set of
    such a size is in it, except for every/the/both, whose one set is O' itself)."""
    kind, n, m = q.kind, q.n, q.m
    if kind == "a":
        return range(1, 2) if size >= 1 else range(0)
    if kind == "every":
        return range(size, size + 1) if size >= 1 else range(0)
    if kind in ("the", "both"):
        want = 2 if kind == "both" else n
        return range(size, size + 1) if size == want else range(0)
    if kind == "exactly":
        return range(n, n + 1) if n <= size else range(0)  # type: ignore[operator]
    if kind == "at_most":
        return range(0, min(n, size) + 1)  # type: ignore[type-var]
    if kind == "at_least":
        return range(n, size + 1)  # type: ignore[arg-type]
    if kind == "all_but":
        return range(size - n, size - n + 1) if size > n else range(0)  # type: ignore[operator]
    if kind == "of_the":
        return range(n, n + 1) if size == m and n <= size else range(0)  # type: ignore[operator]
    raise ValueError(f"no referent constructor for {q.symbol}")  # pragma: no cover


def referent_count(q: Quantifier, size: int) -> int:
    """|referent| from |O'| alone: Σ over the admitted sizes k of C(|O'|, k) (one set for every/the)."""
    return sum(math.comb(size, k) for k in referent_sizes(q, size))


def is_referent_set(q: Quantifier, candidates: Set[str], chosen: Set[str]) -> bool:
    """Whether ``chosen`` is one of the referent's sets, without enumerating them."""
    chosen = frozenset(chosen)
    return chosen <= frozenset(candidates) and len(chosen) in referent_sizes(q, len(candidates))


def first_referent_set(q: Quantifier, candidates: Set[str], order: Sequence[str]) -> frozenset[str] | None:
    """The smallest referent set, earliest objects of ``order`` first (None on referential failure)."""
    sizes = referent_sizes(q, len(candidates))
    if not sizes:
        return None
    return frozenset([o for o in order if o in candidates][: sizes[0]])


def referent_sets(q: Quantifier, candidates: Set[str], limit: int = MAX_REFERENTS) -> frozenset[frozenset[str]]:
    """The referent (set of sets A ⊆ O') that ``Q`` constructs from O' = ``candidates``.

    Raises :class:`ReferentLimit` when it has more than ``limit`` sets (see :func:`referent_count`)."""
    o = frozenset(candidates)
    count = referent_count(q, len(o))
    if count > limit:
        raise ReferentLimit(q, count, limit)
    size, kind, n, m = len(o), q.kind, q.n, q.m
    if kind == "a":
        return _subsets(o, range(1, 2))
    if kind == "every":
        return frozenset({o}) if size >= 1 else frozenset()
    if kind in ("the", "both"):
        want = 2 if kind == "both" else n
        return frozenset({o}) if size == want else frozenset()
    if kind == "exactly":
        return _subsets(o, range(n, n + 1))  # type: ignore[operator]
    if kind == "at_most":
        return _subsets(o, range(0, n + 1))  # type: ignore[operator]
    if kind == "at_least":
        return _subsets(o, range(n, size + 1))  # type: ignore[arg-type]
    if kind == "all_but":
        return _subsets(o, range(size - n, size - n + 1)) if size > n else frozenset()  # type: ignore[operator]
    if kind == "of_the":
        return _subsets(o, range(n, n + 1)) if size == m else frozenset()  # type: ignore[operator]
    raise ValueError(f"no referent constructor for {q.symbol}")  # pragma: no cover


def admits_size(q: Quantifier, k: int) -> bool:
    """Whether some model can have a referent set of ``k`` objects for ``q`` (e.g. 'the one' needs 1)."""
    kind, n = q.kind, q.n
    if kind in ("a",):
        return k == 1
    if kind in ("every", "all_but"):
        return k >= 1
    if kind in ("the", "exactly", "of_the"):
        return k == n
    if kind == "both":
        return k == 2
    if kind == "at_most":
        return k <= n  # type: ignore[operator]
    if kind == "at_least":
        return k >= n  # type: ignore[operator]
    raise ValueError(f"unknown quantifier {q.symbol}")  # pragma: no cover


def evaluate(formula: Formula, model: Model, assignment: Mapping[Var, str] | None = None) -> bool:
    """Truth of ``formula`` in ``model`` under ``assignment`` (free variable -> object id).

    Raises ArityError if the formula's predicates clash with each other or with the model, and
    ItlError on an unassigned free variable.
    """
    check_compatible(signature(formula), model.signature)
    return _eval(formula, model, dict(assignment or {}))


def _term(t: Var | Const, assignment: Mapping[Var, str]) -> str:
    if isinstance(t, Const):
        return t.name
    if t not in assignment:
        raise ItlError(f"free variable {t.name!r} has no value")
    return assignment[t]


def _eval(f: Formula, model: Model, a: dict[Var, str]) -> bool:
    if isinstance(f, Atom):
        return model.holds(f.pred, tuple(_term(t, a) for t in f.args))
    if isinstance(f, Quantified):
        rstr = _extension(f.var, f.rstr, model, a)
        body = _extension(f.var, f.body, model, a)
        return truth_condition(f.quantifier, rstr, body)
    return f.truth(_eval(g, model, a) for g in f.children())


def _extension(var: Var, f: Formula, model: Model, a: dict[Var, str]) -> frozenset[str]:
    return frozenset(o for o in model.objects if _eval(f, model, {**a, var: o}))


def extension(var: Var, formula: Formula, model: Model, assignment: Mapping[Var, str] | None = None) -> frozenset[str]:
    """⟦λvar.formula⟧ in ``model``: the objects that satisfy the formula for ``var``."""
    check_compatible(signature(formula), model.signature)
    return _extension(var, formula, model, dict(assignment or {}))


def candidates(ref: RefExpr, model: Model) -> frozenset[str]:
    """O': the objects satisfying the restrictor (the model projected onto φ)."""
    return extension(ref.var, ref.rstr, model)


def referents(ref: RefExpr, model: Model, limit: int = MAX_REFERENTS) -> frozenset[frozenset[str]]:
    """The referent of ``<Q x.φ>`` in ``model``: a set of object sets; empty on referential failure.

    Raises :class:`ReferentLimit` beyond ``limit`` sets; :func:`count_referents` only counts."""
    return referent_sets(ref.quantifier, candidates(ref, model), limit)


def count_referents(ref: RefExpr, model: Model) -> int:
    """|referent of ``<Q x.φ>``| in ``model`` (0 = referential failure), without enumerating it."""
    return referent_count(ref.quantifier, len(candidates(ref, model)))
