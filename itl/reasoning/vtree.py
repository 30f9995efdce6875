"""Variable order and vtree: object-major, so per-object constraints stay local in the circuit.

Counting constraints and per-object conjunctions (``red(o)∧cube(o)``) then compile to circuits of
width O(k) per object instead of exploding, which is the whole speed story of the engine.

Within one object the predicates come alphabetically (:func:`object_major_key`, the default) or,
given the formulas Δ will hold, in order of first use (:func:`first_use_key`): the two predicates of
a conjunct ``red(o)∧cube(o)`` then sit next to each other, which keeps the circuit smaller.  The
order is fixed when a program is compiled, before Δ arrives, so first use needs the formulas up
front (:func:`order_key`).

:func:`components_key` goes one step further: predicates that no formula of Δ relates (no counting
constraint or other non-literal conjunct mentions both, directly or through a chain) form separate
groups, each group gets its own stretch of the order (object-major within it).  An object-major
order interleaves independent counting constraints, so the circuit tracks the product of all their
partial counts; grouped, it tracks each group's counts one after the other, and the sizes add.

Every order gives the same numbers up to float rounding.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING

from pysdd.sdd import Vtree

from itl.errors import UnknownVtreeOrder
from itl.logic.atoms import parse_atom_key

if TYPE_CHECKING:
    from itl.logic.formula import Formula

_DIGITS = re.compile(r"(\d+)")

OrderKey = Callable[[str], object]

VTREE_ORDERS = ("alphabetical", "first-use", "components")  # the predicate order within an object; the first is the default


def natural(text: str) -> tuple:
    """``o10`` after ``o9``: digit runs compare as numbers."""
    return tuple(int(p) if p.isdigit() else p for p in _DIGITS.split(text))


def split_atom(name: str) -> tuple[str, tuple[str, ...]]:
    """``left(o1,o2)`` -> ("left", ("o1", "o2")), ignoring a ``#...`` suffix of ProbLog's names."""
    return parse_atom_key(name.split("#", 1)[0])


def object_major_key(name: str) -> tuple:
    """Sort key: constant arguments first (natural order), then the predicate."""
    pred, args = split_atom(name)
    return (tuple(natural(a) for a in args), natural(pred))


def first_use_ranks(formulas: Iterable[Formula]) -> dict[str, int]:
    """Each predicate's rank of first use: the atoms under counting constraints read first (formulas in
    order, each left to right: ``#[small(o1)∧red(o1), ...]`` ranks small, then red), then the other
    atoms the same way.  Counted conjuncts are what couples predicates of one object in the circuit."""
    from itl.logic.formula import Count

    formulas = list(formulas)
    rank: dict[str, int] = {}
    stack: list[Formula] = list(reversed(formulas))
    while stack:  # pre-order, left to right
        f = stack.pop()
        if isinstance(f, Count):
            for a in f.atoms():
                rank.setdefault(a.pred, len(rank))
        else:
            stack.extend(reversed(tuple(f.children())))
    for f in formulas:
        for a in f.atoms():
            rank.setdefault(a.pred, len(rank))
    return rank


def first_use_key(formulas: Iterable[Formula]) -> OrderKey:
    """Sort key: constant arguments first (natural order), then the predicate's rank of first use
    (:func:`first_use_ranks`); predicates never used come last, in natural order."""
    rank = first_use_ranks(formulas)
    unused = len(rank)

    def key(name: str) -> tuple:
        pred, args = split_atom(name)
        return (tuple(natural(a) for a in args), rank.get(pred, unused), natural(pred))

    return key


def _conjuncts(f: Formula) -> Iterable[Formula]:
    """The top-level conjuncts of ``f`` (a conjunction does not relate its parts)."""
    from itl.logic.formula import And

    stack = [f]
    while stack:
        g = stack.pop()
        if isinstance(g, And):
            stack.extend(g.children())
        else:
            yield g


def predicate_groups(formulas: Iterable[Formula]) -> list[set[str]]:
    """Predicates related by ``formulas``: the connected components of "a conjunct that is not a
    literal mentions both" (a counting constraint relates all the predicates it counts)."""
    from itl.logic.formula import Atom, Not

    parent: dict[str, str] = {}

    def find(p: str) -> str:
        parent.setdefault(p, p)
        while parent[p] != p:
            parent[p] = parent[parent[p]]
            p = parent[p]
        return p

    for f in formulas:
        for part in _conjuncts(f):
            preds = sorted({a.pred for a in part.atoms()}, key=natural)
            for p in preds:
                find(p)
            if isinstance(part, Atom) or (isinstance(part, Not) and isinstance(part.arg, Atom)):
                continue
            for p in preds[1:]:
                parent[find(p)] = find(preds[0])
    groups: dict[str, set[str]] = {}
    for p in parent:
        groups.setdefault(find(p), set()).add(p)
    return list(groups.values())


def components_key(formulas: Iterable[Formula]) -> OrderKey:
    """Sort key: the predicate's group (:func:`predicate_groups`, ranked by the group's first use),
    then constant arguments (natural order), then first use within the group.  Predicates of no
    formula come last, object-major, in natural order."""
    formulas = list(formulas)
    first, rank = first_use_key(formulas), first_use_ranks(formulas)
    ranked = sorted(predicate_groups(formulas), key=lambda g: min(rank[p] for p in g))
    group_of = {p: i for i, g in enumerate(ranked) for p in g}
    unused = len(ranked)

    def key(name: str) -> tuple:
        return (group_of.get(split_atom(name)[0], unused), first(name))

    return key


def order_key(order: str, formulas: Iterable[Formula] = ()) -> OrderKey | None:
    """The sort key of a named order (``None``: the default, alphabetical object-major);
    ``formulas`` are what first use reads."""
    if order == "alphabetical":
        return None
    if order == "first-use":
        return first_use_key(formulas)
    if order == "components":
        return components_key(formulas)
    raise UnknownVtreeOrder(f"vtree order: expected one of {', '.join(VTREE_ORDERS)}, got {order!r}")


def build_vtree(
    names: Sequence[str], order_key: OrderKey | None = None, kind: str = "right"
) -> tuple[Vtree, list[int]]:
    """Vtree over variables 1..n (variable i+1 is ``names[i]``) in ``order_key`` order."""
    key = order_key or object_major_key
    order = sorted(range(len(names)), key=lambda i: (key(names[i]), i))
    var_order = [i + 1 for i in order]
    if not var_order:  # PySDD needs at least one variable
        var_order = [1]
    return Vtree(var_count=len(var_order), var_order=var_order, vtree_type=kind), var_order
