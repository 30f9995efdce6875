"""Predicate signatures: each predicate has one arity, and `object` is unary (docs/method.md, Semantics).

Checked wherever symbols meet (a parsed formula, a scene, a formula against a scene) so that a
clash is reported as an ArityError naming the predicate instead of silently evaluating to false.
"""

from __future__ import annotations

from collections.abc import Mapping

from itl.errors import ArityError
from itl.logic.formula import OBJECT, Formula, RefExpr


def merge_signature(into: dict[str, int], pred: str, arity: int, where: str = "") -> None:
    """Record ``pred/arity`` in ``into``; raise ArityError if it was seen with another arity."""
    if pred == OBJECT and arity != 1:
        raise ArityError(f"predicate '{OBJECT}' is unary but is used with {arity} arguments{where}")
    seen = into.setdefault(pred, arity)
    if seen != arity:
        raise ArityError(f"predicate '{pred}' is used with {seen} and with {arity} arguments{where}")


def signature(*items: Formula | RefExpr) -> dict[str, int]:
    """Predicate -> arity over the given formulas; raises ArityError on a clash."""
    out: dict[str, int] = {}
    for item in items:
        formula = item.rstr if isinstance(item, RefExpr) else item
        for atom in formula.atoms():
            merge_signature(out, atom.pred, len(atom.args))
    return out


def check_compatible(sig: Mapping[str, int], other: Mapping[str, int], what: str = "the scene") -> None:
    """Raise ArityError if a predicate has different arities in the two signatures."""
    for pred, arity in sig.items():
        if pred in other and other[pred] != arity:
            raise ArityError(f"predicate '{pred}' is used with {arity} argument{'s' if arity != 1 else ''} "
                             f"but has {other[pred]} in {what}")

