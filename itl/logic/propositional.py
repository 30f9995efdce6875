"""Propositionalisation over a finite object set, and evaluation of the ground result.

Each quantifier becomes universal instantiation (∧ of implications, ∨ for existence) plus at most
two counting constraints (``Count``), following the identities

    |R∩B| = |R|        ⇔ ∧_o (r_o → b_o)
    |R∩B| = |R| − n    ⇔ #[r_o ∧ ¬b_o] = n
    |R∩B| = n ∧ |R| = n ⇔ ∧_o (r_o → b_o) ∧ #[r_o] = n

so the output is linear in the number of objects per quantifier (never an exponential DNF).
``object(o)`` is ⊤.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Mapping, Sequence

from itl.errors import ItlError
from itl.logic.formula import (
    FALSE,
    OBJECT,
    TRUE,
    Atom,
    Const,
    Formula,
    Quantified,
    RefExpr,
    Var,
)
from itl.logic.quantifiers import Quantifier
from itl.logic.simplify import mk_and, mk_count, mk_implies, mk_not, mk_or, mk_rebuild


def quantifier_constraint(q: Quantifier, rstr: Sequence[Formula], body: Sequence[Formula]) -> Formula:
    """Ground truth condition of ``q`` given per-object restrictor and body formulas (same order)."""
    both = [mk_and(r, b) for r, b in zip(rstr, body, strict=True)]
    subset = mk_and(*(mk_implies(r, b) for r, b in zip(rstr, body, strict=True)))
    kind, n, m = q.kind, q.n, q.m
    if kind == "a":
        return mk_or(*both)
    if kind == "every":
        return mk_and(subset, mk_or(*rstr))
    if kind in ("the", "both"):
        return mk_and(subset, mk_count(rstr, "==", 2 if kind == "both" else n))  # type: ignore[arg-type]
    if kind == "exactly":
        return mk_count(both, "==", n)  # type: ignore[arg-type]
    if kind == "at_most":
        return mk_count(both, "<=", n)  # type: ignore[arg-type]
    if kind == "at_least":
        return mk_count(both, ">=", n)  # type: ignore[arg-type]
    if kind == "all_but":
        outside = [mk_and(r, mk_not(b)) for r, b in zip(rstr, body, strict=True)]
        return mk_and(mk_count(outside, "==", n), mk_count(rstr, ">=", n + 1))  # type: ignore[arg-type, operator]
    if kind == "of_the":
        return mk_and(mk_count(both, "==", n), mk_count(rstr, "==", m))  # type: ignore[arg-type]
    raise ValueError(f"cannot propositionalise {q.symbol}")  # pragma: no cover


def propositionalise(formula: Formula, objects: Collection[str]) -> Formula:
    """Ground, quantifier-free equivalent of a closed formula over ``objects`` (simplified)."""
    free = formula.free_vars()
    if free:
        names = ", ".join(sorted(v.name for v in free))
        raise ItlError(f"cannot propositionalise a formula with free variables ({names}); substitute them first")
    objs = list(objects)
    if not objs:
        raise ItlError("cannot propositionalise over an empty object set")
    return _ground(formula, objs)


def instantiate(var: Var, formula: Formula, obj: str, objects: Collection[str]) -> Formula:
    """φ[var/obj], propositionalised: nested quantifiers are instantiated, not dropped."""
    return propositionalise(formula.substitute({var: Const(obj)}), objects)


_MEMO_LIMIT = 4096
_memo: dict[tuple[int, str, int], tuple[RefExpr, tuple[str, ...], Formula]] = {}


def instantiate_ref(ref: RefExpr, obj: str, objects: Collection[str]) -> Formula:
    """φ[x/obj] for a referential expression ``<Q x.φ>``.

    Memoised for an object *tuple* (immutable, like ``Belief.objects``): a decision builds ξ for every
    candidate referent of the same expressions, each needing the same φ[x/o].  The memo keeps the
    expression and the tuple it was computed for, so an identity match is a true match."""
    if not isinstance(objects, tuple):
        return instantiate(ref.var, ref.rstr, obj, objects)
    key = (id(ref), obj, id(objects))
    hit = _memo.get(key)
    if hit is not None and hit[0] is ref and hit[1] is objects:
        return hit[2]
    out = instantiate(ref.var, ref.rstr, obj, objects)
    if len(_memo) >= _MEMO_LIMIT:
        _memo.clear()
    _memo[key] = (ref, objects, out)
    return out


def _ground(f: Formula, objs: list[str]) -> Formula:
    if isinstance(f, Atom):
        return TRUE if f.pred == OBJECT and len(f.args) == 1 else f
    if isinstance(f, Quantified):
        rstr = [_ground(f.rstr.substitute({f.var: Const(o)}), objs) for o in objs]
        body = [_ground(f.body.substitute({f.var: Const(o)}), objs) for o in objs]
        return quantifier_constraint(f.quantifier, rstr, body)
    return mk_rebuild(f, tuple(_ground(c, objs) for c in f.children()))


def condition(formula: Formula, facts: Mapping[str, bool] | Callable[[Atom], bool | None]) -> Formula:
    """Replace atoms with a known truth value (e.g. observed relations) by ⊤/⊥ and simplify.

    ``facts`` maps atom keys to truth values, or is a function of the atom returning None when unknown.
    """
    lookup = facts if callable(facts) else (lambda a: facts.get(a.key))
    done: dict[Formula, Formula] = {}  # a subformula met again (analyses repeat atoms and whole conjunctions)

    def go(f: Formula) -> Formula:
        got = done.get(f)
        if got is not None:
            return got
        if isinstance(f, Atom):
            if f.pred == OBJECT and len(f.args) == 1:
                out = TRUE
            else:
                value = lookup(f)
                out = f if value is None else (TRUE if value else FALSE)
        elif isinstance(f, Quantified):
            raise ItlError("condition() needs a propositional formula; propositionalise it first")
        else:
            out = mk_rebuild(f, tuple(go(c) for c in f.children()))
        done[f] = out
        return out

    return go(formula)


def holds(formula: Formula, true_atoms: Collection[str] | Callable[[Atom], bool]) -> bool:
    """Truth of a ground propositional formula when exactly ``true_atoms`` (by ``Atom.key``) are true.

    ``object(o)`` is always true, unless ``true_atoms`` is a function of the atom, which then decides
    every atom.  Quantifiers and variables are rejected: propositionalise first.
    """
    f = formula
    if isinstance(f, Atom):
        if any(isinstance(t, Var) for t in f.args):
            raise ItlError(f"holds() needs a ground formula; {f.key} has a variable")
        if callable(true_atoms):
            return bool(true_atoms(f))
        return (f.pred == OBJECT and len(f.args) == 1) or f.key in true_atoms
    if isinstance(f, Quantified):
        raise ItlError("holds() needs a propositional formula; propositionalise it first")
    return f.truth(holds(c, true_atoms) for c in f.children())


def ground_atoms(formula: Formula) -> tuple[Atom, ...]:
    """Distinct ground atoms of a formula in first-occurrence order, without `object`."""
    seen: dict[Atom, None] = {}
    for a in formula.atoms():
        if a.pred == OBJECT and len(a.args) == 1:
            continue
        if any(isinstance(t, Var) for t in a.args):
            raise ItlError(f"ground_atoms() needs a ground formula; {a.key} has a variable")
        seen.setdefault(a, None)
    return tuple(seen)

