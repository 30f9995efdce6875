"""Simplifying constructors: fold ⊤/⊥ and trivial counts while building ground formulas.

Propositionalisation produces many constant subformulas (``object(o)`` is ⊤, observed relations
are ⊤/⊥); folding them as the tree is built keeps analysed formulas small and readable and means
the engine never sees a Count that is decided already.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

from itl.logic.formula import FALSE, TRUE, And, Bottom, Count, CountOp, Formula, Iff, Implies, Not, Or, Quantified, Top


def mk_not(f: Formula) -> Formula:
    if isinstance(f, Top):
        return FALSE
    if isinstance(f, Bottom):
        return TRUE
    if isinstance(f, Not):
        return f.arg
    return Not(f)


def _flat(args: Iterable[Formula], node: type, unit: Formula, zero: Formula) -> Formula:
    out: list[Formula] = []
    seen: set[Formula] = set()
    for a in args:
        parts = a.args if isinstance(a, node) else (a,)  # type: ignore[attr-defined]
        for p in parts:
            if p == zero:
                return zero
            if p == unit or p in seen:
                continue
            seen.add(p)
            out.append(p)
    if not out:
        return unit
    return out[0] if len(out) == 1 else node(tuple(out))


def mk_and(*args: Formula) -> Formula:
    """Flattened, de-duplicated conjunction; ⊤ when empty, ⊥ if any conjunct is ⊥."""
    return _flat(args, And, TRUE, FALSE)


def mk_or(*args: Formula) -> Formula:
    """Flattened, de-duplicated disjunction; ⊥ when empty, ⊤ if any disjunct is ⊤."""
    return _flat(args, Or, FALSE, TRUE)


def mk_implies(left: Formula, right: Formula) -> Formula:
    if isinstance(left, Top):
        return right
    if isinstance(left, Bottom) or isinstance(right, Top):
        return TRUE
    if isinstance(right, Bottom):
        return mk_not(left)
    return Implies(left, right)


def mk_iff(left: Formula, right: Formula) -> Formula:
    for a, b in ((left, right), (right, left)):
        if isinstance(a, Top):
            return b
        if isinstance(a, Bottom):
            return mk_not(b)
    return Iff(left, right)


def mk_count(args: Iterable[Formula], op: CountOp, k: int) -> Formula:
    """``#[args] op k`` with decided arguments removed and trivial bounds turned into ∧/∨ (linear size)."""
    rest: list[Formula] = []
    k_left = k
    for a in args:
        if isinstance(a, Top):
            k_left -= 1
        elif not isinstance(a, Bottom):
            rest.append(a)
    n = len(rest)
    if op == "==":
        if k_left < 0 or k_left > n:
            return FALSE
        if k_left == 0:
            return mk_and(*(mk_not(a) for a in rest))
        if k_left == n:
            return mk_and(*rest)
    elif op == ">=":
        if k_left <= 0:
            return TRUE
        if k_left > n:
            return FALSE
        if k_left == 1:
            return mk_or(*rest)
        if k_left == n:
            return mk_and(*rest)
    elif op == "<=":
        if k_left < 0:
            return FALSE
        if k_left >= n:
            return TRUE
        if k_left == 0:
            return mk_and(*(mk_not(a) for a in rest))
    else:
        raise ValueError(f"Count: unknown comparison {op!r}")
    return Count(tuple(rest), op, k_left)


_SMART: dict[type, Callable[[Formula, Sequence[Formula]], Formula]] = {
    Not: lambda f, kids: mk_not(kids[0]),
    And: lambda f, kids: mk_and(*kids),
    Or: lambda f, kids: mk_or(*kids),
    Implies: lambda f, kids: mk_implies(kids[0], kids[1]),
    Iff: lambda f, kids: mk_iff(kids[0], kids[1]),
    Count: lambda f, kids: mk_count(kids, f.op, f.k),  # type: ignore[attr-defined]
}


def mk_rebuild(f: Formula, children: Sequence[Formula]) -> Formula:
    """``f.rebuild(children)`` through the simplifying constructor of its connective (if it has one)."""
    smart = _SMART.get(type(f))
    return smart(f, children) if smart is not None else f.rebuild(children)


def simplify(f: Formula) -> Formula:
    """Rebuild ``f`` bottom-up with the simplifying constructors (quantifiers are left as they are)."""
    if isinstance(f, Quantified):
        return f
    return mk_rebuild(f, tuple(simplify(c) for c in f.children()))
